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
PUBLICATIONS: tuple[str, ...] = ("feedback", "state", "camera")
#: questions the daemon answers with data rather than a verdict (the teaching page's helpers; docs/protocol.md)
QUERIES: tuple[str, ...] = ("view", "vocabulary", "choices", "library")

_FORBIDDEN = set("/*$#?")

#: every robot's liveliness token: how the fleet finds the robots on one network
ALIVE_ANY = f"{PREFIX}/*/alive"


def robot_of_alive(key_expr: str) -> str | None:
    """The robot a liveliness key `l3d/<robot>/alive` announces, or None for any other key (and for a
    token whose robot name no daemon could have: nothing can be asked under it)."""
    parts = str(key_expr).split("/")
    if len(parts) != 3 or parts[0] != PREFIX or parts[2] != "alive":
        return None
    try:
        return check_robot(parts[1])
    except ValueError:
        return None


#: longest instructor name: it is one key chunk and one ACL subject, and it is shown in every cue
MAX_INSTRUCTOR = 64


def check_instructor(name: object) -> str:
    """An instructor name usable as one key chunk (`l3d/<robot>/<command>/<name>`), else a ValueError.

    The name becomes the last chunk of the instructor's own command keys, which an access-control
    policy grants to exactly that user; a wildcard or a slash in it would widen that grant.
    """
    if not isinstance(name, str) or not name.strip():
        raise ValueError("instructor name must be a non-empty string, e.g. 'p01'")
    if len(name) > MAX_INSTRUCTOR:
        raise ValueError(f"instructor name is {len(name)} characters long; at most {MAX_INSTRUCTOR}")
    bad = sorted({c for c in name if c in _FORBIDDEN})
    if bad:
        raise ValueError(f"instructor name {name!r} contains {', '.join(repr(c) for c in bad)}; it is one key"
                         " chunk (use letters, digits, spaces, '-', '_' or '.')")
    if name != name.strip():
        raise ValueError(f"instructor name {name!r} starts or ends with white space")
    return name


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
    def camera(self) -> str:
        return f"{self.prefix}/camera"

    def query(self, name: str) -> str:
        """The key of one of the daemon's data queries (QUERIES); unknown names name the valid ones."""
        if name not in QUERIES:
            raise ValueError(f"unknown query {name!r}; valid queries: {', '.join(QUERIES)}")
        return f"{self.prefix}/{name}"

    @property
    def alive(self) -> str:
        return f"{self.prefix}/alive"

    # -- the fleet's keys (docs/protocol.md "Fleet"): one robot's library, served to the others --------
    @property
    def library_index(self) -> str:
        return f"{self.prefix}/library/index"

    def library_doc(self, kind: str, name: str) -> str:
        """One library document, `l3d/<robot>/library/<kind>/<name>` (kind: task or subtask)."""
        return f"{self.prefix}/library/{kind}/{name}"

    @property
    def library_docs(self) -> str:
        """What the daemon serves for the fleet: every `library/<…>/…` key (the bare `library` key
        is the page's own query)."""
        return f"{self.prefix}/library/*/**"

    @property
    def status(self) -> str:
        return f"{self.prefix}/status"

    def command(self, kind: str) -> str:
        """The queryable key of a command kind; unknown kinds name the valid ones."""
        if kind not in COMMANDS:
            raise ValueError(f"unknown command kind {kind!r}; valid kinds: {', '.join(COMMANDS)}")
        return f"{self.prefix}/{kind}"

    def command_for(self, kind: str, instructor: str) -> str:
        """The instructor's own key of a command kind, `l3d/<robot>/<kind>/<instructor>` (Who may command)."""
        return f"{self.command(kind)}/{check_instructor(instructor)}"

    def instructor_commands(self, kind: str) -> str:
        """The key expression the daemon serves for every instructor's key of `kind`."""
        return f"{self.command(kind)}/*"

    def kind_of(self, key_expr: str) -> str | None:
        """The command kind a concrete key belongs to, or None if it is not one of this robot's commands."""
        return self.split_command(key_expr)[0]

    def split_command(self, key_expr: str) -> tuple[str | None, str | None]:
        """(kind, instructor) of a command key: instructor None on the plain key; (None, None) if foreign."""
        rest = str(key_expr).removeprefix(self.prefix + "/")
        if rest == str(key_expr):
            return None, None
        kind, _, who = rest.partition("/")
        if kind not in COMMANDS or "/" in who:
            return None, None
        return kind, (who or None)


def keys(robot: str = DEFAULT_ROBOT) -> Keys:
    return Keys(robot)
