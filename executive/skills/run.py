"""Running one instruction as a skill: check, plan, step, verify, retry — and compare with the effects.

Semantics (see docs/pre_postconditions.md):

| phase | outcome |
|---|---|
| a precondition is false | `refused` with that condition's reason; the world is untouched |
| planning fails (unreachable) | `refused` with the reason; the world is untouched |
| motion stops part-way (collision, halt) | `failed` with the reason |
| a postcondition is false and every precondition still holds | retry (re-plan, run again), up to `retries` |
| a postcondition is false otherwise, or retries are used up | `failed` with the postcondition's reason |
| every postcondition holds | `success`; the State predicted from the effects is compared with perception, and every feature that differs is reported in `surprises` |
"""

from __future__ import annotations

import logging

import executive.skills.library  # noqa: F401  (registers the generic basis behaviours)
from executive.hw import domain as domains
from executive.hw.motion import Motion, Unreachable
from executive.hw.perception import perceive
from executive.hw.world import World
from executive.skills import effects
from executive.skills.bound import Before, Bound
from executive.skills.registry import GUARDS, PREDICATES, Skill, skill_for
from executive.skills.spec import Condition, SkillSpec
from executive.vocabulary import Instruction, Value

log = logging.getLogger("executive.skills")


def applies(cond: Condition, world: World) -> bool:
    """Whether a guarded condition is checked in this world (guards are looked up, never parsed)."""
    return cond.when is None or GUARDS[cond.when](world)


def failed_conditions(conds: tuple[Condition, ...], bound: Bound) -> list[str]:
    reasons = []
    for cond in conds:
        if not applies(cond, bound.world):
            continue
        ok, reason = PREDICATES[cond.predicate](bound)
        if not ok:
            reasons.append(reason or cond.describe(bound.as_dict()))
    return reasons


def bind(world: World, instruction: Instruction) -> Bound:
    return Bound.of(world, instruction)


class SkillRun:
    """One instruction's life: `start()` once, then `step()` per tick until `status` is final."""

    def __init__(self, world: World, instruction: Instruction, *, retry_limit: int | None = None) -> None:
        self.world = world
        self.instruction = instruction
        self.skill: Skill = skill_for(instruction.verb)
        self.spec: SkillSpec = self.skill.spec
        self.retry_limit = self.spec.retries if retry_limit is None else retry_limit
        self.bound = bind(world, instruction)
        self.status = "pending"  # pending | running | success | failed | refused
        self.reason: str | None = None
        self.retries = 0
        self.motion: Motion | None = None
        #: what the effects predicted and perception did not show, after a success
        self.predicted: dict[str, Value] = {}
        self.surprises: list[str] = []

    @property
    def final(self) -> bool:
        return self.status in ("success", "failed", "refused")

    def check(self) -> list[str]:
        """Reasons why the preconditions do not hold now (empty: they hold)."""
        if "object" in self.spec.roles and self.bound.object is None:
            return [f"'{self.spec.verb}' needs an object: {self.spec.verb} OBJECT"]
        return failed_conditions(self.spec.preconditions, self.bound)

    def start(self) -> str:
        self.world.advance()
        reasons = self.check()
        if reasons:
            self.status, self.reason = "refused", reasons[0]
            return self.status
        self.bound.before = Before(self.world.sim_time, perceive(self.world, exact=True),
                                   {name: domains.copy_state(s) for name, s in self.world.domain_states.items()})
        try:
            self.motion = self._plan()
        except Unreachable as exc:
            self.status, self.reason = "refused", str(exc)
            return self.status
        self.status = "running"
        return self.status

    def _plan(self) -> Motion:
        # roles a planner binds are chosen afresh on every attempt (another arm after a slip)
        self.bound.gripper = self.instruction.gripper
        self.bound.support = None
        return self.skill.planner(self.bound)

    def step(self) -> str:
        """Advance one motion slice; verify and maybe retry when the motion ends."""
        if self.status != "running":
            return self.status
        assert self.motion is not None
        if not self.motion.step():
            return self.status
        self.world.advance()  # a domain's process caught up with the time the motion took
        if not self.motion.ok:
            self.status, self.reason = "failed", self.motion.reason
            return self.status
        post = failed_conditions(self.spec.postconditions, self.bound)
        if not post:
            self.status = "success"
            self._compare_effects()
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

    def _compare_effects(self) -> None:
        before = self.bound.start.state
        self.predicted = effects.predict(self.skill, self.bound, before)
        self.surprises = effects.surprises(self.predicted, perceive(self.world, exact=True))
        for s in self.surprises:
            log.warning("%s: %s", self.instruction.text, s)

    def halt(self) -> None:
        if self.motion is not None:
            self.motion.halt()
            self.world.advance()
        if not self.final:
            self.status, self.reason = "failed", "halted"

    def run(self) -> str:
        """Start and run to the end at once (no tree)."""
        if self.start() != "running":
            return self.status
        while self.step() == "running":
            pass
        return self.status
