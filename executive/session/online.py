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

The three steps are session/learning.py's read_update, compute_update and store_update, the same
ones `update_with` and `executive learn` run in one thread, so an on-line result is the batch one.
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
    """What the worker learns from (read on the main thread by learning.read_update)."""

    request: _Request
    update: learning.Update


@dataclass
class Learned:
    """A worker's result, stored by the main thread (learning.store_update)."""

    request: _Request
    updated: learning.Updated

    @property
    def used(self) -> frozenset[str]:
        return self.updated.update.used


def learn_job(job: _Job) -> Learned:
    """The worker's part: no world, no database — learning.compute_update, exactly what
    `update_with` and `executive learn` compute, so an on-line result equals the batch one."""
    return Learned(job.request, learning.compute_update(job.update))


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
        """The shared policy and the demonstrator's (or corrector's) own, if they have demonstrations."""
        try:
            update = learning.read_update(self.library, req.task, instructors=[req.instructor] if req.instructor else [])
        except learning.NothingToLearn:
            return None
        return _Job(req, update)

    def _store(self, result: Learned) -> dict:
        req = result.request
        report = learning.store_update(self.library, result.updated,
                                       meta={"source": f"online {req.trigger}", "trigger": req.record})
        seconds = round(time.perf_counter() - req.since, 3)
        data = {"task": req.task, "instructor": req.instructor, "version": report.version, "seconds": seconds,
                "instructor_version": report.instructors.get(req.instructor) if req.instructor else None,
                "trigger": req.trigger, "record": req.record,
                "demonstrations": report.demonstrations, "corrections": report.corrections}
        return {"kind": "learned", "text": f"learned {req.task} v{report.version} in {seconds:.2f} s"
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
