"""Planning time per instruction, measured from outside the product: every skill plans its motion
in `SkillRun._plan` (called at start and on each retry), so wrapping it times exactly the planning."""

from __future__ import annotations

import contextlib
import time

from executive.skills import run as skill_run


@contextlib.contextmanager
def timing_planning():
    """Yield a list that collects (verb, wall seconds, CPU seconds) for every plan made inside the
    block (CPU time too: on a shared machine wall time also counts the other processes' turns)."""
    record: list[tuple[str, float, float]] = []
    original = skill_run.SkillRun._plan

    def timed(self):
        t0, c0 = time.perf_counter(), time.process_time()
        try:
            return original(self)
        finally:
            record.append((self.spec.verb, time.perf_counter() - t0, time.process_time() - c0))

    skill_run.SkillRun._plan = timed
    try:
        yield record
    finally:
        skill_run.SkillRun._plan = original
