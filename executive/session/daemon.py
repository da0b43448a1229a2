"""The daemon: one process that owns the world, the tree, the diagrams and the library.

Threads: Zenoh's callback threads only hand a command to the main thread (`_Slot`, holding the
link's `Pending`); the main thread validates it against the live world, answers the query itself
(no second hand-off back to the callback thread), and ticks the tree at a
steady pace. Keeping every PyBullet and SQLite call on the main thread removes all locking from
the world, and the verdict still comes back in well under a millisecond when the robot is idle,
because the main loop sleeps on the command queue rather than on a timer.
"""

from __future__ import annotations

import collections
import itertools
import json
import logging
import os
import queue
import sys
import threading
import time
from dataclasses import dataclass, field

import numpy as np

from executive.hw.camera import CameraProcess, HeadCamera
from executive.hw.perception import perceive
from executive.language import parse_option
from executive.hw.world import World
from executive.link import LinkServer, Pending, Verdict
from executive.memory import Library, LibraryError, LibraryUnavailable
from executive.scenario import Scenario, ScenarioError
from executive.session.execution import ExecutionSession
from executive.session.learning import NothingToLearn, load_policy, saver
from executive.session.offers import offers_for
from executive.session.online import OnlineLearner
from executive.session.teaching import TeachingSession

log = logging.getLogger("executive.daemon")
#: one line per command received (who, what, verdict): what the daemon's terminal shows by default
commands_log = logging.getLogger("executive.daemon.commands")
TRACE = bool(os.environ.get("EXECUTIVE_TRACE"))

#: how long a command may wait for the main thread before the link refuses it (it is then never carried out)
VERDICT_TIMEOUT = 20.0
PROGRESS_PERIOD = 0.25  # s between progress cues while an instruction runs
STATE_PERIOD = 0.1  # s between state publications while something moves
CAMERA_PERIOD = 0.3  # s between camera frames while something moves (PROTOCOL: at least 2 per second)
#: s at least between two frames: steps that end faster than this (speed 0) share one frame, so that
#: rendering (~25-90 ms) never dominates a fast script; the frame after the last step always comes
CAMERA_MIN_GAP = 0.1
CAMERA_IDLE_PERIOD = 5.0  # s between frames while nothing moves (a page that just opened gets one soon)
#: s between attempts of a library write that failed transiently (locked, disk full); commands are
#: answered in between, so an interrupt waits at most this long
LIBRARY_RETRY = 0.2
#: s a command's own library write may stall before that command is refused (nothing of it stored)
COMMAND_STALL = 3.0
#: demonstrations one instructor may open per minute (each is a library record that stays, even aborted)
DEMONSTRATION_QUOTA = 30


@dataclass
class _Slot:
    kind: str
    request: object
    done: threading.Event = field(default_factory=threading.Event)
    verdict: Verdict | None = None
    received: float = field(default_factory=time.perf_counter)
    pending: Pending | None = None  # a command's open query: answered from the main thread

    def answer(self, verdict) -> None:
        self.verdict = verdict
        if self.pending is not None:
            self.pending.answer(verdict)
        self.done.set()


class Daemon:
    def __init__(self, scenario: Scenario, library: Library, *, robot: str, zenoh_config, speed: float = 3.0,
                 seed: int = 0, goal: str | None = None, noise=None, gui: bool = False, camera: bool = True) -> None:
        self.scenario = scenario
        self.library = library
        self.robot_name = robot
        self.speed = speed
        self.seed = seed
        self.goal = goal
        self.noise = noise
        self.gui = gui
        # Zenoh's callback threads need the GIL to hand a command over; with Python's default 5 ms
        # switch interval a busy main thread delays every verdict by up to 5 ms (measured).
        sys.setswitchinterval(0.0002)
        self.commands: queue.Queue[_Slot] = queue.Queue()
        self._ids = itertools.count(1)
        self._stop = threading.Event()
        self.world = self._new_world(None)
        #: placement (JSON, "" = the scenario's own) -> the snapshot of a world just built with it
        self._pristine: collections.OrderedDict[str, object] = collections.OrderedDict({"": self.world.snapshot()})
        self.teach: TeachingSession | None = None  # a demonstration in progress
        self.free: TeachingSession | None = None  # instructions outside a demonstration (not recorded)
        self.run: ExecutionSession | None = None
        self.run_ref: str | None = None
        self.current_ref: str | None = None  # id of the instruction now running
        self.paused = False
        self._last_progress = 0.0
        self._last_state = 0.0
        self._last_running: str | None = None
        self._state_due = False
        self._pace_wall = time.perf_counter()
        self._pace_sim = self.world.sim_time
        self.camera = HeadCamera()  # the viewer's pan; the frames themselves render in a child process
        self.camera_enabled = camera
        self.renderer = CameraProcess(scenario, self._on_frame) if camera else None
        self._frame_due = True
        self._frame_seen: tuple | None = None
        self._last_frame = 0.0
        #: (seconds to render + encode) per published frame, for bench/gui.py via the view query
        self.frame_times: list[float] = []
        self._stalled: str | None = None  # why the library cannot be written now (the robot is held)
        self._in_command: str | None = None  # the kind of command being handled (its writes may give up)
        self._after_stall: list = []  # interrupts accepted during a stall, applied once it is over
        self._signals = None
        self._starts: dict[str | None, collections.deque] = {}  # demonstration start times per instructor
        #: (owner, record id, success data) of the demonstration finished last: a finish retried after its
        #: verdict was lost (a long library stall, a client time-out) gets the same answer, nothing stored
        self._finished: tuple[str | None, str, dict] | None = None
        library.guard(self._library_stalled, self._library_resumed, busy_timeout=0.1)
        self.learner = OnlineLearner(library)  # relearns in the background after demonstrations and corrections
        from executive.session.fleet_serve import FleetQueryables, with_pull  # fleet: library/**, status, pulls
        self.link = LinkServer(robot, zenoh_config, submit=self._submit, verdict_timeout=VERDICT_TIMEOUT,
                               queries=with_pull({name: self._asker(name) for name in ("view", "vocabulary", "choices",
                                                                                       "library")}, lambda: self.fleet))
        self.fleet = FleetQueryables(self.link._session, robot, self._asker("fleet"), library=library,
                                     scenario=scenario.name, feedback=self.feedback)
        self.publish_state()

    # -- the Zenoh side (callback threads) ---------------------------------------------------------
    def _submit(self, pending: Pending) -> None:
        self.commands.put(_Slot(pending.kind, pending.request, pending=pending))

    def _asker(self, name: str):
        """A data query answered on the main thread (it reads the live world or the library)."""
        def answer(request):
            slot = _Slot(f"ask_{name}", request)
            self.commands.put(slot)
            if not slot.done.wait(VERDICT_TIMEOUT):
                return {"ok": False, "error": f"the daemon did not answer the {name} query within {VERDICT_TIMEOUT:.0f} s"}
            return slot.verdict
        return answer

    # -- helpers ----------------------------------------------------------------------------------
    def _new_world(self, initial: dict | None) -> World:
        return World(self.scenario, initial=initial, seed=self.seed, noise=self.noise, goal=self.goal, gui=self.gui)

    def _replace_world(self, initial: dict | None) -> None:
        """A fresh world for a demonstration or a run: the one world put back to the pristine state of
        `initial`. Creating a PyBullet world and disconnecting it leaks ≈0.5 MB of native memory each
        time (measured), so every start used to grow the daemon; the pristine snapshot of each distinct
        placement is made once (validated by building that world) and kept, the most recent 32."""
        key = json.dumps(initial, sort_keys=True) if initial else ""
        snap = self._pristine.get(key)
        if snap is None:
            fresh = self._new_world(initial)  # validate first: a bad initial leaves the world as it is
            try:
                snap = fresh.snapshot()
            finally:
                fresh.close()
            self._pristine[key] = snap
            while len(self._pristine) > 32:
                self._pristine.popitem(last=False)
        else:
            self._pristine.move_to_end(key)
        self.world.restore(snap)
        self.world.rng = np.random.default_rng(self.seed)  # as a newly built world's
        self._release(self.free)
        self.free = None
        self._pace_sim = self.world.sim_time
        self._pace_wall = time.perf_counter()

    @staticmethod
    def _release(session) -> None:
        """Let go of a finished session's behaviour tree: py_trees keeps every blackboard client and
        key in class-level dicts, so a dropped tree stays reachable (≈14 KB per run, measured)."""
        runner = getattr(session, "runner", None)
        if runner is not None:
            runner.close()

    def _id(self, prefix: str) -> str:
        return f"{prefix}-{next(self._ids)}"

    @property
    def mode(self) -> str:
        if self.paused or self._stalled:
            return "paused"
        if self.run is not None and not self.run.finished:
            return "autonomous"
        if self.teach is not None:
            return "teach"
        return "idle"

    def running_text(self) -> str | None:
        """The instruction in motion now (None while paused: nothing moves)."""
        if self.paused:
            return None
        if self.run is not None and not self.run.finished and self.run.runner.busy():
            return self.run.decide.bb.instruction.text
        session = self.teach or self.free
        return session.running if session is not None else None

    def publish_state(self) -> None:
        state = perceive(self.world).to_dict()
        self.link.publish_state(state, self.mode, self.running_text())
        self._last_state = time.perf_counter()
        seen = (id(self.world), tuple(sorted(state.items(), key=lambda kv: kv[0])))
        if seen != self._frame_seen:  # the world looks different (a step ended, undo, a fresh world):
            self._frame_seen = seen   # a frame; a mere mode change (a command's verdict) renders nothing
            self._frame_due = True

    def publish_frame(self) -> None:
        """Post the world's poses to the camera process (l3d/<robot>/camera follows from its reader thread);
        costs the main thread ~1 ms. While a frame renders, the frame stays due and is asked for again."""
        if self.renderer is not None and self.renderer.request(self.world, self.camera.pan):
            self._last_frame = time.perf_counter()
            self._frame_due = False

    def _on_frame(self, png: bytes, taken: float, seconds: float) -> None:  # the camera's reader thread
        self.frame_times.append(seconds)
        del self.frame_times[:-200]
        if not self.link.closed:
            self.link.publish_camera(png, "image/png", taken)

    def feedback(self, kind: str, ref: str | None, text: str, data: dict | None = None) -> None:
        self.link.publish_feedback(kind, ref, text, data or {})

    # -- command handling (main thread) -------------------------------------------------------------
    def process(self, slot: _Slot) -> None:
        if TRACE:
            t0 = time.perf_counter()
        if slot.kind.startswith("ask_"):
            try:
                slot.verdict = getattr(self, f"_{slot.kind}")(slot.request if isinstance(slot.request, dict) else {})
            except Exception as exc:
                log.exception("answering %s failed", slot.kind)
                slot.verdict = {"ok": False, "error": f"internal error while answering {slot.kind[4:]}: {exc}"}
            slot.done.set()
            return
        if slot.pending is not None and not slot.pending.claim():
            return  # already refused as not answered in time: it must not happen now
        self._in_command = slot.kind
        try:
            verdict = getattr(self, f"_on_{slot.kind}")(slot.request)
        except LibraryError as exc:  # a write the command needed failed; the handlers write before they change
            log.warning("the %s could not be carried out: %s", slot.kind, exc)
            verdict = Verdict.reject(f"the library cannot be written, so the {slot.kind} was not carried out: {exc}")
        except Exception as exc:  # keep serving whatever one command did
            log.exception("handling %s failed", slot.kind)
            verdict = Verdict.reject(f"internal error while handling the {slot.kind}: {type(exc).__name__}: {exc}")
        finally:
            self._in_command = None
        slot.answer(verdict)  # the reply leaves now; logging and the state publication come after it
        if commands_log.isEnabledFor(logging.INFO):
            commands_log.info("%s", _command_line(slot.kind, slot.request, verdict, self.scenario.lexicon()))
        if TRACE:
            log.warning("trace %s: queued %.3f ms, processed %.3f ms", slot.kind, (t0 - slot.received) * 1e3,
                        (time.perf_counter() - t0) * 1e3)
        self._state_due = True  # published after the verdict is on its way (see serve)

    def _session(self, instructor: str | None) -> TeachingSession:
        if self.teach is not None:
            return self.teach
        if self.free is None:
            self.free = TeachingSession(self.world, None, task=self.scenario.name, instructor=instructor,
                                        scenario=self.scenario.name, keep=1)  # recorded nowhere: keep only the last
            self.free.start()
        return self.free

    def _over_quota(self, instructor: str | None) -> Verdict | None:
        """At most DEMONSTRATION_QUOTA demonstrations per instructor in any minute: every start opens a
        record that stays in the library, so a client starting and aborting in a loop would fill the disk."""
        starts = self._starts.get(instructor)
        if starts is None:
            return None
        now = time.monotonic()
        while starts and now - starts[0] > 60.0:
            starts.popleft()
        if len(starts) < DEMONSTRATION_QUOTA:
            if not starts:
                del self._starts[instructor]
            return None
        wait = 60.0 - (now - starts[0])
        who = instructor or "an unnamed instructor"
        return Verdict.reject(f"{who} opened {len(starts)} demonstrations in the last minute, the quota is"
                              f" {DEMONSTRATION_QUOTA}; start the next one in {wait:.0f} s")

    def _not_owner(self, instructor: str | None, what: str) -> Verdict | None:
        """A refusal when a demonstration in progress belongs to someone other than `instructor`.

        A request that names no instructor (plain keys, older clients) is not someone else's; a
        secure deployment only lets instructors use their own keys, where the name is always set."""
        owner = self.teach.instructor if self.teach is not None else None
        if owner is None or instructor is None or instructor == owner:
            return None
        return Verdict.reject(f"the demonstration belongs to {owner}; {instructor}'s {what} is refused (only {owner}"
                              f" instructs, undoes, selects, finishes or aborts it; {instructor} may teach once"
                              f" it is finished or aborted)")

    def _on_instruction(self, req) -> Verdict:
        if self.run is not None and not self.run.finished:
            return Verdict.reject("the robot is running a task autonomously; send a correction "
                                  "(l3d/<robot>/correction) or an interrupt instead")
        if self.paused:
            return Verdict.reject("the robot is paused; send interrupt resume (or stop) first")
        refused = self._not_owner(req.instructor, "instruction")
        if refused is not None:
            return refused
        session = self._session(req.instructor)
        result = session.begin(req.text)
        if result.status == "refused":
            self.feedback("error", None, f"refused: {req.text}: {result.reason}",
                          {"instruction": req.text, "reason": result.reason, "bad": True})
            return Verdict.reject(result.reason or "refused")
        ref = self._id("cmd")
        self.feedback("ack", ref, f"ack: {result.text}", {"instruction": result.text})
        if result.status == "running":
            self.current_ref = ref
            self._last_progress = time.perf_counter()
            self.feedback("progress", ref, session.progress() or f"running: {result.text}",
                          {"instruction": result.text})
        else:
            self._report(ref, result)
        return Verdict.accept(ref)

    def _report(self, ref: str | None, result) -> None:
        kind = "success" if result.status in ("success", "undone") else "error"
        data = {"instruction": result.text, "result": result.status, "reason": result.reason}
        if result.step is not None:
            data["step"] = result.step.index
        self.feedback(kind, ref, f"{result.text}: {result.status}" + (f" ({result.reason})" if result.reason else ""),
                      data)

    def _on_demonstration(self, req) -> Verdict:
        action = req.action
        if action == "start":
            if self.teach is not None:
                return Verdict.reject(f"a demonstration of {self.teach.task} by {self.teach.instructor} is in progress;"
                                      " finish or abort it first")
            if self.run is not None and not self.run.finished:
                return Verdict.reject("the robot is running a task autonomously; stop it first")
            refused = self._over_quota(req.instructor)
            if refused is not None:
                return refused
            try:
                self._replace_world(getattr(req, "initial", None))
            except ScenarioError as exc:
                return Verdict.reject(str(exc))
            task = req.task or self.scenario.name
            teach = TeachingSession(self.world, self.library, task=task, instructor=req.instructor,
                                    scenario=self.scenario.name, meta={"source": "zenoh", "seed": self.seed})
            teach.matcher, teach.library_policy = offers_for(self.library, self.fleet)
            rid = teach.start()  # the demonstration exists only once its record does (nothing half-applied)
            self.teach = teach
            self._finished = None
            self._starts.setdefault(req.instructor, collections.deque()).append(time.monotonic())
            self.feedback("ack", rid, f"ack: start a demonstration of {task}", {"record": rid, "task": task})
            self.feedback("success", rid, f"demonstration {rid} of {task} started", {"record": rid, "task": task})
            return Verdict.accept(rid)  # type: ignore[arg-type]
        if self.teach is None and action == "finish" and self._finished is not None \
                and req.instructor in (None, self._finished[0]):
            _, rid, data = self._finished
            self.feedback("success", rid, f"demonstration {rid} was already finished; nothing new stored",
                          {**data, "repeated": True})
            return Verdict.accept(rid)
        if self.teach is None:
            return Verdict.reject(f"no demonstration in progress; send {{\"action\": \"start\", \"task\": ...}} first"
                                  f" (got {action!r})")
        refused = self._not_owner(req.instructor, action)
        if refused is not None:
            return refused
        if self.teach.busy and action in ("finish", "undo"):
            return Verdict.reject(f"the robot is busy with '{self.teach.running}'; {action} after it has finished")
        rid = self.teach.record_id
        if action == "undo":
            result = self.teach.undo()
            if result.status == "refused":
                self.feedback("error", None, f"undo refused: {result.reason}", {"reason": result.reason})
                return Verdict.reject(result.reason or "nothing to undo")
            ref = self._id("cmd")
            self.feedback("ack", ref, "ack: undo")
            self.feedback("success", ref, f"undone: {result.step.instruction}", {"undone": result.step.instruction})
            return Verdict.accept(ref)
        if action == "finish":
            summary = self.teach.finish(keywords=req.keywords)
            self._finished = (self.teach.instructor, rid, {"record": rid, **summary})
            self.feedback("success", rid, f"demonstration {rid} finished" +
                          ("" if summary["goal_reached"] else " (goal not reached: kept, marked failed, not learned"
                                                              " from)"), {"record": rid, **summary})
            if summary["goal_reached"]:
                self.learner.request(self.teach.task, self.teach.instructor, "demonstration", rid)
            self._release(self.teach)
            self.teach = None
            return Verdict.accept(rid)  # type: ignore[arg-type]
        if action == "select":
            if self.teach.busy:
                return Verdict.reject(f"the robot is busy with '{self.teach.running}'; select after it has finished")
            call = req.name if req.args is None else f"{req.name}({', '.join(req.args)})"
            result = self.teach.select(call)
            if result.status in ("refused", "failed"):
                self.feedback("error", None, f"select refused: {result.reason}", {"call": call, "reason": result.reason})
                return Verdict.reject(result.reason or "refused")
            ref = self._id("cmd")
            self.feedback("ack", ref, f"ack: {call}", {"instruction": call, "subtask": True})
            if result.status == "running":
                self.current_ref = ref
                self.feedback("progress", ref, f"{call}: {self.teach.running}", {"instruction": self.teach.running})
            else:
                self._report(ref, result)
            return Verdict.accept(ref)
        if action == "abort":
            self.teach.cancel()
            self.teach.abort()
            self.feedback("success", rid, f"demonstration {rid} aborted (kept, marked incomplete)", {"record": rid})
            self._release(self.teach)
            self.teach = None
            return Verdict.accept(rid)  # type: ignore[arg-type]
        return Verdict.reject(f"demonstration action {action!r} is not available yet; valid: start, undo, finish, abort")

    def _on_execute(self, req) -> Verdict:
        if self.teach is not None:
            return Verdict.reject("a demonstration is in progress; finish or abort it before an autonomous run")
        if self.run is not None and not self.run.finished:
            return Verdict.reject("an autonomous run is in progress; stop it first")
        task = req.task or self.scenario.name
        try:
            policy = load_policy(self.library, task, instructor=req.instructor)
        except NothingToLearn as exc:
            if self.learner.pending(task):
                return Verdict.reject(f"the robot is still learning {task} from what it was just taught; execute"
                                      " again after the `learned` feedback")
            return Verdict.reject(str(exc))
        try:
            self._replace_world(req.initial)
        except ScenarioError as exc:
            return Verdict.reject(str(exc))
        ref = self._id("run")
        self._release(self.run)  # the previous run's tree
        self.run_ref = ref
        self.paused = False
        self.run = ExecutionSession(self.world, policy, self.library, task=task, scenario=self.scenario.name,
                                    instructor=req.instructor, max_steps=req.max_steps or 200, wait_for_help=True,
                                    notify=lambda kind, text, data: self.feedback(kind, ref, text, data),
                                    on_diagram_update=saver(self.library, task, policy, req.instructor), slices_per_tick=1,
                                    meta={"source": "zenoh", "initial": req.initial, "seed": self.seed})
        self.run.start()
        self.feedback("ack", ref, f"autonomous run of {task} started", {"record": self.run.record_id, "task": task,
                                                                        "version": self._version(task, req.instructor)})
        return Verdict.accept(ref)

    def _on_correction(self, req) -> Verdict:
        if self.run is None or self.run.finished:
            return Verdict.reject("no autonomous run in progress: corrections answer help requests or replace the"
                                  " step just taken during `execute`; to teach, send an instruction")
        owner = getattr(self.run, "instructor", None)
        if owner is not None and req.instructor != owner:
            return Verdict.reject(f"the run decides with {owner}'s diagram and belongs to {owner}; {req.instructor}"
                                  f" may correct runs that use their own diagram or the shared one")
        error = self.run.correct(req.text, req.instructor)
        if error:
            self.feedback("error", None, f"correction refused: {error}", {"reason": error})
            return Verdict.reject(error)
        ref = self._id("cmd")
        understood = parse_option(req.text, self.scenario.lexicon()).text  # the canonical form applied
        self.feedback("ack", ref, f"ack: correction {understood}",
                      {"correction": understood, "instructor": req.instructor, "run": self.run_ref})
        self.learner.request(self.run.task, req.instructor, "correction", self.run.record_id)
        return Verdict.accept(ref)

    def _on_interrupt(self, req) -> Verdict:
        action = req.action
        active_run = self.run is not None and not self.run.finished
        session = self.teach or self.free
        ref = self._id("int")
        if action == "pause":
            if self.paused:
                return Verdict.reject("already paused; send resume or stop")
            if active_run:
                self.run.pause()  # type: ignore[union-attr]
            elif session is not None and session.busy:
                session.pause()
            self.paused = True
            self.feedback("ack", ref, "paused", {"action": "pause"})
        elif action == "resume":
            if not self.paused:
                return Verdict.reject("not paused; nothing to resume")
            self.paused = False
            if active_run:
                self.run.resume()  # type: ignore[union-attr]
            elif session is not None and session.busy:
                session.resume()
            self.feedback("ack", ref, "resumed", {"action": "resume"})
        else:  # stop
            self.paused = False
            if active_run:
                self.run.stop()  # type: ignore[union-attr]
                self._run_ended()
            elif session is not None and session.busy:
                stopped = session.cancel()
                self.feedback("error", self.current_ref, f"{stopped}: stopped", {"instruction": stopped, "result": "stopped"})
                self.current_ref = None
            else:
                return Verdict.reject("nothing is running: stop ends an autonomous run or the running instruction")
            self.feedback("ack", ref, "stopped", {"action": "stop"})
        return Verdict.accept(ref)

    # -- the page's data queries (session/page.py; docs/protocol.md "Queries") -----------------------
    def _ask_vocabulary(self, req: dict) -> dict:
        from executive.session.page import vocabulary
        listing = self._ask_library({})
        return vocabulary(self.scenario, tasks=listing.get("tasks", []),
                          subtasks=[s["name"] for s in listing.get("subtasks", [])])

    def _ask_choices(self, req: dict) -> dict:
        from executive.session.page import ChoiceError, choices
        verb, words = req.get("verb"), req.get("words", [])
        if verb is not None and not isinstance(verb, str) or not isinstance(words, list) \
                or not all(isinstance(w, str) for w in words):
            return {"ok": False, "error": 'choices query: send {"verb": "put", "words": ["blue disk"]}'
                                          ' (verb a string or null, words a list of strings)'}
        try:
            return choices(self.world, self.scenario, verb, words)
        except ChoiceError as exc:
            return {"ok": False, "error": str(exc)}

    def _ask_view(self, req: dict) -> dict:
        direction = req.get("look")
        if direction is not None:
            try:
                self.camera.look(direction)
            except ValueError as exc:
                return {"ok": False, "error": str(exc)}
        self._frame_due = True
        times = sorted(self.frame_times)
        stats = {"frames": len(times), "median_ms": round(times[len(times) // 2] * 1e3, 2) if times else None,
                 "max_ms": round(times[-1] * 1e3, 2) if times else None}
        return {"ok": True, "pan": round(self.camera.pan, 3), "render": stats}

    def _ask_library(self, req: dict) -> dict:
        from executive.session.page import library_listing, rename_subtask
        action = req.get("action", "list")
        if action == "list":
            return library_listing(self.library)
        if action == "rename":
            old, new = req.get("old"), req.get("new")
            if not isinstance(old, str) or not isinstance(new, str) or not old.strip() or not new.strip():
                return {"ok": False, "error": 'library rename: send {"action": "rename", "old": NAME, "new": NAME}'}
            if self.run is not None and not self.run.finished:
                return {"ok": False, "error": "an autonomous run is in progress; rename after it has ended"}
            try:
                touched = rename_subtask(self.library, old.strip(), new.strip())
            except (ValueError, KeyError) as exc:
                return {"ok": False, "error": str(exc.args[0]) if exc.args else str(exc)}
            if self.teach is not None:  # the demonstration in progress offers the new name from now on
                self.teach.matcher, self.teach.library_policy = offers_for(self.library, self.fleet)
            self.feedback("success", None, f"renamed {old} to {new}", {"renamed": {"old": old, "new": new},
                                                                      "tasks": touched})
            return {"ok": True, "renamed": {"old": old, "new": new}, "tasks": touched}
        if action == "pull":  # the page's pull button (session/fleet.py; the document fetched by fleet_serve)
            from executive.session.offers import pull_answer
            return pull_answer(self, req)
        return {"ok": False, "error": f"library query action {action!r} is unknown; valid: list, rename, pull"}

    def _ask_fleet(self, req: dict) -> dict:
        from executive.session.fleet import daemon_answer
        return daemon_answer(self, req["path"])

    def _version(self, task: str, instructor: str | None) -> int | None:
        """The diagram version a run of `task` decides with (as load_policy picks it)."""
        versions = [v["version"] for v in self.library.diagram_versions(task) if v["instructor"] == instructor]
        return max(versions, default=None)

    def _poll_learning(self) -> None:
        """Store what the background learner finished and announce it (`learned`); start the next job."""
        for msg in self.learner.poll():
            self.feedback(msg["kind"], None, msg["text"], msg["data"])

    def _run_ended(self) -> None:
        assert self.run is not None
        out = self.run.to_json()
        self.feedback("done", self.run_ref, f"run ended: {out['outcome']}", out)

    # -- library faults (main thread, called by the library between attempts of a failed write) ------
    def _library_stalled(self, reason: str, attempt: int, waited: float) -> None:
        """A write failed transiently: hold the robot (nothing ticks while the write is pending), say why
        once, answer commands meanwhile (interrupts accepted, the rest refused), then let it retry."""
        if threading.current_thread() is not threading.main_thread():  # e.g. the on-line learner's thread
            if self._stop.is_set():
                raise LibraryUnavailable(f"{reason}; given up because the daemon is shutting down")
            time.sleep(LIBRARY_RETRY)  # only the main thread may touch the world and the command queue
            return
        if self._stalled is None:
            self._stalled = reason
            # ref null: the command in flight has not failed (its own success or error follows); data.during names it
            self.feedback("error", None,
                          f"the library cannot be written: {reason}; the robot is paused and the write is retried",
                          {"reason": "library", "detail": reason, "paused": True,
                           "during": self.current_ref or self.run_ref})
            self.publish_state()
        if self._stop.is_set() or (self._signals is not None and self._signals.pending()):
            raise LibraryUnavailable(f"{reason}; given up because the daemon is shutting down")
        if self._in_command is not None and waited >= COMMAND_STALL:
            raise LibraryUnavailable(f"{reason} (for {waited:.0f} s); nothing of it was stored, try again")
        deadline = time.perf_counter() + LIBRARY_RETRY
        while (left := deadline - time.perf_counter()) > 0:
            try:
                slot = self.commands.get(timeout=left)
            except queue.Empty:
                break
            self._answer_stalled(slot)

    def _answer_stalled(self, slot: _Slot) -> None:
        if slot.kind.startswith("ask_"):  # the page's read-only queries (camera view, vocabulary, ...)
            self.process(slot)
            return
        if slot.pending is not None and not slot.pending.claim():
            return
        if slot.kind == "interrupt":
            ref = self._id("int")
            self._after_stall.append(slot.request)
            action = slot.request.action
            self.feedback("ack", ref, f"{action}: accepted; nothing moves while the library cannot be written, and"
                          f" the {action} applies as soon as it can", {"action": action, "deferred": True})
            slot.answer(Verdict.accept(ref))
        else:
            slot.answer(Verdict.reject(f"the library cannot be written ({self._stalled}); the robot is paused"
                                       " until it can, and only interrupts are taken meanwhile"))

    def _library_resumed(self) -> None:
        if self._stalled is None:
            return
        self._stalled = None
        self.feedback("success", None, "the library can be written again; resuming",
                      {"reason": "library", "resumed": True, "during": self.current_ref or self.run_ref})
        self._state_due = True

    def _apply_deferred(self) -> None:
        while self._after_stall:
            request = self._after_stall.pop(0)
            try:
                verdict = self._on_interrupt(request)
                if not verdict.ok:
                    log.info("deferred %s: %s", request.action, verdict.error)
            except Exception:
                log.exception("applying a deferred %s failed", request.action)

    # -- the main loop ------------------------------------------------------------------------------
    def tick(self) -> bool:
        """Advance whatever is active by one tick; True when something moved."""
        if self.paused:
            return False
        now = time.perf_counter()
        if self.run is not None and not self.run.finished:
            was = self.run.runner.busy()
            self.run.tick()
            if self.run.finished:
                self._run_ended()
                self.publish_state()
            elif self.run.runner.busy() and not was:
                text = self.running_text()
                self.feedback("progress", self.run_ref, f"running: {text}",
                              {"instruction": text, "chosen_by": self.run.decide.bb.chosen_by})
            return self.run.runner.busy() or not self.run.waiting
        session = self.teach or self.free
        if session is not None and session.busy:
            result = session.poll()
            if result is not None and result.status == "running":  # a selected subtask's next step
                self.feedback("progress", self.current_ref, f"{result.text}: {session.running}",
                              {"instruction": session.running})
            elif result is not None:
                self._report(self.current_ref, result)
                if result.reason and result.reason.startswith("loop:"):  # a selected subtask would repeat forever
                    self.feedback("help", self.current_ref, result.reason,
                                  {"reason": "loop", "options": [], "choices": [], "state": perceive(self.world).to_dict(),
                                   "diagram": result.text, "depth": 2})
                self.current_ref = None
                if session is self.teach and result.status == "success" and result.step is not None:
                    offers = session.suggestions()
                    if offers:
                        ranking = session.matcher.ranking() if hasattr(session.matcher, "ranking") else []
                        self.feedback("suggestions", None, "known subtasks match: " +
                                      ", ".join(o["call"] for o in offers), {"suggestions": offers, "tasks": ranking})
                self.publish_state()
            elif now - self._last_progress >= PROGRESS_PERIOD:
                self.feedback("progress", self.current_ref, session.progress() or "running",
                              {"instruction": self.running_text()})
                self._last_progress = now
            return True
        return False

    def _pace(self, moved: bool) -> float:
        """How long to wait for commands before the next tick (motion paced at `speed` × real time)."""
        if not moved:
            self._pace_wall, self._pace_sim = time.perf_counter(), self.world.sim_time
            return 0.05
        if self.speed <= 0:
            return 0.0
        ahead = (self.world.sim_time - self._pace_sim) / self.speed - (time.perf_counter() - self._pace_wall)
        return max(0.0, min(ahead, 0.5))

    def serve(self, signals=None) -> None:
        """Run until `stop()` or, with `signals` (a link.ShutdownSignals), SIGINT/SIGTERM."""
        self._signals = signals
        moved = False
        while not self._stop.is_set() and not (signals is not None and signals.pending()):
            try:
                slot = self.commands.get(timeout=self._pace(moved))
            except queue.Empty:
                slot = None
            if slot is not None:
                self.process(slot)
                while True:  # answer everything already waiting before moving on
                    try:
                        self.process(self.commands.get_nowait())
                    except queue.Empty:
                        break
            if self._after_stall:
                self._apply_deferred()
            if self._state_due:
                time.sleep(0)  # let the Zenoh thread take the GIL and send the verdict first
                self._state_due = False
                self.publish_state()
            self._poll_learning()
            try:
                moved = self.tick()
            except LibraryUnavailable as exc:  # only given up when shutting down; the write was rolled back
                log.warning("stopping with a library write pending: %s", exc)
                break
            if moved and self.running_text() != self._last_running or \
                    moved and time.perf_counter() - self._last_state >= STATE_PERIOD:
                self._last_running = self.running_text()
                self.publish_state()
            if self.camera_enabled:
                since = time.perf_counter() - self._last_frame
                if moved and since >= CAMERA_PERIOD or self._frame_due and since >= CAMERA_MIN_GAP \
                        or since >= CAMERA_IDLE_PERIOD:
                    self.publish_frame()

    def stop(self, *_args) -> None:
        self._stop.set()

    def close(self) -> None:
        if self.run is not None and not self.run.finished:
            self.run.stop()
        for msg in self.learner.close():
            self.feedback(msg["kind"], None, msg["text"], msg["data"])
        if self.renderer is not None:
            self.renderer.close()
        self.fleet.close()
        self.link.close()
        while True:  # callers still waiting get an answer
            try:
                slot = self.commands.get_nowait()
            except queue.Empty:
                break
            slot.answer(Verdict.reject("the daemon is shutting down"))
        self.world.close()
        self.library.close()



def _command_line(kind: str, request, verdict: Verdict, lexicon=None) -> str:
    """'p01 instruction "pick up the blue disk" (pick up blue disk): accepted cmd-3' — who, what
    (and the canonical form understood, when it differs), verdict."""
    who = getattr(request, "instructor", None) or "someone"
    what = getattr(request, "text", None)
    understood = ""
    if what is not None and verdict.ok:
        try:
            canonical = parse_option(what, lexicon).text
        except ValueError:
            canonical = what
        understood = f" ({canonical})" if canonical != what else ""
    if what is None:
        parts = [getattr(request, name, None) for name in ("action", "task", "name")]
        what = " ".join(str(p) for p in parts if p)
    result = f"accepted {verdict.id}" if verdict.ok else f"refused: {verdict.error}"
    return f"{who} {kind} \"{what}\"{understood}: {result}"
