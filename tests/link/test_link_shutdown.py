"""ShutdownSignals takes SIGTERM synchronously in the main thread (see executive/link/shutdown.py)."""

from __future__ import annotations

import signal
import threading

from executive.link import ShutdownSignals


def test_a_terminate_signal_is_taken_by_wait_not_lost_or_fatal():
    signals = ShutdownSignals()
    try:
        assert not signals.pending()
        # aimed at the main thread, where it is blocked: it stays pending until taken
        signal.pthread_kill(threading.main_thread().ident, signal.SIGTERM)
        assert signals.wait(10) == signal.SIGTERM
        assert signals.pending() and signals.received == signal.SIGTERM
    finally:
        signals.restore()


def test_wait_times_out_with_none_when_nothing_arrives():
    signals = ShutdownSignals()
    try:
        assert signals.wait(0.01) is None
    finally:
        signals.restore()
