"""The `demonstration` command: start, undo, select, finish and abort a recorded demonstration.

One demonstration at a time, owned by the instructor who started it (`not_owner`); starting one opens
a library record that stays, so starts are rationed per instructor (`over_quota`).
"""

from __future__ import annotations

import collections
import time
from collections.abc import Callable
from typing import TYPE_CHECKING

from executive.link import Verdict
from executive.link.messages import DemonstrationRequest
from executive.scenario import ScenarioError
from executive.session.daemon_mode import Idle, Teaching
from executive.session.offers import offers_for
from executive.session.teaching import TeachingSession
from executive.vocabulary import Outcome, Status

if TYPE_CHECKING:
    from executive.session.daemon import Daemon

#: demonstrations one instructor may open per minute (each is a library record that stays, even aborted)
DEMONSTRATION_QUOTA = 30


def over_quota(d: Daemon, instructor: str | None) -> Verdict | None:
    """At most DEMONSTRATION_QUOTA demonstrations per instructor in any minute: every start opens a
    record that stays in the library, so a client starting and aborting in a loop would fill the disk."""
    starts = d.starts.get(instructor)
    if starts is None:
        return None
    now = time.monotonic()
    while starts and now - starts[0] > 60.0:
        starts.popleft()
    if len(starts) < DEMONSTRATION_QUOTA:
        if not starts:
            del d.starts[instructor]
        return None
    wait = 60.0 - (now - starts[0])
    who = instructor or "an unnamed instructor"
    return Verdict.reject(f"{who} opened {len(starts)} demonstrations in the last minute, the quota is"
                          f" {DEMONSTRATION_QUOTA}; start the next one in {wait:.0f} s")


def not_owner(d: Daemon, instructor: str | None, what: str) -> Verdict | None:
    """A refusal when a demonstration in progress belongs to someone other than `instructor`.

    A request that names no instructor (plain keys, older clients) is not someone else's; a
    secure deployment only lets instructors use their own keys, where the name is always set."""
    owner = d.teach.instructor if d.teach is not None else None
    if owner is None or instructor is None or instructor == owner:
        return None
    return Verdict.reject(f"the demonstration belongs to {owner}; {instructor}'s {what} is refused (only {owner}"
                          f" instructs, undoes, selects, finishes or aborts it; {instructor} may teach once"
                          f" it is finished or aborted)")


def _who(instructor: str | None) -> str:
    return instructor if instructor is not None else "an unnamed instructor (started without 'instructor')"


def other_task(teach: TeachingSession, req: DemonstrationRequest) -> Verdict | None:
    """A refusal when an action on the demonstration in progress names another task than its own: a
    client that believes it is finishing `box_sorting` while `hanoi` is open must not finish (and teach
    the robot) the wrong one. Nothing is applied; the demonstration stays as it was."""
    if req.task is None or req.task == teach.task:
        return None
    return Verdict.reject(f"the demonstration in progress ({teach.record_id}) is of task {teach.task!r}, but this"
                          f" {req.action} names task {req.task!r}; nothing was done. Send it with \"task\":"
                          f" {teach.task!r} or without 'task' (or abort, then start a demonstration of"
                          f" {req.task!r})")


def start(d: Daemon, req: DemonstrationRequest) -> Verdict:
    if d.teach is not None:
        return Verdict.reject(f"a demonstration of {d.teach.task} by {_who(d.teach.instructor)} is in progress"
                              f" ({d.teach.record_id}); finish or abort it first ({{\"action\": \"finish\"}} or"
                              f" {{\"action\": \"abort\"}})")
    if d.active_run is not None:
        return Verdict.reject("the robot is running a task autonomously; stop it first")
    refused = over_quota(d, req.instructor)
    if refused is not None:
        return refused
    try:
        d.replace_world(req.initial)
    except ScenarioError as exc:
        return Verdict.reject(str(exc))
    task = req.task or d.scenario.name
    teach = TeachingSession(d.world, d.library, task=task, instructor=req.instructor,
                            scenario=d.scenario.name, meta={"source": "zenoh", "seed": d.seed})
    teach.matcher, teach.library_policy = offers_for(d.library, d.fleet)
    rid = teach.start()  # the demonstration exists only once its record does (nothing half-applied)
    d.activity = Teaching(teach)
    d.last_finished = None
    d.starts.setdefault(req.instructor, collections.deque()).append(time.monotonic())
    d.feedback("ack", rid, f"ack: start a demonstration of {task}", {"record": rid, "task": task})
    d.feedback("success", rid, f"demonstration {rid} of {task} started", {"record": rid, "task": task})
    return Verdict.accept(rid)  # type: ignore[arg-type]


def undo(d: Daemon, teach: TeachingSession, req: DemonstrationRequest) -> Verdict:
    result = teach.undo()
    if result.status == Status.REFUSED:
        d.feedback("error", None, f"undo refused: {result.reason}", {"reason": result.reason})
        return Verdict.reject(result.reason or "nothing to undo")
    ref = d.new_id("cmd")
    d.feedback("ack", ref, "ack: undo")
    d.feedback("success", ref, f"undone: {result.step.instruction}", {"undone": result.step.instruction})
    return Verdict.accept(ref)


def finish(d: Daemon, teach: TeachingSession, req: DemonstrationRequest) -> Verdict:
    rid = teach.record_id
    summary = teach.finish(keywords=req.keywords)
    d.last_finished = (teach.instructor, rid, {"record": rid, **summary})  # type: ignore[assignment]
    d.feedback("success", rid, f"demonstration {rid} finished" +
               ("" if summary["goal_reached"] else " (goal not reached: kept, marked failed, not learned from)"),
               {"record": rid, **summary})
    if summary["goal_reached"]:
        d.learner.request(teach.task, teach.instructor, "demonstration", rid)
    d.release(teach)
    d.activity = Idle()
    return Verdict.accept(rid)  # type: ignore[arg-type]


def select(d: Daemon, teach: TeachingSession, req: DemonstrationRequest) -> Verdict:
    if teach.busy:
        return Verdict.reject(f"the robot is busy with '{teach.running}'; select after it has finished")
    call = req.name if req.args is None else f"{req.name}({', '.join(req.args)})"
    result = teach.select(call)  # type: ignore[arg-type]
    if result.status in (Status.REFUSED, Status.FAILED):
        d.feedback("error", None, f"select refused: {result.reason}", {"call": call, "reason": result.reason})
        return Verdict.reject(result.reason or "refused")
    ref = d.new_id("cmd")
    d.feedback("ack", ref, f"ack: {call}", {"instruction": call, "subtask": True})
    if result.status == Outcome.RUNNING:
        d.current_ref = ref
        d.feedback("progress", ref, f"{call}: {teach.running}", {"instruction": teach.running})
    else:
        d.report(ref, result)
    return Verdict.accept(ref)


def abort(d: Daemon, teach: TeachingSession, req: DemonstrationRequest) -> Verdict:
    rid = teach.record_id
    teach.cancel()
    teach.abort()
    d.feedback("success", rid, f"demonstration {rid} aborted (kept, marked incomplete)", {"record": rid})
    d.release(teach)
    d.activity = Idle()
    return Verdict.accept(rid)  # type: ignore[arg-type]


#: the actions on the demonstration in progress (`start` makes one, so it is not among them)
ACTIONS: dict[str, Callable[[Daemon, TeachingSession, DemonstrationRequest], Verdict]] = {
    "undo": undo, "finish": finish, "select": select, "abort": abort}


def on_demonstration(d: Daemon, req: DemonstrationRequest) -> Verdict:
    action = req.action
    if action == "start":
        return start(d, req)
    teach = d.teach
    if teach is None and action == "finish" and d.last_finished is not None \
            and req.instructor in (None, d.last_finished[0]) \
            and req.task in (None, d.last_finished[2].get("task")):
        _, rid, data = d.last_finished
        d.feedback("success", rid, f"demonstration {rid} was already finished; nothing new stored",
                   {**data, "repeated": True})
        return Verdict.accept(rid)
    if teach is None:
        return Verdict.reject(f"no demonstration in progress; send {{\"action\": \"start\", \"task\": ...}} first"
                              f" (got {action!r})")
    refused = not_owner(d, req.instructor, action) or other_task(teach, req)
    if refused is not None:
        return refused
    if teach.busy and action in ("finish", "undo"):
        return Verdict.reject(f"the robot is busy with '{teach.running}'; {action} after it has finished")
    handler = ACTIONS.get(action)
    if handler is None:
        return Verdict.reject(f"demonstration action {action!r} is not available yet; valid: start, undo, finish,"
                              " abort")
    return handler(d, teach, req)
