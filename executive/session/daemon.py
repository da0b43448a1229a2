"""The daemon: one process that owns the world, the tree, the diagrams and the library.

Threads: Zenoh's callback threads only hand a command to the main thread (`daemon_inbox`, holding
the link's `Pending`); the main thread validates it against the live world, answers the query
itself (no second hand-off back to the callback thread), and ticks the tree at a steady pace. Keeping every PyBullet and SQLite call on the main thread removes all locking
from the world, and the verdict still comes back in well under a millisecond when the robot is
idle, because the main loop sleeps on the command queue rather than on a timer.

This module is the daemon's core: what it owns, the serving loop and the tick. The rest lives in
modules named after what they hold:
- `daemon_mode`: what the daemon is doing (`Activity`: idle, teaching or running) and its `Mode`;
- `daemon_inbox`: the hand-over from Zenoh's threads (`Slot`, `Inbox`);
- `daemon_commands`: the command handlers and their dispatch table (`COMMANDS`);
- `daemon_demonstration`: the demonstration command's actions, ownership and quota;
- `daemon_queries`: the data queries' answers (`QUERIES`);
- `daemon_faults`: what happens while the library cannot be written;
- `daemon_camera`: when a camera frame is due.
"""

from __future__ import annotations

import collections
import itertools
import json
import logging
import os
import sys
import threading
import time
from collections.abc import Callable

import numpy as np

from executive.hw.perception import perceive
from executive.hw.world import World
from executive.link import LinkServer, Verdict
from executive.memory import Library, LibraryError, LibraryUnavailable
from executive.scenario import Scenario
from executive.session.daemon_camera import CAMERA_IDLE_PERIOD, CAMERA_MIN_GAP, CAMERA_PERIOD, Frames
from executive.session.daemon_commands import COMMANDS, command_line
from executive.session.daemon_demonstration import DEMONSTRATION_QUOTA
from executive.session.daemon_faults import COMMAND_STALL, LIBRARY_RETRY, LibraryFaults
from executive.session.daemon_inbox import VERDICT_TIMEOUT, Inbox, Slot
from executive.session.daemon_mode import Activity, Idle, Mode, Running, Teaching, mode_of
from executive.session.daemon_queries import FIELDS, PAGE_QUERIES, QUERIES
from executive.session.execution import ExecutionSession
from executive.session.offers import LiveMatcher, suggestions_text
from executive.session.online import OnlineLearner
from executive.session.teaching import TeachingSession
from executive.vocabulary import Outcome, Reason, Status

__all__ = ["Daemon", "Mode", "DEMONSTRATION_QUOTA", "VERDICT_TIMEOUT", "LIBRARY_RETRY", "COMMAND_STALL",
           "CAMERA_PERIOD", "CAMERA_MIN_GAP", "CAMERA_IDLE_PERIOD", "PROGRESS_PERIOD", "STATE_PERIOD",
           "VERDICT_HEAD_START"]

log = logging.getLogger("executive.daemon")
#: one line per command received (who, what, verdict): what the daemon's terminal shows by default
commands_log = logging.getLogger("executive.daemon.commands")
TRACE = bool(os.environ.get("EXECUTIVE_TRACE"))

PROGRESS_PERIOD = 0.25  # s between progress cues while an instruction runs
STATE_PERIOD = 0.1  # s between state publications while something moves
#: s the main thread waits on the inbox after answering, before the cues that can wait (progress), the
#: state and the robot's own work (the next tick's planning): the ack and the verdict are written to
#: the socket by Zenoh's threads and read by the client's, and on a 2-core machine they waited for a
#: CPU behind that work (bench/link.py, idle, 8 daemon pairs each: instruction -> ack 0.69 -> 0.60 ms,
#: 8 of 8 pairs faster; at load ~7: 3.5 -> 1.0 ms). A command that comes meanwhile is taken at once.
VERDICT_HEAD_START = 0.0003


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
        self.inbox = Inbox()
        self._ids = itertools.count(1)
        self._stop = threading.Event()
        self.world = self._new_world(None)
        #: placement (JSON, "" = the scenario's own) -> the snapshot of a world just built with it
        self._pristine: collections.OrderedDict[str, object] = collections.OrderedDict({"": self.world.snapshot()})
        self.activity: Activity = Idle()  # what the robot is doing (daemon_mode)
        self.paused = False  # an interrupt paused whatever the activity is
        self.current_ref: str | None = None  # id of the instruction now running
        #: id of the latest autonomous run; a library stall's `data.during` still names it after it ended
        self.run_ref: str | None = None
        self.last_progress = 0.0
        self._last_state = 0.0
        self._last_running: str | None = None
        self.state_due = False
        #: what a command's handler leaves for after its verdict (cues the caller does not wait for):
        #: kept by `process` once the reply is on its way and run by `serve` after the verdicts' head
        #: start, so the verdict never waits for them
        self.after_verdict: list[Callable[[], None]] = []
        self._cues: list[Callable[[], None]] = []
        self._pace_wall = time.perf_counter()
        self._pace_sim = self.world.sim_time
        self.frames = Frames(scenario, self._publish_frame, enabled=camera, watched=lambda: self.link.camera_watched())
        self.faults = LibraryFaults(self)
        self._signals = None
        self.starts: dict[str | None, collections.deque] = {}  # demonstration start times per instructor
        #: (owner, record id, success data) of the demonstration finished last: a finish retried after its
        #: verdict was lost (a long library stall, a client time-out) gets the same answer, nothing stored
        self.last_finished: tuple[str | None, str, dict] | None = None
        library.guard(self.faults.on_stalled, self.faults.on_resumed, busy_timeout=0.1)
        self.learner = OnlineLearner(library)  # relearns in the background after demonstrations and corrections
        from executive.session.fleet_serve import FleetQueryables, with_pull  # fleet: library/**, status, pulls
        self.link = LinkServer(robot, zenoh_config, submit=self.inbox.submit, verdict_timeout=VERDICT_TIMEOUT,
                               queries=with_pull({name: self.inbox.asker(name) for name in PAGE_QUERIES},
                                                 lambda: self.fleet))
        self.link.on_camera_watched(self.frames.viewer_changed)
        self.fleet = FleetQueryables(self.link._session, robot, self.inbox.asker("fleet"), library=library,
                                     scenario=scenario.name, feedback=self.feedback)
        self.publish_state()

    # -- what the daemon is doing -------------------------------------------------------------------
    @property
    def mode(self) -> Mode:
        return mode_of(self.activity, self.paused or self.faults.stalled is not None)

    @property
    def active_run(self) -> ExecutionSession | None:
        """The autonomous run in progress, if any."""
        if isinstance(self.activity, Running) and not self.activity.run.finished:
            return self.activity.run
        return None

    @property
    def teach(self) -> TeachingSession | None:
        """The demonstration in progress, if any."""
        return self.activity.demo if isinstance(self.activity, Teaching) else None

    @property
    def run(self) -> ExecutionSession | None:
        """The autonomous run, if that is what the daemon is doing (for `fleet.status`)."""
        return self.activity.run if isinstance(self.activity, Running) else None

    def running_text(self) -> str | None:
        """The instruction in motion now (None while paused: nothing moves)."""
        if self.paused:
            return None
        run = self.active_run
        if run is not None and run.runner.busy():
            return run.decide.bb.instruction.text
        session = self.activity.session
        return session.running if session is not None else None

    # -- helpers ----------------------------------------------------------------------------------
    def _new_world(self, initial: dict | None) -> World:
        return World(self.scenario, initial=initial, seed=self.seed, noise=self.noise, goal=self.goal, gui=self.gui)

    def replace_world(self, initial: dict | None) -> None:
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
        if isinstance(self.activity, Idle):  # the free session's world is gone
            self.release(self.activity.free)
            self.activity = Idle()
        self._pace_sim = self.world.sim_time
        self._pace_wall = time.perf_counter()

    @staticmethod
    def release(session: TeachingSession | ExecutionSession | None) -> None:
        """Let go of a finished session's behaviour tree: py_trees keeps every blackboard client and
        key in class-level dicts, so a dropped tree stays reachable (≈14 KB per run, measured)."""
        if session is not None:
            session.runner.close()

    def new_id(self, prefix: str) -> str:
        return f"{prefix}-{next(self._ids)}"

    def version(self, task: str, instructor: str | None) -> int | None:
        """The diagram version a run of `task` decides with (as load_policy picks it)."""
        versions = [v["version"] for v in self.library.diagram_versions(task) if v["instructor"] == instructor]
        return max(versions, default=None)

    def stopping(self, signals: bool = False) -> bool:
        """Asked to stop (with `signals`: or a SIGINT/SIGTERM is pending)."""
        return self._stop.is_set() or signals and self._signals is not None and self._signals.pending()

    # -- what the daemon publishes ------------------------------------------------------------------
    def publish_state(self) -> None:
        state = perceive(self.world).to_dict()
        running = self.running_text()
        self.link.publish_state(state, self.mode, running)
        # what the loop compares with: a step's end published here is not published again by serve()
        self._last_running = running
        self._last_state = time.perf_counter()
        self.frames.saw(self.world, state)

    def _publish_frame(self, png: bytes, taken: float) -> None:  # the camera's reader thread
        if not self.link.closed:
            self.link.publish_camera(png, "image/png", taken)

    def feedback(self, kind: str, ref: str | None, text: str, data: dict | None = None) -> None:
        self.link.publish_feedback(kind, ref, text, data or {})

    def report(self, ref: str | None, result) -> None:
        """The cue of an instruction that ended: `success` (also for an undone one) or `error`."""
        kind = "success" if result.status in (Status.SUCCESS, Status.UNDONE) else "error"
        data = {"instruction": result.text, "result": result.status, "reason": result.reason}
        if result.step is not None:
            data["step"] = result.step.index
        self.feedback(kind, ref, f"{result.text}: {result.status}" + (f" ({result.reason})" if result.reason else ""),
                      data)

    def run_ended(self, run: ExecutionSession) -> None:
        """The `done` cue of a run that finished or was stopped; the daemon is idle again."""
        out = run.to_json()
        self.feedback("done", self.run_ref, f"run ended: {out['outcome']}", out)
        self.release(run)
        self.activity = Idle()

    # -- command handling (main thread) -------------------------------------------------------------
    def process(self, slot: Slot) -> None:
        if TRACE:
            t0 = time.perf_counter()
        if slot.query:
            if slot.request is not None and not isinstance(slot.request, dict):  # `5`, `[]`, `"x"`: not {} quietly
                example = FIELDS[slot.kind][1] if slot.kind in FIELDS else "{}"
                slot.answer({"ok": False, "error": f"the {slot.kind} query takes a JSON object such as {example}, got"
                                                   f" {json.dumps(slot.request)[:40]}"})
                return
            try:
                answer = QUERIES[slot.kind](self, slot.request or {})
            except Exception as exc:
                log.exception("answering %s failed", slot.kind)
                answer = {"ok": False, "error": f"internal error while answering {slot.kind}: {exc}"}
            slot.answer(answer)
            return
        if not slot.claim():
            return  # already refused as not answered in time: it must not happen now
        self.faults.in_command = slot.kind
        try:
            verdict = COMMANDS[slot.kind](self, slot.request)
        except LibraryError as exc:  # a write the command needed failed; the handlers write before they change
            log.warning("the %s could not be carried out: %s", slot.kind, exc)
            verdict = Verdict.reject(f"the library cannot be written, so the {slot.kind} was not carried out: {exc}")
        except Exception as exc:  # keep serving whatever one command did
            log.exception("handling %s failed", slot.kind)
            verdict = Verdict.reject(f"internal error while handling the {slot.kind}: {type(exc).__name__}: {exc}")
        finally:
            self.faults.in_command = None
        later, self.after_verdict = self.after_verdict, []
        slot.answer(verdict)  # the reply leaves now; the cues that can wait, logging and the state come after it
        if verdict.ok:  # a refused or failed handler's leftovers describe something that did not happen
            self._cues.extend(later)
        if commands_log.isEnabledFor(logging.INFO):
            commands_log.info("%s", command_line(slot.kind, slot.request, verdict, self.scenario.lexicon()))
        if TRACE:
            log.warning("trace %s: queued %.3f ms, processed %.3f ms", slot.kind, (t0 - slot.received) * 1e3,
                        (time.perf_counter() - t0) * 1e3)
        self.state_due = True  # published after the verdict is on its way (see serve)

    # -- the main loop ------------------------------------------------------------------------------
    def tick(self) -> bool:
        """Advance whatever is active by one tick; True when something moved."""
        if self.paused:
            return False
        run = self.active_run
        if run is not None:
            return self._tick_run(run)
        session = self.activity.session
        if session is not None and session.busy:
            self._tick_session(session)
            return True
        return False

    def _tick_run(self, run: ExecutionSession) -> bool:
        was = run.runner.busy()
        run.tick()
        moved = run.runner.busy() or not run.waiting
        if run.finished:
            self.run_ended(run)
            self.publish_state()
        elif run.runner.busy() and not was:
            text = self.running_text()
            self.feedback("progress", self.run_ref, f"running: {text}",
                          {"instruction": text, "chosen_by": run.decide.bb.chosen_by})
        return moved

    def _tick_session(self, session: TeachingSession) -> None:
        now = time.perf_counter()
        result = session.poll()
        if result is not None and result.status == Outcome.RUNNING:  # a selected subtask's next step
            self.feedback("progress", self.current_ref, f"{result.text}: {session.running}",
                          {"instruction": session.running})
        elif result is not None:
            # Everything the step's end costs happens before its result is published: a script sends
            # its next command the moment it sees `success`, and work left for after it (the state,
            # the suggestions) delayed that command's verdict (measured: a bare query to the daemon
            # took 0.50 ms right after a success, 0.27 ms idle). The state comes first, so a client
            # that reads it on `success` already sees the step's end.
            ref, self.current_ref = self.current_ref, None
            offers, ranking = [], []
            if session is self.teach and result.status == Status.SUCCESS and result.step is not None:
                offers = session.suggestions()
                if offers and isinstance(session.matcher, LiveMatcher):
                    ranking = session.matcher.ranking()
            self.publish_state()
            self.report(ref, result)
            if result.reason and result.reason.startswith("loop:"):  # a selected subtask would repeat forever
                self.feedback("help", ref, result.reason,
                              {"reason": Reason.LOOP, "options": [], "choices": [], "state": perceive(self.world).to_dict(),
                               "diagram": result.text, "depth": 2})
            if offers:
                self.feedback("suggestions", None, suggestions_text(offers), {"suggestions": offers, "tasks": ranking})
        elif now - self.last_progress >= PROGRESS_PERIOD:
            self.feedback("progress", self.current_ref, session.progress() or "running",
                          {"instruction": self.running_text()})
            self.last_progress = now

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
        while not self.stopping(signals=True):
            slot = self.inbox.get(timeout=self._pace(moved))
            if slot is not None:
                self._answer_waiting(slot)
                # the verdicts' head start (once per turn: a flood of commands cannot hold off the tick);
                # what came meanwhile is answered after the cues before it, so a cue never follows a
                # later command's ack
                slot = self.inbox.get(timeout=VERDICT_HEAD_START)
                self._run_cues()
                if slot is not None:
                    self._answer_waiting(slot)
                    self._run_cues()
            if self.faults.deferred:
                self.faults.apply_deferred()
            if self.state_due:
                self.state_due = False
                self.publish_state()
            for msg in self.learner.poll():  # store what the background learner finished and announce it
                self.feedback(msg["kind"], None, msg["text"], msg["data"])
            try:
                moved = self.tick()
            except LibraryUnavailable as exc:  # only given up when shutting down; the write was rolled back
                log.warning("stopping with a library write pending: %s", exc)
                break
            if moved and self.running_text() != self._last_running or \
                    moved and time.perf_counter() - self._last_state >= STATE_PERIOD:
                self.publish_state()
            self.frames.maybe_publish(self.world, moved)

    def _answer_waiting(self, slot: Slot) -> None:
        """Answer `slot` and everything already waiting behind it; a command's cues go out before the
        next command is taken (the last one's wait for the head start)."""
        while slot is not None:
            self.process(slot)
            slot = self.inbox.get_nowait()
            if slot is not None:
                self._run_cues()

    def _run_cues(self) -> None:
        cues, self._cues = self._cues, []
        for cue in cues:
            cue()

    def stop(self, *_args) -> None:
        self._stop.set()

    def close(self) -> None:
        run = self.active_run
        if run is not None:
            run.stop()
        for msg in self.learner.close():
            self.feedback(msg["kind"], None, msg["text"], msg["data"])
        self.frames.close()
        self.fleet.close()
        self.link.close()
        self.inbox.refuse_all("the daemon is shutting down")
        self.world.close()
        self.library.close()
