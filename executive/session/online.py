"""On-line learning in the daemon (seed 7.5.2): relearn after every finished demonstration and
every accepted correction, in the background, and tell the instructors when the new version is in.

The daemon's main thread owns PyBullet and SQLite, so the work is split in three:
1. `request()` (main thread) notes what changed: a task, who taught it, what triggered it.
2. `poll()` (main thread), when the worker is free, reads what the learner needs from the library
   (the task's usable demonstrations, its corrections in force, other tasks' subtasks, the current
   policy for subtask names) and hands that plain data to the worker thread.
3. The worker learns — decision/ only: numpy and Python, no world, no database — and returns the
   policies as text. The next `poll()` stores them as new diagram versions and returns what to
   announce as `learned` feedback; the next `execute` loads that version.

Only what changed is relearned: the shared policy and the policy of the instructor who taught or
corrected, not every instructor's. Requests for the same task and instructor made while a job
runs coalesce into one more job with the newest data, so a burst costs at most two relearns.
"""

from __future__ import annotations

import logging
import time
from collections import OrderedDict
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass, field

from executive.decision import HierarchicalPolicy, learn_policy
from executive.memory import Library
from executive.session import learning

log = logging.getLogger("executive.online")


@dataclass
class _Request:
    task: str
    instructor: str | None
    trigger: str  # demonstration | correction
    record: str | None
    since: float = field(default_factory=time.perf_counter)


@dataclass
class _Job:
    """Everything the worker needs, read on the main thread: plain data and fresh policy objects."""

    request: _Request
    demos: list[dict]
    fixes: list[dict]
    reuse: list[HierarchicalPolicy] | None
    previous: object | None  # the task's current shared policy, whose subtask names are kept
    used: frozenset[str] = frozenset()  # ids of the corrections replayed


@dataclass
class Learned:
    """A worker's result, stored by the main thread."""

    request: _Request
    blob: str
    meta: dict
    parts: dict[str, str]  # subtask name -> its diagram
    own: str | None  # the instructor's own policy, if they have demonstrations
    corrections: int
    used: frozenset[str] = frozenset()


def learn_job(job: _Job) -> Learned:
    """The worker's part: no world, no database. Mirrors learning.learn_task for one instructor."""
    req = job.request
    policy = learn_policy(job.demos, task=req.task, library_subtasks=job.reuse)
    learning.keep_names_from(policy, job.previous)
    applied = learning._replay(policy, job.fixes)
    meta = {"format": "hierarchical", "demonstrations": len(job.demos), "corrections": applied,
            "subtasks": sorted(policy.subtasks), "hidden": list(policy.hidden), "source": f"online {req.trigger}",
            "trigger": req.record}
    parts = {name: part for name, part in policy.parts().items() if name in policy.subtasks}
    own = None
    if req.instructor and any(d["instructor"] == req.instructor for d in job.demos):
        mine = learn_policy(job.demos, task=req.task, library_subtasks=job.reuse, instructor=req.instructor)
        learning.keep_names_from(mine, job.previous)
        learning._replay(mine, [f for f in job.fixes if f.get("instructor") == req.instructor])
        own = mine.to_json()
    return Learned(req, policy.to_json(), meta, parts, own, applied, job.used)


class OnlineLearner:
    """One background worker; `request` and `poll` are called from the daemon's main thread only."""

    def __init__(self, library: Library) -> None:
        self.library = library
        self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="online-learning")
        #: (task, instructor) -> the newest request not yet started
        self._waiting: OrderedDict[tuple[str, str | None], _Request] = OrderedDict()
        self._running: tuple[_Request, Future] | None = None

    def request(self, task: str, instructor: str | None, trigger: str, record: str | None = None) -> None:
        old = self._waiting.pop((task, instructor), None)
        self._waiting[(task, instructor)] = _Request(task, instructor, trigger, record,
                                                     old.since if old else time.perf_counter())

    def pending(self, task: str) -> bool:
        """True while something about `task` is still being (or waiting to be) learned."""
        running = self._running is not None and self._running[0].task == task
        return running or any(r.task == task for r in self._waiting.values())

    @property
    def idle(self) -> bool:
        return self._running is None and not self._waiting

    def poll(self) -> list[dict]:
        """Store a finished job, start the next; returns `learned`/`error` announcements (kind, text, data)."""
        out = []
        if self._running is not None and self._running[1].done():
            req, fut = self._running
            self._running = None
            try:
                result = fut.result()
                withdrawn = result.used - {c.id for c in self.library.corrections(req.task)}
                if withdrawn:  # taken back while the job ran: learn again rather than store it
                    self._waiting.setdefault((req.task, req.instructor), req)
                else:
                    out.append(self._store(result))
            except Exception as exc:  # a learner failure must not take the daemon down
                log.exception("on-line learning of %s failed", req.task)
                out.append({"kind": "error", "text": f"learning {req.task} failed: {type(exc).__name__}: {exc}",
                            "data": {"task": req.task, "instructor": req.instructor, "learning": True,
                                     "reason": f"{type(exc).__name__}: {exc}"}})
        if self._running is None and self._waiting:
            _key, req = self._waiting.popitem(last=False)
            job = self._job(req)
            if job is None:
                out.append({"kind": "error", "text": f"nothing to learn for {req.task}: no complete demonstration"
                            " reached the goal", "data": {"task": req.task, "instructor": req.instructor,
                                                           "learning": True, "reason": "no usable demonstrations"}})
            else:
                self._running = (req, self._pool.submit(learn_job, job))
        return out

    def _job(self, req: _Request) -> _Job | None:
        demos = learning.demonstrations(self.library, req.task)
        if not demos:
            return None
        try:
            previous = learning.load_policy(self.library, req.task)
        except learning.NothingToLearn:
            previous = None
        fixes = [c for c in self.library.corrections(req.task) if c.data.get("state") is not None]
        return _Job(req, demos, [c.data for c in fixes], learning.other_subtasks(self.library, req.task) or None,
                    previous, frozenset(c.id for c in fixes))

    def _store(self, result: Learned) -> dict:
        req = result.request
        version = self.library.save_diagram(req.task, result.blob, meta=result.meta)
        for name, part in result.parts.items():
            self.library.save_diagram(name, part, kind="subtask", meta={"learned_in": req.task})
        own = None
        if result.own is not None:
            own = self.library.save_diagram(req.task, result.own, instructor=req.instructor,
                                            meta={**result.meta, "instructor": req.instructor})
        seconds = round(time.perf_counter() - req.since, 3)
        data = {"task": req.task, "instructor": req.instructor, "version": version, "seconds": seconds,
                "instructor_version": own, "trigger": req.trigger, "record": req.record,
                "demonstrations": result.meta["demonstrations"], "corrections": result.corrections}
        return {"kind": "learned", "text": f"learned {req.task} v{version} in {seconds:.2f} s"
                f" (after the {req.trigger} by {req.instructor or 'anonymous'})", "data": data}

    def close(self, timeout: float = 30.0) -> list[dict]:
        """Finish the job in flight (its result is stored); requests not started are dropped (the
        demonstrations are in the library, `executive learn` learns from them)."""
        self._waiting.clear()
        out = []
        if self._running is not None:
            deadline = time.perf_counter() + timeout
            while not self._running[1].done() and time.perf_counter() < deadline:
                time.sleep(0.01)
            if self._running[1].done():
                out = self.poll()
        self._pool.shutdown(wait=False, cancel_futures=True)
        return out
