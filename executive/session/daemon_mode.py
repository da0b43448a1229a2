"""What the daemon is doing, as one typed value: idle, teaching or running a task autonomously.

The daemon used to keep this in several nullable fields (a demonstration, a free session, a run and
its ref) whose valid combinations only the code knew. `Activity` is exactly one of `Idle`, `Teaching`
or `Running`, so a demonstration and a run can never both be in progress, and `Mode` is the word
`l3d/<robot>/state` publishes (PROTOCOL.md). Pausing is not an activity: a demonstration, a free
instruction and a run can each be paused and resumed, so `paused` stays a flag beside it.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from typing import Union

from executive.session.execution import ExecutionSession
from executive.session.teaching import TeachingSession


class Mode(StrEnum):
    """The `mode` of `l3d/<robot>/state` and of the fleet's status query (its members are the wire strings)."""

    IDLE = "idle"
    TEACH = "teach"
    AUTONOMOUS = "autonomous"
    PAUSED = "paused"  # an interrupt paused the robot, or the library cannot be written


@dataclass(frozen=True)
class Idle:
    """Nothing recorded is in progress. `free` takes instructions outside a demonstration (recorded
    nowhere); it is made on the first such instruction and dropped when the world is replaced."""

    free: TeachingSession | None = None

    @property
    def session(self) -> TeachingSession | None:
        return self.free


@dataclass(frozen=True)
class Teaching:
    """A demonstration in progress: instructions, undo and select go to its session."""

    demo: TeachingSession

    @property
    def session(self) -> TeachingSession:
        return self.demo


@dataclass(frozen=True)
class Running:
    """An autonomous run. It becomes `Idle` as soon as it ends (the `done` cue)."""

    run: ExecutionSession

    @property
    def session(self) -> None:
        return None


Activity = Union[Idle, Teaching, Running]


def mode_of(activity: Activity, paused: bool) -> Mode:
    if paused:
        return Mode.PAUSED
    if isinstance(activity, Running) and not activity.run.finished:
        return Mode.AUTONOMOUS
    if isinstance(activity, Teaching):
        return Mode.TEACH
    return Mode.IDLE
