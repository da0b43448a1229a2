"""Stacking rules a scenario chooses by name (`[rules] stacking = "hanoi"`), looked up here.

A rule says how objects that start on one fixture are stacked (bottom first) and what a goal must
also satisfy; the skills' side of a rule (only the top disk moves, never larger on smaller) is a
pair of guarded preconditions (`when = "stacking:hanoi"`, `executive/skills/predicates.py`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from executive.hw.world import World
    from executive.scenario import Goal, Scenario


@dataclass(frozen=True)
class StackingRule:
    name: str
    description: str
    #: objects that start on the same fixture, in the order they are stacked (bottom first)
    initial_order: Callable[[Scenario, list[str]], list[str]]
    #: what the goal also requires under this rule (sentences; empty: nothing)
    goal_unmet: Callable[[World, Goal], list[str]]


STACKING: dict[str, StackingRule] = {}


def register(rule: StackingRule) -> StackingRule:
    STACKING[rule.name] = rule
    return rule


def rule(name: str) -> StackingRule:
    if name not in STACKING:
        raise KeyError(f"unknown stacking rule '{name}'; rules: {', '.join(STACKING)}")
    return STACKING[name]


register(StackingRule("free", "objects stack in any order", lambda sc, objs: list(objs), lambda world, goal: []))


def _hanoi_goal(world: World, goal: Goal) -> list[str]:
    unmet = []
    for fix in sorted(set(goal.on.values())):
        st = world.stack(fix)
        ranks = [world.scenario.object(o).rank for o in st]
        if ranks != sorted(ranks, reverse=True):
            unmet.append(f"the stack on {fix} is not larger below smaller: {', '.join(st)}")
    return unmet


register(StackingRule("hanoi", "only the top object moves, never a larger (rank) on a smaller",
                      lambda sc, objs: sorted(objs, key=lambda o: -sc.object(o).rank), _hanoi_goal))
