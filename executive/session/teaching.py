"""A teaching session: instructions in, Steps out, every Step in the library before it is reported.

Used by `executive demonstrate` (scripts) and by the daemon (instructions over Zenoh), so both
produce exactly the same record for the same instructions. Measures follow the seed (section
6.1.2.4): `instructions` = commands sent (valid + bad, undo not included), `valid` = commands that
made the robot act, `bad` = commands refused (unknown words, failed preconditions), `undo`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

from executive.bt.tree import Runner
from executive.hw.perception import perceive
from executive.hw.world import Snapshot, World
from executive.language import LanguageError, parse
from executive.memory import Library
from executive.vocabulary import Instruction, Step


@dataclass
class CommandResult:
    text: str
    status: str  # success | failed | refused | undone
    reason: str | None = None
    step: Step | None = None
    instruction: Instruction | None = None


@dataclass
class Measures:
    instructions: int = 0
    valid: int = 0
    bad: int = 0
    undo: int = 0
    retries: int = 0
    sim_time: float = 0.0
    wall_time: float = 0.0


@dataclass
class _Done:
    snapshot: Snapshot
    step: Step


class TeachingSession:
    """One demonstration on one world. `start()`, then `command(text)` per instruction, then `finish()`."""

    def __init__(self, world: World, library: Library | None, *, task: str, instructor: str | None,
                 scenario: str, runner: Runner | None = None, meta: dict | None = None) -> None:
        self.world = world
        self.library = library
        self.task = task
        self.instructor = instructor
        self.scenario = scenario
        self.runner = runner or Runner(world)
        self.meta = meta or {}
        self.record_id: str | None = None
        self.measures = Measures()
        self.steps: list[Step] = []  # what the record holds now (undone steps removed)
        self._undo: list[_Done] = []
        self._t0: float | None = None
        self._sim0 = world.sim_time
        self.finished = False

    # -- lifecycle ------------------------------------------------------------------------------
    def start(self) -> str | None:
        self.initial_state = perceive(self.world)
        if self.library is not None:
            self.record_id = self.library.start_record(
                "demonstration", self.task, self.scenario, self.instructor, self.initial_state.to_dict(),
                {**self.meta, "goal": self.world.goal_name})
        return self.record_id

    def _store(self, step: Step) -> None:
        if self.library is not None and self.record_id is not None:
            self.library.append_step(self.record_id, step)
        self.steps.append(step)

    def command(self, text: str) -> CommandResult:
        """One instruction as the instructor typed it (or `undo`)."""
        if self._t0 is None:
            self._t0 = time.time()
        if text.strip().lower() == "undo":
            return self.undo()
        self.measures.instructions += 1
        before = perceive(self.world)
        started, sim0 = time.time(), self.world.sim_time
        try:
            instruction = parse(text, self.world.scenario.lexicon())
        except LanguageError as exc:
            return self._refuse(text, str(exc), before, started)
        if instruction.verb == "done":
            # the instructor pressing Finished; `finish()` records the terminal decision
            self.measures.instructions -= 1
            return CommandResult(text, "success", None, None, instruction)
        snap = self.world.snapshot()
        outcome = self.runner.execute(instruction)
        if outcome.status == "refused":
            return self._refuse(instruction.text, outcome.reason or "refused", before, started)
        self.measures.valid += 1
        self.measures.retries += outcome.retries
        step = Step(index=len(self.steps), instruction=instruction.text, chosen_by="instructor",
                    instructor=self.instructor, result=outcome.status, reason=outcome.reason,
                    state_before=before.to_dict(), state_after=perceive(self.world).to_dict(),
                    retries=outcome.retries, sim_time=self.world.sim_time - sim0,
                    wall_time=time.time() - started, started_at=started)
        self._store(step)
        self._undo.append(_Done(snap, step))
        return CommandResult(instruction.text, outcome.status, outcome.reason, step, instruction)

    def _refuse(self, text: str, reason: str, before, started: float) -> CommandResult:
        self.measures.bad += 1
        step = Step(index=len(self.steps), instruction=text, chosen_by="instructor", instructor=self.instructor,
                    result="refused", reason=reason, state_before=before.to_dict(), state_after=before.to_dict(),
                    wall_time=time.time() - started, started_at=started)
        self._store(step)
        return CommandResult(text, "refused", reason, step)

    def undo(self) -> CommandResult:
        """Withdraw the newest executed step: the world and the record go back to before it."""
        if not self._undo:
            return CommandResult("undo", "refused", "nothing to undo: no instruction has been executed yet")
        done = self._undo.pop()
        self.world.restore(done.snapshot)
        self.measures.undo += 1
        if self.library is not None and self.record_id is not None:
            self.library.drop_last_step(self.record_id)
        self.steps.remove(done.step)
        return CommandResult("undo", "undone", None, done.step)

    def summary(self) -> dict:
        m = self.measures
        return {"task": self.task, "instructor": self.instructor, "instructions": m.instructions,
                "valid": m.valid, "bad": m.bad, "undo": m.undo, "goal_reached": self.world.goal_reached()}

    def finish(self) -> dict:
        """The instructor pressed Finished: record the terminal `done` at the final state."""
        final = perceive(self.world).to_dict()
        self._store(Step(index=len(self.steps), instruction="done", chosen_by="instructor",
                         instructor=self.instructor, result="success", state_before=final, state_after=final,
                         started_at=time.time()))
        self.measures.sim_time = self.world.sim_time - self._sim0
        self.measures.wall_time = (time.time() - self._t0) if self._t0 else 0.0
        summary = self.summary()
        if self.library is not None and self.record_id is not None:
            self.library.finish(self.record_id, {**summary, "sim_time": self.measures.sim_time,
                                                 "wall_time": self.measures.wall_time,
                                                 "retries": self.measures.retries,
                                                 "unmet": self.world.goal_unmet()})
        self.finished = True
        return summary

    def abort(self) -> None:
        """Leave the record incomplete (never learned from) and stop."""
        if self.library is not None and self.record_id is not None:
            self.library.add_event(self.record_id, "abort", {})
        self.finished = True
