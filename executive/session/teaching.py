"""A teaching session: instructions in, Steps out, every Step in the library before it is reported.

Used by `executive demonstrate` (scripts) and by the daemon (instructions over Zenoh), so both
produce exactly the same record for the same instructions. Measures follow the seed (section
6.1.2.4): `instructions` = commands sent (valid + bad, undo not included), `valid` = commands that
made the robot act, `bad` = commands refused (unknown words, failed preconditions), `undo`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

import py_trees

from executive.bt.tree import Runner
from executive.decision.policy import Action, Frame, Policy, resolve
from executive.hw.perception import perceive
from executive.hw.world import Snapshot, World
from executive.language import LanguageError, is_undo, parse
from executive.memory import Library
from executive.scenario import left_of_home
from executive.session.poses import pose_event, record_pose
from executive.skills.run import SkillRun
from executive.vocabulary import CALL_RE, Instruction, Step

#: the most steps one selected subtask call may run before it is stopped (a call whose parameters make
#: it repeat itself would otherwise run ~600 steps a second until someone sends stop)
SELECT_STEP_BUDGET = 200


def onto_the_stack(world: World, instruction: Instruction) -> Instruction:
    """'put the blue disk on the green disk' with the green disk on top of the right peg's stack means
    'put blue disk on right peg' (what the robot does and the step recorded): a thing without a flat
    top takes nothing on itself, but the peg its stack stands on does (on a table things lie side by
    side, so "on the olive oil" is not "on the table"). Anything else is left as
    said, for the skill's preconditions to accept or refuse with their reason (a disk under another
    one, a thing held, a flat top that carries things itself)."""
    ref = instruction.ref
    if instruction.verb != "put" or instruction.relation != "on" or ref not in world.objects \
            or ref == instruction.obj or world.objects[ref].spec.flat_top or world.holder_of(ref) is not None:
        return instruction
    under = world.support(ref)
    fixture = world.fixtures.get(under)
    if fixture is None or fixture.spec.kind != "peg" or world.on_top_of(ref):  # (a table's things lie side by side)
        return instruction
    return replace(instruction, ref=under)


@dataclass
class CommandResult:
    text: str
    status: str  # success | failed | refused | undone
    reason: str | None = None
    step: Step | None = None
    instruction: Instruction | None = None
    #: features the skill's effects predicted that perception reports otherwise (see skills/effects.py)
    surprises: tuple[str, ...] = ()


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


@dataclass
class _Running:
    """The instruction in progress: what it is, where it started, and who chose it."""

    instruction: Instruction
    #: the State when it began; None until the first poll perceives it (nothing moves in between, and
    #: the verdict should not wait for a reading only the step's record needs)
    before: object
    started: float
    sim0: float
    snapshot: Snapshot | None = None  # taken by the first poll, before anything moves
    chosen_by: str = "instructor"
    parent: str | None = None


@dataclass
class _Selected:
    """A known subtask the instructor selected: its diagram decides until its `done`."""

    policy: Policy
    stack: list[Frame]
    call: str
    seen: set = field(default_factory=set)  # (state, stack, choice) already taken: a revisit is a loop
    start: dict = field(default_factory=dict)  # the State it was selected in (task-level evidence)
    steps: int = 0  # steps run for this call, bounded by SELECT_STEP_BUDGET


class TeachingSession:
    """One demonstration on one world. `start()`, then `command(text)` per instruction, then `finish()`."""

    def __init__(self, world: World, library: Library | None, *, task: str, instructor: str | None,
                 scenario: str, runner: Runner | None = None, meta: dict | None = None,
                 keep: int | None = None) -> None:
        self.world = world
        #: how many steps (and undo snapshots) to keep in memory; None = all. A session outside a
        #: demonstration records nothing, so the daemon keeps only the last (memory stays flat)
        self.keep = keep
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
        self._current: _Running | None = None
        self._selected: _Selected | None = None
        self.matcher = None  # a decision.SubtaskMatcher over known subtasks, if the caller gives one
        self.library_policy = None  # a policy that can run those subtasks (see learning.subtask_library)
        self.finished = False
        #: the thing, the movable object and the fixture the instructor named last: what "it" means next
        self.it: str | None = None
        self.it_object: str | None = None
        self.it_fixture: str | None = None
        #: the movable thing last picked up, put, poured or worked on (not only gone to): what "another" is not
        self.it_used: str | None = None
        #: what was last poured or put into, or stirred: what "stir it" means
        self.it_into: str | None = None
        #: where each thing was when the robot last picked it up (relation, place): what "put it back" means
        self.came_from: dict[str, tuple[str, str]] = {}

    # -- lifecycle ------------------------------------------------------------------------------
    def start(self) -> str | None:
        self.initial_state = perceive(self.world)
        if self.library is not None:
            self.record_id = self.library.start_record(
                "demonstration", self.task, self.scenario, self.instructor, self.initial_state.to_dict(),
                {**self.meta, "goal": self.world.goal_name})
            record_pose(self.library, self.record_id, self.world, None)  # replay checks poses against these
        return self.record_id

    def _store(self, step: Step, stored: bool = False) -> None:
        if not stored and self.library is not None and self.record_id is not None:
            self.library.append_step(self.record_id, step)
            record_pose(self.library, self.record_id, self.world, step.index, step.instruction)
        self.steps.append(step)
        if self.keep is not None:
            del self.steps[:-self.keep or len(self.steps)]
            del self._undo[:-self.keep or len(self._undo)]

    def command(self, text: str) -> CommandResult:
        """One instruction as the instructor typed it (or `undo`, or a subtask call), run to its end."""
        result = self.begin(text)
        while result.status == "running":
            result = self.poll() or result
        return result

    def run_selected(self, call: str) -> CommandResult:
        result = self.select(call)
        while result.status == "running":
            result = self.poll() or result
        return result

    @property
    def busy(self) -> bool:
        return self._current is not None

    @property
    def running(self) -> str | None:
        """The instruction in motion now, if any."""
        return self._current.instruction.text if self._current is not None else None

    def begin(self, text: str) -> CommandResult:
        """Start one instruction: refusals come back at once (status `refused`), else `running`.

        The preconditions are checked here, on the live world, so a bad command is refused in the
        verdict itself (the seed's immediate error cue); planning and motion start at the next tick.
        """
        if self._current is not None:
            self.measures.instructions += 1
            return self._refuse(text, f"the robot is busy with '{self._current.instruction.text}'; wait until it has"
                                      " finished (its success or error feedback)", perceive(self.world), time.time())
        if self._t0 is None:
            self._t0 = time.time()
        if is_undo(text):  # "Undo.", "undo please", "undo that": the Undo button's undo
            return self.undo()
        self.measures.instructions += 1
        # a noisy perception draws from the world's generator, so it keeps its place in the sequence
        before = perceive(self.world) if self.world.noise.misdetection > 0 else None
        started, sim0 = time.time(), self.world.sim_time
        if CALL_RE.match(text.strip()):
            return self.select(text.strip(), _counted=True)
        held = tuple(h.obj for h in self.world.held.values())
        try:
            instruction = parse(text, self.world.scenario.lexicon(), it=self.it, it_object=self.it_object,
                                it_fixture=self.it_fixture, holding=held, focus=lambda: self._focus(held),
                                uncovered=self._uncovered, came_from=self.came_from.get, it_into=self.it_into,
                                lateral=self._lateral, used=(self.it_used,) if self.it_used else ())
        except LanguageError as exc:
            return self._refuse(text, str(exc), before, started)
        if instruction.verb == "done":
            # the instructor pressing Finished; `finish()` records the terminal decision
            self.measures.instructions -= 1
            return CommandResult(text, "success", None, None, instruction)
        instruction = onto_the_stack(self.world, instruction)
        reason = self.runner.unsupported(instruction)
        if reason:
            return self._refuse(instruction.text, reason, before, started)
        return self._start(instruction, before, started, sim0)

    def _remember_place(self, obj: str | None, place) -> None:
        """Where `obj` lay before the pick (its perceived support): a fixture with the relation it takes
        things by (a bin: in), or a flat-topped object (on)."""
        w = self.world
        if obj is None or not isinstance(place, str):
            return
        if place in w.fixtures and w.fixtures[place].spec.accepts:
            self.came_from[obj] = (w.fixtures[place].spec.accepts[0], place)
        elif place in w.objects and w.objects[place].spec.flat_top:
            self.came_from[obj] = ("on", place)

    def _lateral(self) -> tuple[tuple[str, float], ...]:
        """Where the things not held lie now, metres left of the robot's home ("the leftmost box")."""
        w, home = self.world, self.world.scenario.robot.home
        return tuple((n, left_of_home(home, tuple(w.object_pose(n)[0][:2]))) for n in w.objects if w.holder_of(n) is None)

    def _uncovered(self) -> tuple[str, ...]:
        """The things "the top disk" can be: not held, nothing stacked on them."""
        w = self.world
        return tuple(n for n in w.objects if w.holder_of(n) is None and not w.on_top_of(n) and not w.resting_on_top(n))

    def _focus(self, held: tuple[str, ...]) -> tuple[tuple[str, ...], ...]:
        """What "the plate" can mean when there are six (language.parse's focus), nearest first: what
        the robot holds, the things named last, what lies in the arms' reach from where it stands."""
        named = tuple(n for n in (self.it_object, self.it, self.it_fixture) if n is not None)
        reach = tuple(n for n in self.world.objects if n not in held and self.world.in_reach(n))
        return held, named, reach

    def _start(self, instruction: Instruction, before, started: float, sim0: float, chosen_by: str = "instructor",
               parent: str | None = None) -> CommandResult:
        reasons = SkillRun(self.world, instruction).check()
        if reasons:
            return self._refuse(instruction.text, reasons[0], before, started, chosen_by, parent)
        self._current = _Running(instruction, before, started, sim0, None, chosen_by, parent)
        named = instruction.obj or instruction.ref
        if named is not None:
            self.it = named
        if instruction.obj in self.world.objects:
            self.it_object = instruction.obj
            if instruction.verb != "move to":
                self.it_used = instruction.obj
        fixture = next((n for n in (instruction.ref, instruction.obj) if n in self.world.fixtures), None)
        if fixture is not None:
            self.it_fixture = fixture
        if instruction.verb == "pour" or instruction.verb == "put" and instruction.relation == "in":
            self.it_into = instruction.ref
        elif instruction.verb in ("stir", "move to") and instruction.obj in self.world.objects:
            self.it_into = instruction.obj  # stirred, or gone to (the bowl the robot now stands at)
        self.runner.submit(instruction)  # the next tick plans the motion and starts it
        return CommandResult(instruction.text, "running", None, None, instruction)

    def poll(self) -> CommandResult | None:
        """Advance the running instruction by one tick; its result once it has ended."""
        if self._current is None:
            return None
        if self._current.snapshot is None:  # before anything moves: what undo and resume go back to
            self._current.snapshot = self.world.snapshot()
        if self._current.before is None:
            self._current.before = perceive(self.world)
        self.runner.tick()
        result = self._ended()
        if result is not None and self._selected is not None:
            return self._continue_selected(result)
        return result

    def progress(self) -> str | None:
        """What the running step's leaf says it is doing; None before its first tick, when the tip is
        still the previous step's leaf with that one's final message ("success")."""
        tip = self.runner.step_node.tip()
        if tip is None or tip.status != py_trees.common.Status.RUNNING:
            return None
        return tip.feedback_message or None

    def _ended(self) -> CommandResult | None:
        if self._current is None or not self.runner.step_done():
            return None
        cur = self._current
        self._current = None
        instruction, before, started = cur.instruction, cur.before, cur.started
        outcome = self.runner.outcome()
        if outcome is None or outcome.status == "refused":
            return self._refuse(instruction.text, outcome.reason if outcome else "refused", before, started,
                                cur.chosen_by, cur.parent)
        if cur.chosen_by == "instructor":
            self.measures.valid += 1
        self.measures.retries += outcome.retries
        step = Step(index=len(self.steps), instruction=instruction.text, chosen_by=cur.chosen_by,
                    instructor=self.instructor, result=outcome.status, reason=outcome.reason,
                    state_before=before.to_dict(), state_after=perceive(self.world).to_dict(),
                    retries=outcome.retries, sim_time=self.world.sim_time - cur.sim0,
                    wall_time=time.time() - started, started_at=started, parent=cur.parent)
        self._store(step)
        if instruction.verb == "pick up" and outcome.status == "success":
            self._remember_place(instruction.obj, step.state_before.get(instruction.obj))
        self._undo.append(_Done(cur.snapshot, step))  # type: ignore[arg-type]
        if self.matcher is not None and cur.chosen_by == "instructor":
            self.matcher.observe(step.state_before, step.instruction)
        return CommandResult(instruction.text, outcome.status, outcome.reason, step, instruction, outcome.surprises)

    # -- known subtasks: offered, selected, completed by the robot (seed 5.6) --------------------------
    def suggestions(self) -> list[dict]:
        """Known subtasks whose start matches the last instructions, most likely first."""
        if self.matcher is None:
            return []
        return [s.to_json() for s in self.matcher.suggestions()]

    def select(self, call: str, *, _counted: bool = False) -> CommandResult:
        """Let the robot complete a known subtask (`fetch_put(blue disk, right peg)`); recorded as one call."""
        if not _counted:
            if self._current is not None:
                self.measures.instructions += 1
                return self._refuse(call, f"the robot is busy with '{self._current.instruction.text}'",
                                    perceive(self.world), time.time())
            self.measures.instructions += 1
        policy = self.library_policy
        try:
            if policy is None:
                raise KeyError("no subtasks are known yet (learn a task first)")
            if "?" in call:  # an offer with unbound parameters: the instructor chooses them
                raise KeyError(_unbound_message(call, policy))
            stack = [policy.root(), policy.frame_for_call(call)]
        except KeyError as exc:
            return self._refuse(call, str(exc).strip("'\""), perceive(self.world), time.time())
        self.measures.valid += 1
        self._selected = _Selected(policy, stack, stack[-1].call or call, start=perceive(self.world).to_dict())
        first = self._next_selected()
        return first

    def _next_selected(self) -> CommandResult:
        sel = self._selected
        assert sel is not None
        state = perceive(self.world)
        # the selected call's own frames only: its `done` at the bottom ends the selection
        frames = sel.stack[1:]
        choice = resolve(sel.policy, state, frames)
        sel.stack[1:] = frames
        if not choice.chosen:
            self._selected = None
            return CommandResult(sel.call, "failed", f"{sel.call} does not know what to do here ({choice.kind});"
                                 " continue with instructions")
        if choice.action in (Action.RETURN, Action.FINISH):
            self._selected = None
            if self.matcher is not None:
                self.matcher.reset()
                if hasattr(self.matcher, "observe_call"):  # one task-level step: evidence for the task ranking
                    self.matcher.observe_call(sel.start, sel.call)
            return CommandResult(sel.call, "success")
        key = (tuple(sorted(state.to_dict().items())), tuple(sel.stack), choice.text)
        if key in sel.seen:  # the subtask decides from the State alone: it would repeat this forever
            self._selected = None
            return CommandResult(sel.call, "failed", f"loop: {sel.call} came back to a state it was in and would"
                                 f" repeat '{choice.text}'; continue with instructions (or undo)")
        sel.seen.add(key)
        sel.steps += 1
        if sel.steps > SELECT_STEP_BUDGET:  # a call that never ends, whatever the loop check misses
            self._selected = None
            return CommandResult(sel.call, "failed", f"{sel.call} took more than {SELECT_STEP_BUDGET} steps, its"
                                 " step budget; continue with instructions")
        try:
            instruction = parse(choice.text, self.world.scenario.lexicon())
        except LanguageError as exc:  # learned elsewhere, its step makes no sense here (`pick up refrigerator`)
            self._selected = None
            return CommandResult(sel.call, "failed", f"{sel.call}: its next step '{choice.text}' cannot be done"
                                 f" here: {exc}")
        result = self._start(instruction, state, time.time(), self.world.sim_time, "subtask", sel.call)
        if result.status == "refused":
            self._selected = None
            return CommandResult(sel.call, "failed", f"{sel.call}: {result.reason}")
        return CommandResult(sel.call, "running", None, None, instruction)

    def _continue_selected(self, result: CommandResult) -> CommandResult:
        sel = self._selected
        assert sel is not None
        if result.status != "success":
            self._selected = None
            return CommandResult(sel.call, result.status, result.reason, result.step)
        return self._next_selected()

    def pause(self) -> None:
        """Halt the running instruction (its leaf's terminate runs) and hold."""
        self.runner.pause()
        self.runner.tick()

    def resume(self) -> None:
        """Re-run the halted instruction from the snapshot taken before it."""
        self.runner.resume()
        if self._current is not None:
            if self._current.snapshot is not None:
                self.world.restore(self._current.snapshot)
            self.runner.submit(self._current.instruction)
            self.runner.tick()

    def cancel(self) -> str | None:
        """Stop the running instruction and put the world back as it was before it (nothing recorded)."""
        if self._current is None:
            return None
        cur = self._current
        if not self.runner.paused:
            self.runner.pause()
            self.runner.tick()
        if cur.snapshot is not None:
            self.world.restore(cur.snapshot)
        self.runner.resume()
        self._current = None
        self._selected = None
        return cur.instruction.text

    def _refuse(self, text: str, reason: str, before, started: float, chosen_by: str = "instructor",
                parent: str | None = None) -> CommandResult:
        if chosen_by == "instructor":
            self.measures.bad += 1
        state = (before if before is not None else perceive(self.world)).to_dict()  # a refusal moved nothing
        step = Step(index=len(self.steps), instruction=text, chosen_by=chosen_by, instructor=self.instructor,
                    result="refused", reason=reason, state_before=state, state_after=state,
                    wall_time=time.time() - started, started_at=started, parent=parent)
        self._store(step)
        return CommandResult(text, "refused", reason, step)

    def undo(self) -> CommandResult:
        """Withdraw the newest executed step: the world and the record go back to before it."""
        if self._current is not None:
            return CommandResult("undo", "refused", f"the robot is busy with '{self._current.instruction.text}'; undo"
                                                    " after it has finished")
        if not self._undo:
            return CommandResult("undo", "refused", "nothing to undo: no instruction has been executed yet")
        done = self._undo[-1]
        if self.library is not None and self.record_id is not None:  # first: a failed write changes nothing
            self.library.drop_last_step(self.record_id)
        self._undo.pop()
        self.world.restore(done.snapshot)
        self.measures.undo += 1
        if done.step in self.steps:  # (a session that keeps only its last steps may have let it go)
            self.steps.remove(done.step)
        return CommandResult("undo", "undone", None, done.step)

    def summary(self) -> dict:
        m = self.measures
        return {"task": self.task, "instructor": self.instructor, "instructions": m.instructions,
                "valid": m.valid, "bad": m.bad, "undo": m.undo, "goal_reached": self.world.goal_reached()}

    def finish(self, keywords: list[str] | None = None) -> dict:
        """The instructor pressed Finished: record the terminal `done` at the final state.

        `keywords` (already checked, link.messages.check_keywords) classify the task; they are kept in
        the record's summary, where the fleet's library index and `library search` find them."""
        final = perceive(self.world).to_dict()
        done = Step(index=len(self.steps), instruction="done", chosen_by="instructor", instructor=self.instructor,
                    result="success", state_before=final, state_after=final, started_at=time.time())
        self.measures.sim_time = self.world.sim_time - self._sim0
        self.measures.wall_time = (time.time() - self._t0) if self._t0 else 0.0
        summary = self.summary()
        if keywords:
            summary["keywords"] = list(keywords)
        if self.library is not None and self.record_id is not None:
            # the done step, its pose and the summary in one transaction: a finish that fails stored nothing
            self.library.finish(self.record_id, {**summary, "sim_time": self.measures.sim_time,
                                                 "wall_time": self.measures.wall_time,
                                                 "retries": self.measures.retries,
                                                 "unmet": self.world.goal_unmet()},
                                steps=[done], events=[pose_event(self.world, done.index, "done")])
        self._store(done, stored=True)
        self.finished = True
        return summary

    def abort(self) -> None:
        """Leave the record incomplete (never learned from) and stop."""
        if self.library is not None and self.record_id is not None:
            self.library.add_event(self.record_id, "abort", {})
        self.finished = True


def _unbound_message(call: str, policy) -> str:
    """Why a call with `?` cannot run yet, naming the parameters still to choose."""
    name = call.split("(", 1)[0].strip()
    args = [a.strip() for a in call[call.index("(") + 1:call.rindex(")")].split(",")] if "(" in call and ")" in call \
        else []
    sub = getattr(policy, "subtasks", {}).get(name)
    params = list(sub.params) if sub is not None else [f"#{i + 1}" for i in range(len(args))]
    missing = [p for p, a in zip(params, args) if a == "?"]
    example = f"{name}({', '.join(a if a != '?' else f'<{p}>' for p, a in zip(params, args))})"
    return (f"{call}: choose {' and '.join(missing) or 'every parameter'} first (replace each ? with an object,"
            f" e.g. {example})")
