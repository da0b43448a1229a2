"""The hand-over between Zenoh's callback threads and the daemon's main thread.

A callback thread only puts a `Slot` on the queue; the main thread, which owns PyBullet and SQLite,
answers it. A command (`instruction`, `demonstration`, ...) comes as the link's `Pending` and the
main thread answers its query itself (no second hand-off back to the callback thread), after
`claim()`ing it: one the link already refused as not answered in time is skipped, never carried out.
A data query (`view`, `library`, ...) waits in its callback thread for a JSON-able dict.
"""

from __future__ import annotations

import queue
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field

from executive.link import Pending, Verdict

#: how long a command may wait for the main thread before the link refuses it (it is then never carried out);
#: also how long a data query's callback waits for its answer
VERDICT_TIMEOUT = 20.0


@dataclass
class Slot:
    kind: str  # a command's name (link.keys.COMMANDS) or, with `query`, a data query's name
    request: object
    query: bool = False
    #: set once answered; only a data query's callback waits on it (a command's Pending replies itself),
    #: so a command goes without one (an Event is a Condition and two locks on every command's path)
    done: threading.Event | None = None
    verdict: object = None  # a Verdict for a command, a dict for a query
    received: float = field(default_factory=time.perf_counter)
    pending: Pending | None = None  # a command's open query: answered from the main thread

    def claim(self) -> bool:
        """False for a command the link already refused (not answered in time): it must not happen now."""
        return self.pending is None or self.pending.claim()

    def answer(self, verdict: object) -> None:
        self.verdict = verdict
        if self.pending is not None:
            self.pending.answer(verdict)  # type: ignore[arg-type]
        if self.done is not None:
            self.done.set()


class Inbox:
    def __init__(self) -> None:
        self._queue: queue.Queue[Slot] = queue.Queue()

    # -- the Zenoh side (callback threads) ---------------------------------------------------------
    def submit(self, pending: Pending) -> None:
        """A command, handed over by the link (`LinkServer(submit=...)`)."""
        self._queue.put(Slot(pending.kind, pending.request, pending=pending))

    def asker(self, name: str) -> Callable[[object], dict]:
        """A data query answered on the main thread (it reads the live world or the library)."""
        def answer(request):
            slot = Slot(name, request, query=True, done=threading.Event())
            self._queue.put(slot)
            if not slot.done.wait(VERDICT_TIMEOUT):
                return {"ok": False, "error": f"the daemon did not answer the {name} query within {VERDICT_TIMEOUT:.0f} s"}
            return slot.verdict
        return answer

    # -- the main thread ----------------------------------------------------------------------------
    def get(self, timeout: float) -> Slot | None:
        """The next slot, waiting at most `timeout` s (None when nothing came)."""
        try:
            return self._queue.get(timeout=timeout)
        except queue.Empty:
            return None

    def get_nowait(self) -> Slot | None:
        try:
            return self._queue.get_nowait()
        except queue.Empty:
            return None

    def refuse_all(self, error: str) -> None:
        """Callers still waiting get an answer (at shutdown)."""
        while (slot := self.get_nowait()) is not None:
            slot.answer(Verdict.reject(error))
