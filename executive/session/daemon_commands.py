"""The daemon's commands (PROTOCOL.md): instruction, demonstration, execute, correction, interrupt.

Each handler runs on the main thread, checks the command against what the daemon is doing now
(`daemon_mode.Activity`), acts, publishes its cues and returns the verdict. Handlers write to the
library before they change anything, so a write that fails leaves nothing half-applied.
`COMMANDS` is the one table the daemon dispatches on.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import TYPE_CHECKING

from executive.language import parse_option
from executive.link import Verdict
from executive.link.messages import (CorrectionRequest, DemonstrationRequest, ExecuteRequest, InstructionRequest,
                                     InterruptRequest)
from executive.scenario import ScenarioError
from executive.session.daemon_demonstration import not_owner, on_demonstration
from executive.session.daemon_mode import Idle, Running, Teaching
from executive.session.execution import ExecutionSession
from executive.session.learning import NothingToLearn, load_policy, saver
from executive.session.teaching import TeachingSession
from executive.vocabulary import DONE, Outcome, Status

if TYPE_CHECKING:
    from executive.session.daemon import Daemon


def session_for(d: Daemon, instructor: str | None) -> TeachingSession:
    """Where an instruction goes: the demonstration in progress, else the free session (made on first use)."""
    if isinstance(d.activity, Teaching):
        return d.activity.demo
    free = d.activity.free if isinstance(d.activity, Idle) else None
    if free is None:
        free = TeachingSession(d.world, None, task=d.scenario.name, instructor=instructor,
                               scenario=d.scenario.name, keep=1)  # recorded nowhere: keep only the last
        free.start()
        d.activity = Idle(free)
    return free


def on_instruction(d: Daemon, req: InstructionRequest) -> Verdict:
    if d.active_run is not None:
        return Verdict.reject("the robot is running a task autonomously; send a correction "
                              "(l3d/<robot>/correction) or an interrupt instead")
    if d.paused:
        return Verdict.reject("the robot is paused; send interrupt resume (or stop) first")
    refused = not_owner(d, req.instructor, "instruction")
    if refused is not None:
        return refused
    session = session_for(d, req.instructor)
    result = session.begin(req.text)
    if result.instruction is not None and result.instruction.verb == DONE:
        # a newcomer types "done" or "I'm finished" instead of pressing Finished: the same finish
        if session is d.teach:
            return on_demonstration(d, DemonstrationRequest(action="finish", instructor=req.instructor))
        return Verdict.reject(f"'{req.text}' finishes a demonstration, and none is open; to teach, start one"
                              " first (demonstration start, the page's Start demonstration)")
    if result.status == Status.REFUSED:
        d.feedback("error", None, f"refused: {req.text}: {result.reason}",
                   {"instruction": req.text, "reason": result.reason, "bad": True})
        return Verdict.reject(result.reason or "refused")
    ref = d.new_id("cmd")
    d.feedback("ack", ref, f"ack: {result.text}", {"instruction": result.text})
    if result.status == Outcome.RUNNING:
        d.current_ref = ref
        d.last_progress = time.perf_counter()
        d.after_verdict.append(lambda: d.feedback("progress", ref, session.progress() or f"running: {result.text}",
                                                  {"instruction": result.text}))
    else:
        d.report(ref, result)
    return Verdict.accept(ref)


def on_execute(d: Daemon, req: ExecuteRequest) -> Verdict:
    if d.teach is not None:
        return Verdict.reject("a demonstration is in progress; finish or abort it before an autonomous run")
    if d.active_run is not None:
        return Verdict.reject("an autonomous run is in progress; stop it first")
    task = req.task or d.scenario.name
    try:
        policy = load_policy(d.library, task, instructor=req.instructor)
    except NothingToLearn as exc:
        if d.learner.pending(task):
            return Verdict.reject(f"the robot is still learning {task} from what it was just taught; execute"
                                  " again after the `learned` feedback")
        return Verdict.reject(str(exc))
    try:
        d.replace_world(req.initial)
    except ScenarioError as exc:
        return Verdict.reject(str(exc))
    ref = d.new_id("run")
    d.run_ref = ref
    d.paused = False
    run = ExecutionSession(d.world, policy, d.library, task=task, scenario=d.scenario.name,
                           instructor=req.instructor, max_steps=req.max_steps or 200, wait_for_help=True,
                           notify=lambda kind, text, data: d.feedback(kind, ref, text, data),
                           on_diagram_update=saver(d.library, task, policy, req.instructor), slices_per_tick=1,
                           meta={"source": "zenoh", "initial": req.initial, "seed": d.seed})
    run.start()  # the run exists only once its record does (nothing half-applied)
    d.activity = Running(run)
    d.feedback("ack", ref, f"autonomous run of {task} started", {"record": run.record_id, "task": task,
                                                                 "version": d.version(task, req.instructor)})
    return Verdict.accept(ref)


def on_correction(d: Daemon, req: CorrectionRequest) -> Verdict:
    run = d.active_run
    if run is None:
        return Verdict.reject("no autonomous run in progress: corrections answer help requests or replace the"
                              " step just taken during `execute`; to teach, send an instruction")
    owner = run.instructor
    if owner is not None and req.instructor != owner:
        return Verdict.reject(f"the run decides with {owner}'s diagram and belongs to {owner}; {req.instructor}"
                              f" may correct runs that use their own diagram or the shared one")
    error = run.correct(req.text, req.instructor)
    if error:
        d.feedback("error", None, f"correction refused: {error}", {"reason": error})
        return Verdict.reject(error)
    ref = d.new_id("cmd")
    understood = parse_option(req.text, d.scenario.lexicon()).text  # the canonical form applied
    d.feedback("ack", ref, f"ack: correction {understood}",
               {"correction": understood, "instructor": req.instructor, "run": d.run_ref})
    d.learner.request(run.task, req.instructor, "correction", run.record_id)
    return Verdict.accept(ref)


def on_interrupt(d: Daemon, req: InterruptRequest) -> Verdict:
    action = req.action
    run = d.active_run
    session = d.activity.session
    ref = d.new_id("int")
    if action == "pause":
        if d.paused:
            return Verdict.reject("already paused; send resume or stop")
        if run is not None:
            run.pause()
        elif session is not None and session.busy:
            session.pause()
        d.paused = True
        d.feedback("ack", ref, "paused", {"action": "pause"})
    elif action == "resume":
        if not d.paused:
            return Verdict.reject("not paused; nothing to resume (resume follows an interrupt pause)")
        d.paused = False
        if run is not None:
            run.resume()
        elif session is not None and session.busy:
            session.resume()
        d.feedback("ack", ref, "resumed", {"action": "resume"})
    else:  # stop
        d.paused = False
        if run is not None:
            run.stop()
            d.run_ended(run)
        elif session is not None and session.busy:
            stopped = session.cancel()
            d.feedback("error", d.current_ref, f"{stopped}: stopped", {"instruction": stopped, "result": Outcome.STOPPED})
            d.current_ref = None
        else:
            return Verdict.reject("nothing is running: stop ends an autonomous run or the running instruction")
        d.feedback("ack", ref, "stopped", {"action": "stop"})
    return Verdict.accept(ref)


#: command name (link.keys.COMMANDS) → its handler
COMMANDS: dict[str, Callable[[Daemon, object], Verdict]] = {
    "instruction": on_instruction,  # type: ignore[dict-item]
    "demonstration": on_demonstration,  # type: ignore[dict-item]
    "execute": on_execute,  # type: ignore[dict-item]
    "correction": on_correction,  # type: ignore[dict-item]
    "interrupt": on_interrupt,  # type: ignore[dict-item]
}


def command_line(kind: str, request, verdict: Verdict, lexicon=None) -> str:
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
