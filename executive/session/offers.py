"""What the robot offers during a demonstration: matching in the product (seed 4.1, Algorithm 4.2; 5.6).

Two rankings run side by side on the live instructions:
- every known subtask's diagram, seen through the bindings under which the last instructions
  are its first steps (decision.SubtaskMatcher, Algorithm 4.2's per-step rule), with partial
  bindings allowed: from the FIRST matching instruction the robot offers the subtask, its unbound
  parameters shown as `?` (`fetch_put(blue disk, ?)`) for the instructor to choose;
- every task's own diagram (decision.Matcher, Algorithm 4.2 proper) at the level it decides on:
  each time the demonstration completes a subtask call (the whole pattern typed, or a selection
  finished) or says `done`, that call is evidence for the tasks whose diagram would choose it in
  the state it started in. The ranking goes out with the suggestions (`data.tasks`), and among
  offers of equal likelihood those the most likely task uses come first.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from executive.decision import Matcher, SubtaskMatcher
from executive.decision.abstraction import tokenize, unify
from executive.decision.policy import DONE
from executive.memory import Library
from executive.session.learning import subtask_library, task_policies


@dataclass(frozen=True)
class _Options:
    options: tuple[str, ...]


class _TaskLevel:
    """A task policy as Algorithm 4.2's Matcher sees it: the options its own diagram picks in a state."""

    def __init__(self, policy) -> None:
        self.policy = policy

    def decide(self, state: Mapping[str, Any]) -> _Options:
        choice = self.policy.decide(state, [self.policy.root()])
        if choice.chosen:
            return _Options((choice.text,))
        return _Options(tuple(choice.options))


@dataclass
class Offer:
    """One suggestion as published (`suggestions` feedback, docs/protocol.md)."""

    call: str
    name: str
    parameters: dict[str, str]
    unbound: list[str]
    likelihood: float
    matched: int
    tasks: list[str] = field(default_factory=list)  # the tasks whose policy uses this subtask

    def to_json(self) -> dict:
        return {"call": self.call, "name": self.name, "parameters": dict(self.parameters), "unbound": list(self.unbound),
                "likelihood": self.likelihood, "matched": self.matched, "tasks": list(self.tasks)}


class LiveMatcher:
    """The teaching session's `matcher`: observe(state, instruction), reset(), suggestions(), ranking()."""

    def __init__(self, subtasks: SubtaskMatcher, policies: list) -> None:
        self.subtasks = SubtaskMatcher(dict(zip(subtasks.subtasks, zip(subtasks.subtasks.values(),
                                                                          (subtasks.diagrams[n] for n in subtasks.subtasks)))),
                                       partial=True, eps=subtasks.eps)
        self.users = {name: sorted(p.task for p in policies if name in getattr(p, "subtasks", {}))
                      for name in self.subtasks.subtasks}
        levels = {p.task: _TaskLevel(p) for p in policies}
        self.tasks = Matcher(levels) if levels else None
        self._pending: list[tuple[dict, str]] = []  # (state, instruction) since the last task-level step

    def reset(self) -> None:
        """A selected subtask finished (the call is observed by `observe_call`)."""
        self.subtasks.reset()
        self._pending.clear()

    def observe(self, state: Mapping[str, Any], instruction: str) -> None:
        self.subtasks.observe(state, instruction)
        if self.tasks is None:
            return
        if instruction.strip() == DONE:
            self.tasks.observe(state, DONE)
            self._pending.clear()
            return
        self._pending.append((dict(state), instruction))
        for name, st in self.subtasks.subtasks.items():  # a whole pattern typed: the task level took a step
            k = len(st.flat)
            if len(self._pending) < k:
                continue
            recent = self._pending[-k:]
            binding = unify([tokenize(t) for t in st.flat], [tokenize(t) for _s, t in recent], st.params)
            if binding is not None and set(binding) == set(st.params):
                self.observe_call(recent[0][0], st.call([binding[p] for p in st.params]))
                return

    def observe_call(self, state: Mapping[str, Any], call: str) -> None:
        if self.tasks is not None:
            self.tasks.observe(state, call)
        self._pending.clear()

    def ranking(self) -> list[dict]:
        """The tasks, most likely first (Algorithm 4.2), once the demonstration has shown anything."""
        if self.tasks is None or not self.tasks.observations:
            return []
        return [{"task": t, "likelihood": round(p, 4)} for t, p in self.tasks.ranking()]

    def suggestions(self) -> list[Offer]:
        order = {r["task"]: i for i, r in enumerate(self.ranking())}
        out = []
        for s in self.subtasks.suggestions():
            st = self.subtasks.subtasks[s.name]
            out.append(Offer(s.call, s.name, dict(s.parameters), [p for p in st.params if p not in s.parameters],
                             s.likelihood, s.matched, self.users.get(s.name, [])))
        best = lambda o: min((order.get(t, len(order)) for t in o.tasks), default=len(order))  # noqa: E731
        out.sort(key=lambda o: (-round(o.likelihood, 9), -o.matched, len(o.unbound), best(o), o.name))
        return out


def offers_for(library: Library):
    """(LiveMatcher, a policy able to run the subtasks) for a demonstration; (None, None) when the
    library knows no subtask yet. Read on the main thread (SQLite)."""
    matcher, runner = subtask_library(library)
    if matcher is None:
        return None, None
    return LiveMatcher(matcher, task_policies(library)), runner
