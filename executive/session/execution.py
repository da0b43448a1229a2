"""An autonomous run: the Decide node drives the tree; help requests, corrections and interrupts.

Used by `executive execute` (in-process, as fast as it can; a help request ends the run with
`needs_help`) and by the daemon (ticked on its clock; a help request waits for a correction).
Every Step is written to the library when it ends; help requests, corrections and interrupts are
events of the execution record, so a run can be replayed and inspected afterwards.

Corrections cannot hurt: one is checked like an instruction (parsed, then the preconditions of
the step it asks for, in the world it would run in) before anything changes, and a refused one
changes no diagram and stores nothing. A policy that brings the robot back to a state it was in
and makes the same choice there again would loop forever (it decides from the State alone), so
`LoopGuard` turns that choice into a help request with reason `loop` at the first revisit.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

from py_trees.common import Status as TreeStatus

from executive.bt.decide import Decide
from executive.bt.tree import Runner, new_namespace
from executive.decision.policy import Choice, Frame
from executive.hw.perception import perceive, true_placement
from executive.hw.world import Snapshot, World
from executive.language import LanguageError, parse, parse_option
from executive.memory import Library
from executive.session.learning import frames_to_json
from executive.session.poses import record_pose
from executive.skills.run import SkillRun
from executive.vocabulary import DONE, ChosenBy, Outcome, Reason, Status, Step, SubtaskCall

LOOP = Reason.LOOP  # help reason: a state revisited with the same choice within one run


def state_key(state) -> tuple:
    return tuple(sorted(dict(state).items()))


class LoopGuard:
    """The policy as the Decide node sees it, plus memory of (state, call stack, choice) within one run.

    The policy decides from the State and the stack alone, so the same choice in a state already
    seen with the same stack repeats forever: that revisit becomes a `loop` help request (its
    option is the repeated choice). `forget()` after a correction, since the policy changed.
    """

    def __init__(self, policy) -> None:
        self.policy = policy
        self.seen: set[tuple] = set()

    def __getattr__(self, name):
        return getattr(self.policy, name)

    def forget(self) -> None:
        self.seen.clear()

    def decide(self, state, stack: list[Frame]) -> Choice:
        choice = self.policy.decide(state, stack)
        if not choice.chosen or choice.action not in ("instruction", "call"):
            return choice
        key = (state_key(state), tuple(stack), choice.text)
        if key in self.seen:
            return Choice(LOOP, options=(choice.text,), diagram=choice.diagram, utilities=dict(choice.utilities))
        self.seen.add(key)
        return choice

Notify = Callable[[str, str, dict], None]  # (feedback kind, text, data)


@dataclass
class _Taken:
    snapshot: Snapshot
    stack: list[Frame]
    step: Step
    state: dict


@dataclass
class RunResult:
    outcome: Outcome = Outcome.RUNNING
    reason: Reason | None = None
    options: list[str] = field(default_factory=list)


class ExecutionSession:
    def __init__(self, world: World, policy, library: Library | None, *, task: str, scenario: str,
                 instructor: str | None = None, max_steps: int = 200, wait_for_help: bool = False,
                 notify: Notify | None = None, on_diagram_update: Callable[[str, object], None] | None = None,
                 slices_per_tick: int = 4, meta: dict | None = None) -> None:
        self.world = world
        self.policy = policy
        self.library = library
        self.task = task
        self.scenario = scenario
        self.instructor = instructor
        self.max_steps = max_steps
        self.wait_for_help = wait_for_help
        self.notify = notify or (lambda kind, text, data: None)
        self.on_diagram_update = on_diagram_update
        self.meta = meta or {}
        namespace = new_namespace()
        self.guard = LoopGuard(policy)
        self.decide = Decide(self.guard, world.scenario.lexicon(), namespace=namespace, on_help=self._on_help)
        self.runner = Runner(world, slices_per_tick=slices_per_tick, source=self.decide, namespace=namespace)
        self.result = RunResult()
        self.steps: list[Step] = []
        self.taken: list[_Taken] = []
        self.record_id: str | None = None
        self._pending: _Taken | None = None  # snapshot/state at the start of the step now in progress
        self._help_state: dict | None = None
        self._help_stack: list[Frame] | None = None
        self.started = time.time()

    # -- lifecycle ------------------------------------------------------------------------------
    def start(self) -> str | None:
        self.initial_state = perceive(self.world).to_dict()
        if self.library is not None:
            self.record_id = self.library.start_record("execution", self.task, self.scenario, self.instructor,
                                                       self.initial_state,
                                                       {**self.meta, "goal": self.world.goal_name})
            record_pose(self.library, self.record_id, self.world, None)  # replay checks poses against these
        return self.record_id

    @property
    def finished(self) -> bool:
        return self.result.outcome != Outcome.RUNNING

    @property
    def waiting(self) -> bool:
        return self.decide.help is not None

    def _event(self, kind: str, data: dict) -> None:
        if self.library is not None and self.record_id is not None:
            self.library.add_event(self.record_id, kind, data)

    def _on_help(self, choice: Choice, stack: list[Frame]) -> None:
        self._help_state = self._pending.state if self._pending else perceive(self.world).to_dict()
        self._help_stack = stack
        choices = self.policy.choices(stack)
        data = {"reason": choice.kind, "options": list(choice.options), "diagram": choice.diagram,
                "state": self._help_state, "choices": choices, "depth": len(stack)}
        self._event("help", data)
        if choice.kind == Reason.AMBIGUOUS:
            text = "ambiguous: the best options tie: " + ", ".join(choice.options)
        elif choice.kind == LOOP:
            text = (f"loop: back in a state already visited, about to repeat '{choice.options[0]}'; what now?"
                    if choice.options else "loop: the subtask calls go round in a cycle; what now?")
        else:
            text = "unknown state: no demonstration covers this state"
        self.notify("help", text, data)
        if not self.wait_for_help:
            self._finish(Outcome.NEEDS_HELP, Reason(choice.kind), list(choice.options))

    def tick(self) -> Outcome:
        """One tree tick; returns the run's outcome so far (`running` until it ends)."""
        if self.finished or self.runner.paused:
            return self.result.outcome
        if self.runner.step_node.status != TreeStatus.RUNNING:
            state = perceive(self.world)
            self.runner.bb.state = state
            self._pending = _Taken(self.world.snapshot(), list(self.decide.stack), None, state.to_dict())  # type: ignore[arg-type]
        self.runner.tick()
        if not self.finished and self.runner.step_done():
            self._step_ended()
        return self.result.outcome

    def run(self, max_ticks: int = 1_000_000) -> RunResult:
        for _ in range(max_ticks):
            if self.tick() != Outcome.RUNNING:
                break
        return self.result

    def _step_ended(self) -> None:
        bb = self.decide.bb
        outcome = self.runner.outcome()
        instruction = bb.instruction
        after = perceive(self.world).to_dict()
        status = Status(outcome.status) if outcome else Status.FAILED
        step = Step(index=len(self.steps), instruction=instruction.text, chosen_by=bb.chosen_by,
                    instructor=self.instructor if bb.chosen_by == ChosenBy.INSTRUCTOR else None,
                    result=status, reason=outcome.reason if outcome else None,
                    state_before=self._pending.state if self._pending else after, state_after=after,
                    retries=outcome.retries if outcome else 0, started_at=time.time(), parent=bb.parent)
        self.steps.append(step)
        if self.library is not None and self.record_id is not None:
            self.library.append_step(self.record_id, step)
            record_pose(self.library, self.record_id, self.world, step.index, step.instruction)
        assert self._pending is not None
        self.taken.append(_Taken(self._pending.snapshot, self._pending.stack, step, self._pending.state))
        kind = "success" if status == Status.SUCCESS else "error"
        self.notify(kind, f"{instruction.text}: {status}" + (f" ({step.reason})" if step.reason else ""),
                    {"step": step.index, "instruction": instruction.text, "chosen_by": step.chosen_by,
                     "result": status, "reason": step.reason})
        if status == Status.REFUSED:
            self._finish(Outcome.FAILED, Reason.PRECONDITION)
        elif status == Status.FAILED:
            self._finish(Outcome.FAILED, Reason.POSTCONDITION if step.reason and step.reason != Reason.HALTED
                         else Reason.FAILED)
        elif bb.finished:
            self._finish(Outcome.SUCCESS, None)
        elif len(self.steps) >= self.max_steps:
            self._finish(Outcome.FAILED, Reason.MAX_STEPS)

    def _finish(self, outcome: Outcome, reason: Reason | None, options: list[str] | None = None) -> None:
        self.result = RunResult(outcome, reason, options or [])
        if self.library is not None and self.record_id is not None:
            self.library.finish(self.record_id, self.to_json())

    # -- operator commands ------------------------------------------------------------------------
    def correct(self, text: str, instructor: str | None = None) -> str | None:
        """Answer the help request, or replace the step just taken. Returns an error text or None."""
        if self.finished and self.result.outcome != Outcome.NEEDS_HELP:
            return f"no autonomous run in progress (the last one ended {self.result.outcome})"
        try:
            text = parse_option(text, self.world.scenario.lexicon()).text
        except LanguageError as exc:
            return str(exc)
        if "(" in text:
            try:
                self.policy.frame_for_call(text, list(self.decide.stack))
            except (KeyError, ValueError) as exc:
                return str(exc).strip("'\"")
        if self.waiting:
            state, stack = self._help_state or {}, self._help_stack or list(self.decide.stack)
            refused = self._refusal(text, state, stack)
            if refused:
                return refused
            repeated = self.decide.help.options if self.decide.help is not None and self.decide.help.kind == LOOP \
                else ()
            changed = self.policy.correct(state, stack, text, repeated[0] if repeated else None)
            self._event("correction", {"text": text, "instructor": instructor, "answers": "help", "state": state,
                                       "stack": frames_to_json(stack)})
            self.decide.give_answer(text)
        else:
            last = self.runner.outcome()
            halted = self.runner.paused and last is not None and last.reason == Reason.HALTED
            if self.runner.busy() or halted:
                # the step in motion (or halted by a pause) is the one being replaced
                base = self._pending
                wrong = self.decide.bb.instruction.text
            elif self.taken:
                base = self.taken[-1]
                wrong = base.step.instruction
            else:
                return "nothing to correct yet: the robot has not taken a step"
            assert base is not None
            refused = self._refusal_at(base, text)
            if refused:
                return refused
            self._take_back(base)
            self.world.restore(base.snapshot)
            self.decide.stack = list(base.stack)
            self.decide.bb.finished = False
            changed = self.policy.correct(base.state, base.stack, text, wrong)
            self._event("correction", {"text": text, "instructor": instructor, "replaces": wrong, "state": base.state,
                                       "stack": frames_to_json(base.stack)})
            self.decide.give_answer(text)
            self.runner.root.stop(TreeStatus.INVALID)
        if self.result.outcome == Outcome.NEEDS_HELP:
            self.result = RunResult()
        self.guard.forget()  # the policy changed: what it chose before says nothing about a loop now
        for name in changed:
            if self.on_diagram_update is not None:
                self.on_diagram_update(name, self.policy.diagrams[name])
        return None

    # -- checking a correction before it is accepted -----------------------------------------------
    def _first_instruction(self, text: str, state: dict, stack: list[Frame]):
        """The primitive a correction asks for first: itself, or a called subtask's first step (None
        when that subtask's diagram cannot say here; then there is nothing to check in advance)."""
        option = parse_option(text, self.world.scenario.lexicon())
        if not isinstance(option, SubtaskCall):
            return option
        stack = [*stack, self.policy.frame_for_call(option.text, stack)]
        for _ in range(16):
            choice = self.policy.decide(state, stack)
            if not choice.chosen or choice.action in ("return", "finish"):
                return None
            if choice.action == "call":
                stack.append(self.policy.frame_for_call(choice.text, stack))
                continue
            return parse(choice.text, self.world.scenario.lexicon())
        return None

    def _refusal(self, text: str, state: dict, stack: list[Frame]) -> str | None:
        """Why `text` cannot run in the live world now (None: it can), as an instruction would be refused."""
        try:
            instruction = self._first_instruction(text, state, stack)
        except (KeyError, ValueError, LanguageError) as exc:
            return str(exc).strip("'\"")
        if instruction is None or instruction.verb == DONE:
            return None
        reason = self.runner.unsupported(instruction)
        if reason:
            return reason
        reasons = SkillRun(self.world, instruction).check()
        if reasons:
            first = f" (its first step '{instruction.text}')" if instruction.text != text else ""
            return f"correction '{text}' refused{first}: {reasons[0]}"
        return None

    def _refusal_at(self, base: _Taken, text: str) -> str | None:
        """As `_refusal`, in the world as it was before the step being replaced; the world is put back."""
        now = self.world.snapshot()
        self.world.restore(base.snapshot)
        try:
            return self._refusal(text, base.state, base.stack)
        finally:
            self.world.restore(now)

    def _take_back(self, base: _Taken) -> None:
        """Withdraw the step being replaced: halt it if it is in motion, else drop it from the record."""
        if base is self._pending:
            last = self.runner.outcome()
            if not (self.runner.paused and last is not None and last.reason == Reason.HALTED):
                self.runner.halt()
            self.runner.bb.outcome = None
            return
        self.taken.pop()
        if self.library is not None and self.record_id is not None:
            self.library.drop_last_step(self.record_id)
        self.steps.remove(base.step)

    def pause(self) -> None:
        self.runner.pause()
        if self.runner.busy() or self.runner.step_node.status == TreeStatus.RUNNING:
            self.runner.tick()  # the guard fails: the running leaf is halted now
        self._event("interrupt", {"action": "pause"})

    def resume(self) -> None:
        """Re-run the halted step from the consistent state before it."""
        halted = self.runner.outcome()
        if halted is not None and halted.reason == Reason.HALTED and self._pending is not None:
            self.world.restore(self._pending.snapshot)
            self.decide.give_answer(halted.instruction.text, self.decide.bb.chosen_by)
        self.runner.resume()
        self._event("interrupt", {"action": "resume"})

    def stop(self) -> None:
        if self.runner.busy():
            self.runner.halt()
        self._event("interrupt", {"action": "stop"})
        self._finish(Outcome.STOPPED, None)

    # -- output -------------------------------------------------------------------------------------
    def to_json(self) -> dict:
        """The `execute --json` object of PROTOCOL.md."""
        return {
            "outcome": self.result.outcome,
            "goal_reached": self.world.goal_reached(),
            "reason": self.result.reason,
            "options": list(self.result.options),
            "steps": [{"instruction": s.instruction, "chosen_by": s.chosen_by, "result": s.result}
                      for s in self.steps],
            "final_state": true_placement(self.world),
        }
