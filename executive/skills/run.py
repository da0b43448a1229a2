"""Running one instruction as a skill: check, plan, step, verify, retry.

Semantics (see docs/pre_postconditions.md):

| phase | outcome |
|---|---|
| a precondition is false | `refused` with that condition's reason; the world is untouched |
| planning fails (unreachable) | `refused` with the reason; the world is untouched |
| motion stops part-way (collision, halt) | `failed` with the reason |
| a postcondition is false and every precondition still holds | retry (re-plan, run again), up to `retries` |
| a postcondition is false otherwise, or retries are used up | `failed` with the postcondition's reason |
| every postcondition holds | `success` |
"""

from __future__ import annotations

import copy

from executive.hw import kitchen
from executive.hw.motion import Motion, Unreachable
from executive.hw.world import World
from executive.skills.catalog import spec_for
from executive.skills.conditions import PREDICATES, Bound
from executive.skills.impl import PLANNERS
from executive.skills.spec import Condition, SkillSpec
from executive.vocabulary import Instruction


def applies(cond: Condition, world: World) -> bool:
    if cond.when is None:
        return True
    if cond.when == "move_required":
        return world.scenario.robot.move_required
    if cond.when.startswith("stacking:"):
        return world.scenario.rules.stacking == cond.when.split(":", 1)[1]
    raise ValueError(f"unknown condition guard '{cond.when}'")


def failed_conditions(conds, bound: Bound) -> list[str]:
    reasons = []
    for cond in conds:
        if not applies(cond, bound.world):
            continue
        ok, reason = PREDICATES[cond.predicate](bound)
        if not ok:
            reasons.append(reason or cond.describe(bound.as_dict()))
    return reasons


def bind(world: World, instruction: Instruction) -> Bound:
    return Bound(world, object=instruction.obj, ref=instruction.ref, relation=instruction.relation,
                 gripper=instruction.gripper, amount=instruction.amount)


class SkillRun:
    """One instruction's life: `start()` once, then `step()` per tick until `status` is final."""

    def __init__(self, world: World, instruction: Instruction, *, retry_limit: int | None = None) -> None:
        self.world = world
        self.instruction = instruction
        self.spec: SkillSpec = spec_for(instruction.verb)
        self.retry_limit = self.spec.retries if retry_limit is None else retry_limit
        self.bound = bind(world, instruction)
        self.status = "pending"  # pending | running | success | failed | refused
        self.reason: str | None = None
        self.retries = 0
        self.motion: Motion | None = None

    @property
    def final(self) -> bool:
        return self.status in ("success", "failed", "refused")

    def check(self) -> list[str]:
        """Reasons why the preconditions do not hold now (empty: they hold)."""
        return failed_conditions(self.spec.preconditions, self.bound)

    def start(self) -> str:
        kitchen.sync(self.world)
        reasons = self.check()
        if reasons:
            self.status, self.reason = "refused", reasons[0]
            return self.status
        self.bound.before = {"time": self.world.sim_time,
                             "contents": copy.deepcopy(kitchen.state(self.world)["contents"])
                             if kitchen.active(self.world) else {}}
        try:
            self.motion = self._plan()
        except Unreachable as exc:
            self.status, self.reason = "refused", str(exc)
            return self.status
        self.status = "running"
        return self.status

    def _plan(self) -> Motion:
        planner = PLANNERS[self.spec.verb]
        if self.spec.verb == "pick up":
            slip = self.world.noise.grasp_failure > 0 and self.world.rng.random() < self.world.noise.grasp_failure
            if self.instruction.gripper is None:
                self.bound.gripper = None  # choose afresh on every attempt
            return planner(self.bound, slip=slip)
        return planner(self.bound)

    def step(self) -> str:
        """Advance one motion slice; verify and maybe retry when the motion ends."""
        if self.status != "running":
            return self.status
        assert self.motion is not None
        if not self.motion.step():
            return self.status
        kitchen.sync(self.world)  # food cooked while the robot moved or waited; the pan may have moved
        if not self.motion.ok:
            self.status, self.reason = "failed", self.motion.reason
            return self.status
        post = failed_conditions(self.spec.postconditions, self.bound)
        if not post:
            self.status = "success"
            return self.status
        if self.retries < self.retry_limit and not self.check():
            self.retries += 1
            try:
                self.motion = self._plan()
            except Unreachable as exc:
                self.status, self.reason = "failed", f"{post[0]}; retry impossible: {exc}"
            return self.status
        tried = f" after {self.retries} {'retry' if self.retries == 1 else 'retries'}" if self.retries else ""
        self.status, self.reason = "failed", post[0] + tried
        return self.status

    def halt(self) -> None:
        if self.motion is not None:
            self.motion.halt()
            kitchen.sync(self.world)
        if not self.final:
            self.status, self.reason = "failed", "halted"

    def run(self) -> str:
        """Start and run to the end at once (no tree)."""
        if self.start() != "running":
            return self.status
        while self.step() == "running":
            pass
        return self.status
