"""Key expressions of one robot's Zenoh interface.

All keys live under `l3d/<robot>` so that several robots (or several test daemons) can share one
Zenoh network without hearing each other; the robot name is checked here because a name with a
wildcard or a slash would silently widen every key built from it.
"""

from __future__ import annotations

from dataclasses import dataclass

PREFIX = "l3d"
DEFAULT_ROBOT = "pr2"

#: commands are queries; each kind has its own queryable and its own request model
COMMANDS: tuple[str, ...] = ("instruction", "correction", "interrupt", "demonstration", "execute")
#: what the daemon publishes
PUBLICATIONS: tuple[str, ...] = ("feedback", "state")

_FORBIDDEN = set("/*$#?")


def check_robot(robot: str) -> str:
    """The robot name as a single key chunk, or a ValueError saying what is wrong with it."""
    if not isinstance(robot, str) or not robot:
        raise ValueError("robot name must be a non-empty string, e.g. 'pr2'")
    bad = sorted({c for c in robot if c in _FORBIDDEN or c.isspace()})
    if bad:
        raise ValueError(
            f"robot name {robot!r} contains {', '.join(repr(c) for c in bad)}; use letters, digits, '-', '_' or '.'")
    return robot


@dataclass(frozen=True)
class Keys:
    """Every key expression the daemon and its clients use for one robot."""

    robot: str = DEFAULT_ROBOT

    def __post_init__(self) -> None:
        check_robot(self.robot)

    @property
    def prefix(self) -> str:
        return f"{PREFIX}/{self.robot}"

    @property
    def instruction(self) -> str:
        return f"{self.prefix}/instruction"

    @property
    def correction(self) -> str:
        return f"{self.prefix}/correction"

    @property
    def interrupt(self) -> str:
        return f"{self.prefix}/interrupt"

    @property
    def demonstration(self) -> str:
        return f"{self.prefix}/demonstration"

    @property
    def execute(self) -> str:
        return f"{self.prefix}/execute"

    @property
    def feedback(self) -> str:
        return f"{self.prefix}/feedback"

    @property
    def state(self) -> str:
        return f"{self.prefix}/state"

    @property
    def alive(self) -> str:
        return f"{self.prefix}/alive"

    def command(self, kind: str) -> str:
        """The queryable key of a command kind; unknown kinds name the valid ones."""
        if kind not in COMMANDS:
            raise ValueError(f"unknown command kind {kind!r}; valid kinds: {', '.join(COMMANDS)}")
        return f"{self.prefix}/{kind}"

    def kind_of(self, key_expr: str) -> str | None:
        """The command kind a concrete key belongs to, or None if it is not one of this robot's commands."""
        head, _, kind = str(key_expr).rpartition("/")
        return kind if head == self.prefix and kind in COMMANDS else None


def keys(robot: str = DEFAULT_ROBOT) -> Keys:
    return Keys(robot)
