"""What the daemon does while the library cannot be written (locked by another process, disk full).

The library calls `stalled` between attempts of a failed write and `resumed` once one lands
(`memory.Library.guard`). Meanwhile the robot is held (nothing ticks while the write is pending),
the instructors are told once why, commands are still answered — interrupts accepted and applied
once the write is done, the rest refused — and a command's own write gives up after COMMAND_STALL
so that its verdict (nothing of it stored) still comes in time.
"""

from __future__ import annotations

import logging
import threading
import time
from typing import TYPE_CHECKING

from executive.link import Verdict
from executive.memory import LibraryUnavailable
from executive.session.daemon_commands import on_interrupt
from executive.session.daemon_inbox import Slot
from executive.vocabulary import Reason

if TYPE_CHECKING:
    from executive.session.daemon import Daemon

log = logging.getLogger("executive.daemon")

#: s between attempts of a library write that failed transiently (locked, disk full); commands are
#: answered in between, so an interrupt waits at most this long
LIBRARY_RETRY = 0.2
#: s a command's own library write may stall before that command is refused (nothing of it stored)
COMMAND_STALL = 3.0


class LibraryFaults:
    def __init__(self, daemon: Daemon) -> None:
        self.d = daemon
        self.stalled: str | None = None  # why the library cannot be written now (the robot is held)
        self.in_command: str | None = None  # the kind of command being handled (its writes may give up)
        self._after_stall: list = []  # interrupts accepted during a stall, applied once it is over

    def on_stalled(self, reason: str, attempt: int, waited: float) -> None:
        """A write failed transiently: hold the robot (nothing ticks while the write is pending), say why
        once, answer commands meanwhile (interrupts accepted, the rest refused), then let it retry."""
        d = self.d
        if threading.current_thread() is not threading.main_thread():  # e.g. the on-line learner's thread
            if d.stopping():
                raise LibraryUnavailable(f"{reason}; given up because the daemon is shutting down")
            time.sleep(LIBRARY_RETRY)  # only the main thread may touch the world and the command queue
            return
        if self.stalled is None:
            self.stalled = reason
            # ref null: the command in flight has not failed (its own success or error follows); data.during names it
            d.feedback("error", None,
                       f"the library cannot be written: {reason}; the robot is paused and the write is retried",
                       {"reason": Reason.LIBRARY, "detail": reason, "paused": True, "during": d.current_ref or d.run_ref})
            d.publish_state()
        if d.stopping(signals=True):
            raise LibraryUnavailable(f"{reason}; given up because the daemon is shutting down")
        if self.in_command is not None and waited >= COMMAND_STALL:
            raise LibraryUnavailable(f"{reason} (for {waited:.0f} s); nothing of it was stored, try again")
        deadline = time.perf_counter() + LIBRARY_RETRY
        while (left := deadline - time.perf_counter()) > 0:
            slot = d.inbox.get(timeout=left)
            if slot is None:
                break
            self._answer(slot)

    def _answer(self, slot: Slot) -> None:
        d = self.d
        if slot.query:  # the page's read-only queries (camera view, vocabulary, ...)
            d.process(slot)
            return
        if not slot.claim():
            return
        if slot.kind == "interrupt":
            ref = d.new_id("int")
            self._after_stall.append(slot.request)
            action = slot.request.action  # type: ignore[attr-defined]
            d.feedback("ack", ref, f"{action}: accepted; nothing moves while the library cannot be written, and"
                       f" the {action} applies as soon as it can", {"action": action, "deferred": True})
            slot.answer(Verdict.accept(ref))
        else:
            slot.answer(Verdict.reject(f"the library cannot be written ({self.stalled}); the robot is paused"
                                       " until it can, and only interrupts are taken meanwhile"))

    def on_resumed(self) -> None:
        if self.stalled is None:
            return
        self.stalled = None
        d = self.d
        d.feedback("success", None, "the library can be written again; resuming",
                   {"reason": Reason.LIBRARY, "resumed": True, "during": d.current_ref or d.run_ref})
        d.state_due = True

    @property
    def deferred(self) -> bool:
        return bool(self._after_stall)

    def apply_deferred(self) -> None:
        """The interrupts accepted during a stall, in the order they came."""
        while self._after_stall:
            request = self._after_stall.pop(0)
            try:
                verdict = on_interrupt(self.d, request)
                if not verdict.ok:
                    log.info("deferred %s: %s", request.action, verdict.error)
            except Exception:
                log.exception("applying a deferred %s failed", request.action)
