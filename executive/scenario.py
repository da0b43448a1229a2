"""Scenario files: one TOML file per world, validated by pydantic.

A scenario is data only — fixtures, movable objects, the verbs allowed, the rules, goals and the
features perception exposes — plus the name of its *domain* (`domain = "kitchen"`): the package
that gives a world family its typed state, predicates, behaviours, perception features and goal
judges (`executive/hw/domain.py`). Loading a scenario does not import its domain (clients that only
parse instructions stay light); a World does, and checks that the domain provides what the file uses. Errors name the file, the field and the reason, because the people
who write scenarios are robotics engineers editing a text file, not Python programmers.
"""

from __future__ import annotations

import json
import math
import os
import tomllib
import weakref
from importlib import resources
from importlib.resources.abc import Traversable
from pathlib import Path
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from executive.language import Lexicon
from executive.vocabulary import VERBS

# The built-in scenarios ship inside the package (package data, found through importlib.resources) so a
# plain `pip install .` carries them; EXECUTIVE_SCENARIOS points the lookup of bare names at another folder.
_ENV_DIR = os.environ.get("EXECUTIVE_SCENARIOS")
SCENARIO_DIR: Traversable = Path(_ENV_DIR) if _ENV_DIR else resources.files("executive") / "scenarios"


def scenario_names() -> list[str]:
    """The names a bare scenario argument may take (the .toml files in SCENARIO_DIR), sorted."""
    return sorted(x.name[:-len(".toml")] for x in SCENARIO_DIR.iterdir() if x.name.endswith(".toml"))

Colour = tuple[float, float, float, float]
NAMED_COLOURS: dict[str, Colour] = {
    "red": (0.85, 0.1, 0.1, 1.0), "green": (0.1, 0.7, 0.2, 1.0), "blue": (0.1, 0.25, 0.9, 1.0),
    "yellow": (0.95, 0.85, 0.1, 1.0), "purple": (0.55, 0.15, 0.7, 1.0), "turquoise": (0.1, 0.8, 0.8, 1.0),
    "wood": (0.6, 0.45, 0.3, 1.0), "grey": (0.5, 0.5, 0.5, 1.0), "white": (0.95, 0.95, 0.95, 1.0),
    "black": (0.1, 0.1, 0.1, 1.0), "brown": (0.45, 0.3, 0.15, 1.0), "silver": (0.75, 0.75, 0.78, 1.0),
    "orange": (0.95, 0.55, 0.1, 1.0), "cream": (0.95, 0.9, 0.75, 1.0), "dark red": (0.5, 0.05, 0.1, 1.0),
    "olive": (0.5, 0.5, 0.1, 1.0), "beige": (0.85, 0.78, 0.6, 1.0),
}


#: feature groups every world reports without a domain: objects (where each is), grippers, robot
#: (where it is), rooms (which room), layout (relative placements on setting fixtures), stacks (what
#: each flat-topped object carries)
GENERIC_GROUPS: tuple[str, ...] = ("objects", "grippers", "robot", "rooms", "layout", "stacks")


class ScenarioError(ValueError):
    """A scenario file that cannot be used; the message names the file, the field and the reason."""


#: the largest magnitude any number in a scenario may have (metres, kilograms, seconds, counts)
NUMBER_LIMIT = 1e6


def _numbers(value: object, where: str = "") -> None:
    """Refuse NaN, infinities and absurd magnitudes anywhere in the raw data, naming the field."""
    if isinstance(value, bool):
        return
    if isinstance(value, (int, float)):
        if not math.isfinite(value) or abs(value) > NUMBER_LIMIT:
            raise ValueError(f"{where or 'a number'} is {value!r}: numbers must be finite and within "
                             f"±{NUMBER_LIMIT:g}")
    elif isinstance(value, dict):
        for k, v in value.items():
            _numbers(v, f"{where}.{k}" if where else str(k))
    elif isinstance(value, (list, tuple)):
        for i, v in enumerate(value):
            _numbers(v, f"{where}[{i}]")


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    @model_validator(mode="before")
    @classmethod
    def _finite(cls, data: object) -> object:
        if isinstance(data, dict):
            _numbers(data)
        return data


class _Shaped(_Strict):
    """A body with a `size` (every extent > 0) and a `colour` (a name or RGBA)."""

    @field_validator("colour", mode="before", check_fields=False)
    @classmethod
    def _colour_value(cls, v: object) -> Colour:
        return _colour(v)

    @field_validator("size", check_fields=False)
    @classmethod
    def _positive(cls, v: tuple[float, float, float]) -> tuple[float, float, float]:
        if min(v) <= 0:
            raise ValueError("every extent must be > 0 metres")
        return v


def left_of_home(home: tuple[float, float, float], position: tuple[float, float]) -> float:
    """How far left of the robot at home (facing its yaw) a point lies, metres (negative: to its right)."""
    x, y, yaw = home
    return -math.sin(yaw) * (position[0] - x) + math.cos(yaw) * (position[1] - y)


def _colour_word(colour: Colour) -> str | None:
    """The name of a named colour (what a person calls a body by: "the white bin"), None for an RGBA of no name."""
    return next((name for name, rgba in NAMED_COLOURS.items() if rgba == colour), None)


def _colour(value: object) -> Colour:
    if isinstance(value, str):
        if value not in NAMED_COLOURS:
            raise ValueError(f"unknown colour '{value}'; named colours: {', '.join(sorted(NAMED_COLOURS))}"
                             " (or give [r, g, b, a])")
        return NAMED_COLOURS[value]
    if not isinstance(value, (list, tuple)):
        raise ValueError("a colour is a name or [r, g, b(, a)] with components in 0..1")
    seq = [*value, 1.0] if len(value) == 3 else list(value)
    if len(seq) != 4 or not all(isinstance(c, (int, float)) and 0 <= c <= 1 for c in seq):
        raise ValueError("a colour is a name or [r, g, b(, a)] with components in 0..1")
    r, g, b, a = (float(c) for c in seq)
    return (r, g, b, a)


FixtureKind = Literal["table", "peg", "bin", "surface", "counter", "shelf", "stove", "sink", "refrigerator",
                      "placemat", "board", "area", "wall"]

#: the relations a fixture of each kind accepts for `put`
ACCEPTS: dict[str, tuple[str, ...]] = {
    "table": ("on",), "peg": ("on",), "bin": ("in",), "surface": ("on",), "counter": ("on",),
    "shelf": ("on",), "stove": ("on",), "sink": ("in",), "refrigerator": ("in",), "placemat": ("on",),
    "board": ("on",), "area": ("on",), "wall": (),
}


class Fixture(_Shaped):
    """Something that stays put: a table, a peg, a bin, a stove…"""

    name: str
    kind: FixtureKind
    size: tuple[float, float, float] = Field(description="full extents x, y, z in metres")
    position: tuple[float, float] = Field(description="x, y of the centre (world frame, metres)")
    on: str | None = Field(None, description="the fixture this one stands on (its top is our bottom)")
    colour: Colour = NAMED_COLOURS["wood"]
    wall: float = 0.01  # bins: wall thickness
    room: str | None = None
    #: the direction (rad) the robot faces when it works at this fixture; also the fixture's frame for
    #: `left of`/`right of` (its +y is "left"). The body stays axis-aligned: give `size` in world axes.
    yaw: float = 0.0


    @property
    def accepts(self) -> tuple[str, ...]:
        return ACCEPTS[self.kind]


class MovableObject(_Shaped):
    """Something the robot can pick up; `rank` orders sizes for stacking rules (larger = bigger)."""

    name: str
    shape: Literal["box", "cylinder"]
    size: tuple[float, float, float] = Field(description="box: x, y, z; cylinder: diameter, diameter, height")
    colour: Colour = NAMED_COLOURS["grey"]
    on: str = Field(description="the fixture it starts on or in")
    position: tuple[float, float] | None = Field(None, description="x, y on its fixture (default: the fixture's slot)")
    rank: int = 0
    mass: float = 0.2
    #: what the object holds at the start, ingredient → amount ("8 tbsp", "2 cup", "all" is not valid here)
    contents: dict[str, str] = Field(default_factory=dict)
    #: whether things can be poured into it (sauce pan, bowl); an object with contents can be poured from
    container: bool = False
    #: whether `chop` applies to what it holds (mushrooms, shallots, chives)
    choppable: bool = False
    #: simulated seconds its food must spend in a hot pan to count as cooked (0: it never cooks)
    cook_time: float = 0.0
    #: the kind of thing it is for goals that count kinds ("plate" for plate 1 … plate 6); default:
    #: the name without a trailing number
    category: str | None = None
    #: a flat top that can carry another object (a plate, a saucer, a tray): `put X on` it works
    #: when X's footprint fits on it and nothing rests there yet
    flat_top: bool = False

    @field_validator("contents")
    @classmethod
    def _amounts(cls, v: dict[str, str]) -> dict[str, str]:
        from executive.language import LanguageError, parse_amount
        out = {}
        for ingredient, amount in v.items():
            try:
                text = parse_amount(amount)
            except LanguageError as exc:
                raise ValueError(f"contents.{ingredient}: {exc}") from exc
            if text == "all":
                raise ValueError(f"contents.{ingredient}: give a measured amount, not 'all'")
            out[ingredient] = text
        return out

    @property
    def kind(self) -> str:
        if self.category:
            return self.category
        head, _, tail = self.name.rpartition(" ")
        return head if head and tail.isdigit() else self.name



class Room(_Strict):
    """A named floor area (kitchen, dining room): perception reports which one the robot is in."""

    name: str
    x: tuple[float, float]
    y: tuple[float, float]

    def contains(self, x: float, y: float) -> bool:
        return self.x[0] <= x <= self.x[1] and self.y[0] <= y <= self.y[1]


class Waypoint(_Strict):
    """A point in open floor the base may pass through (and turn on) between stations."""

    name: str
    position: tuple[float, float]


class Robot(_Strict):
    home: tuple[float, float, float] = (0.0, 0.0, 0.0)
    torso: float = 0.2
    #: False when everything is within reach of the home pose (box sorting): pick up/put need no move to
    move_required: bool = True
    #: how far in front of a feature's centre the robot's base centre stands
    standoff: float = 0.62


class Rules(_Strict):
    #: a stacking rule by name (`executive/hw/rules.py`): free, or hanoi — only the top object of a
    #: stack moves, never a larger (rank) on a smaller
    stacking: str = "free"
    #: at most this many objects may rest on one peg/placemat-like fixture (0 = unlimited)
    max_per_fixture: int = 0


class Settings(_Strict):
    """Each of `fixtures` must hold exactly one object of each kind in `each` (table setting)."""

    fixtures: tuple[str, ...]
    each: tuple[str, ...]
    #: kind → where it must lie relative to the anchor (the first kind), e.g. bowl = "on",
    #: cup = "right of"; kinds not listed may lie anywhere on the fixture
    layout: dict[str, Literal["on", "left of", "right of", "behind", "in front of"]] = Field(default_factory=dict)


class Goal(_Strict):
    description: str = ""
    #: object → fixture it must end on/in
    on: dict[str, str] = Field(default_factory=dict)
    #: a recipe judged by the scenario's domain from the record of what happened (the kitchen's
    #: `executive/domains/kitchen/recipes.py`)
    recipe: str | None = None
    settings: Settings | None = None

    def domain_fields(self) -> dict[str, str]:
        """The goal fields a domain judges (set ones only): field → value."""
        return {"recipe": self.recipe} if self.recipe is not None else {}


#: Scenario → its lexicons by subtask set, kept outside the model (a private attribute would take part
#: in the model's equality) and dropped with the scenario
_LEXICONS: dict[int, dict] = {}


def _lexicons(scenario: "Scenario") -> dict:
    cache = _LEXICONS.get(id(scenario))
    if cache is None:
        cache = _LEXICONS[id(scenario)] = {}
        weakref.finalize(scenario, _LEXICONS.pop, id(scenario), None)
    return cache


class Scenario(_Strict):
    name: str
    description: str = ""
    verbs: tuple[str, ...] = ("move to", "pick up", "put", "done")
    robot: Robot = Robot()
    fixtures: tuple[Fixture, ...]
    objects: tuple[MovableObject, ...]
    rules: Rules = Rules()
    goals: dict[str, Goal]
    default_goal: str
    #: feature groups perception exposes (GENERIC_GROUPS, plus those the domain adds, e.g. the
    #: kitchen's `kitchen` and `doors`)
    features: tuple[str, ...] = ("objects", "grippers", "robot")
    rooms: tuple[Room, ...] = ()
    waypoints: tuple[Waypoint, ...] = ()
    #: the domain(s) this world belongs to: a built-in name (`kitchen`) or an importable module that
    #: registers skills/state/features (see docs/architecture.md, "How to add a domain")
    domain: tuple[str, ...] = ()

    @field_validator("domain", mode="before")
    @classmethod
    def _domain(cls, v: object) -> object:
        return (v,) if isinstance(v, str) else v

    @model_validator(mode="after")
    def _verbs_and_groups(self) -> "Scenario":
        for verb in self.verbs:
            if verb not in VERBS and not self.domain:
                raise ValueError(f"verbs: unknown verb '{verb}'; valid verbs: {', '.join(VERBS)}"
                                 " (a domain may add verbs: name it with domain = ...)")
        if "done" not in self.verbs:
            raise ValueError("verbs: the verbs must include 'done' (how an instructor ends a demonstration)")
        for group in self.features:
            if group not in GENERIC_GROUPS and not self.domain:
                raise ValueError(f"features: unknown feature group '{group}'; valid: {', '.join(GENERIC_GROUPS)}"
                                 " (a domain may add groups: name it with domain = ...)")
        return self

    @model_validator(mode="after")
    def _references(self) -> "Scenario":
        fixtures = {f.name for f in self.fixtures}
        objects = [o.name for o in self.objects]
        names = list(fixtures) + objects
        dupes = {n for n in names if names.count(n) > 1}
        if dupes:
            raise ValueError(f"names must be unique; repeated: {', '.join(sorted(dupes))}")
        for i, f in enumerate(self.fixtures):
            if f.on is not None and f.on not in fixtures:
                raise ValueError(f"fixtures[{i}] ({f.name}).on: unknown fixture '{f.on}'; valid: {', '.join(sorted(fixtures))}")
        for i, o in enumerate(self.objects):
            if o.on not in fixtures:
                raise ValueError(f"objects[{i}] ({o.name}).on: unknown fixture '{o.on}'; valid: {', '.join(sorted(fixtures))}")
        if self.default_goal not in self.goals:
            raise ValueError(f"default_goal: '{self.default_goal}' is not one of the goals: {', '.join(self.goals)}")
        for i, o in enumerate(self.objects):
            if o.contents and not o.container:
                raise ValueError(f"objects[{i}] ({o.name}): an object with contents must be a container")
        for gname, goal in self.goals.items():
            if goal.settings is not None:
                for fix in goal.settings.fixtures:
                    if fix not in fixtures:
                        raise ValueError(f"goals.{gname}.settings.fixtures: unknown fixture '{fix}'; valid: {', '.join(sorted(fixtures))}")
                kinds = {o.kind for o in self.objects}
                for kind in goal.settings.each:
                    if kind not in kinds:
                        raise ValueError(f"goals.{gname}.settings.each: no object of kind '{kind}'; kinds: {', '.join(sorted(kinds))}")
                for kind in goal.settings.layout:
                    if kind not in goal.settings.each[1:]:
                        raise ValueError(f"goals.{gname}.settings.layout: '{kind}' is not one of the kinds placed"
                                         f" relative to the anchor {goal.settings.each[0]}: {', '.join(goal.settings.each[1:])}")
            for obj, fix in goal.on.items():
                if obj not in objects:
                    raise ValueError(f"goals.{gname}.on: unknown object '{obj}'; valid: {', '.join(objects)}")
                if fix not in fixtures:
                    raise ValueError(f"goals.{gname}.on.{obj}: unknown fixture '{fix}'; valid: {', '.join(sorted(fixtures))}")
        return self

    # -- queries -------------------------------------------------------------------------------
    def fixture(self, name: str) -> Fixture:
        for f in self.fixtures:
            if f.name == name:
                return f
        raise KeyError(name)

    def object(self, name: str) -> MovableObject:
        for o in self.objects:
            if o.name == name:
                return o
        raise KeyError(name)

    @property
    def ingredients(self) -> list[str]:
        """Every ingredient any container starts with, in file order."""
        out: list[str] = []
        for o in self.objects:
            out += [i for i in o.contents if i not in out]
        return out

    def room_of(self, x: float, y: float) -> str:
        for room in self.rooms:
            if room.contains(x, y):
                return room.name
        return "between rooms" if self.rooms else "here"

    @property
    def object_names(self) -> list[str]:
        return [o.name for o in self.objects]

    @property
    def fixture_names(self) -> list[str]:
        return [f.name for f in self.fixtures]

    def lexicon(self, subtasks: frozenset[str] = frozenset()) -> Lexicon:
        """The scenario's names and verbs (with `subtasks`); one Lexicon per distinct `subtasks`, kept, so
        that its lookup tables are built once rather than on every instruction (the model is frozen)."""
        cache = _lexicons(self)
        lex = cache.get(subtasks)
        if lex is None:
            verbs = tuple(v for v in VERBS if v in self.verbs) + tuple(v for v in self.verbs if v not in VERBS)
            lex = Lexicon(objects=frozenset(self.object_names), fixtures=frozenset(self.fixture_names),
                          verbs=verbs, subtasks=frozenset(subtasks),
                          sizes=frozenset((o.name, o.size[0] * o.size[1] * o.size[2]) for o in self.objects),
                          sides=frozenset((f.name, left_of_home(self.robot.home, f.position)) for f in self.fixtures),
                          insides=frozenset(f.name for f in self.fixtures if "in" in f.accepts),
                          colours=frozenset((b.name, _colour_word(b.colour)) for b in [*self.objects, *self.fixtures]
                                            if _colour_word(b.colour)),
                          rooms=frozenset((r.name, tuple(sorted(f.name for f in self.fixtures if f.room == r.name
                                                                and f.kind != "wall"))) for r in self.rooms))
            if len(cache) < 64:  # subtask sets grow with the library; a few are live at once
                cache[subtasks] = lex
        return lex

    def goal(self, name: str | None = None) -> Goal:
        key = name or self.default_goal
        if key not in self.goals:
            raise ScenarioError(f"unknown goal '{key}' for scenario {self.name}; valid goals: {', '.join(self.goals)}")
        return self.goals[key]

    def initial_placement(self, initial: dict[str, str] | None = None) -> dict[str, str]:
        """Object → fixture after applying an `--initial` override; errors name what was wrong."""
        placement = {o.name: o.on for o in self.objects}
        for obj, fix in (initial or {}).items():
            if obj not in placement:
                close = ", ".join(self.object_names)
                raise ScenarioError(f"initial: unknown object '{obj}'; movable objects in {self.name}: {close}")
            if not isinstance(fix, str) or fix not in self.fixture_names:
                raise ScenarioError(
                    f"initial: '{obj}' cannot start on '{fix}'; fixtures in {self.name}: {', '.join(self.fixture_names)}")
            placement[obj] = fix
        return placement


def scenario_path(name_or_path: str) -> Traversable:
    """A file path given on the command line wins if it exists; otherwise a bare name is a built-in scenario."""
    p = Path(name_or_path)
    if p.suffix and p.exists():
        return p
    candidate = SCENARIO_DIR / f"{name_or_path}.toml"
    if candidate.is_file():
        return candidate
    if p.exists():
        return p
    known = scenario_names()
    raise ScenarioError(f"unknown scenario '{name_or_path}'; known scenarios: {', '.join(known)} (or a path to a .toml file)")


def load_scenario(name_or_path: str) -> Scenario:
    path = scenario_path(name_or_path)
    is_toml = path.name.endswith(".toml")
    try:
        with path.open("rb") as fh:
            data = tomllib.load(fh) if is_toml else json.load(fh)
    except (tomllib.TOMLDecodeError, json.JSONDecodeError) as exc:
        raise ScenarioError(f"{path}: not valid {'TOML' if is_toml else 'JSON'}: {exc}") from exc
    try:
        return Scenario.model_validate(data)
    except ValidationError as exc:
        lines = []
        for err in exc.errors():
            loc = ".".join(str(x) for x in err["loc"]) or "(top level)"
            lines.append(f"{path}: {loc}: {err['msg']}")
        raise ScenarioError("\n".join(lines)) from exc
