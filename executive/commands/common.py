"""Helpers every command shares: opening the library and the scenario with input errors, JSON output.

Imports of the library, the scenario and the world are inside the functions: a command module that
uses these helpers still registers its options without loading them (see executive/cli.py).
"""

from __future__ import annotations

import contextlib
import json
import sys
from typing import Any, Iterator

from typing import TYPE_CHECKING

from executive.errors import InputError

if TYPE_CHECKING:
    from executive.memory import Library
    from executive.scenario import Scenario


def open_library(args) -> Library:
    """The library `--library` (or EXECUTIVE_LIBRARY, or the default) names; a directory that cannot be
    made or opened (a parent that is a file, a read-only or missing mount) is the user's input error
    (exit 2, naming the directory and why), not an internal error."""
    from executive.memory import Library, default_directory
    directory = args.library or default_directory()
    try:
        return Library(directory)
    except ValueError as exc:
        raise InputError(str(exc)) from exc
    except OSError as exc:
        why = exc.strerror or str(exc)
        raise InputError(f"cannot open the library directory {str(directory)!r}: {why}"
                         f"{f' ({exc.filename})' if exc.filename and str(exc.filename) != str(directory) else ''};"
                         " pass --library DIR (or set EXECUTIVE_LIBRARY) to a directory you can write;"
                         " it is created if missing") from exc


@contextlib.contextmanager
def library_open(args, *input_errors: type[Exception], prefix: str = "") -> Iterator[Library]:
    """The library for one command's reads and writes, closed on the way out. The exceptions listed are
    the user's mistakes (an unknown id, nothing to learn): they leave as InputError (exit 2) with
    `prefix` before their text; anything else stays an internal error."""
    library = open_library(args)
    try:
        yield library
    except input_errors as exc:
        raise InputError(f"{prefix}{exc}") from exc
    finally:
        library.close()


def scenario_arg(name: str) -> Scenario:
    from executive.scenario import ScenarioError, load_scenario
    try:
        return load_scenario(name)
    except ScenarioError as exc:
        meant = meant_scenario(name)
        text, head = str(exc), f"unknown scenario {name!r}"
        if meant is not None and meant != name and text.startswith(head):
            text = f"{head} (did you mean {meant!r}?){text[len(head):]}"
        raise InputError(text) from exc


def meant_scenario(text: str) -> str | None:
    """The scenario name a lone word like `hanoii`, `Hanoi` or `box-sorting` was meant to be, if any."""
    import difflib
    word = text.strip()
    if not word or any(c.isspace() for c in word) or "/" in word or word.endswith(".toml"):
        return None
    names = known_scenarios()
    squashed = word.lower().replace("-", "_")
    if squashed in names:
        return squashed
    close = difflib.get_close_matches(squashed, names, n=1, cutoff=0.75)
    return close[0] if close else None


def parse_initial(text: str | None) -> dict[str, str] | None:
    if text is None:
        return None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputError(f"--initial is not valid JSON ({exc.msg}); give an object like "
                         '{"blue disk": "middle peg"}') from exc
    if not isinstance(data, dict) or not all(isinstance(k, str) and isinstance(v, str) for k, v in data.items()):
        raise InputError('--initial must be a JSON object from object name to fixture name, e.g. {"blue disk": "middle peg"}')
    return data


def canonical_initial(initial: dict[str, str] | None, objects, fixtures) -> dict[str, str] | None:
    """`--initial` with its names spelled as the scenario spells them: names are case-insensitive in the
    language (`pick up the Blue Disk` works), so `{"Blue Disk": "Middle Peg"}` means the blue disk on the
    middle peg. A name that matches nothing is kept as given, for the world's own refusal to name."""
    if not initial:
        return initial
    def fold(name: str) -> str:
        return " ".join(name.split()).casefold()
    obj = {fold(n): n for n in objects}
    fix = {fold(n): n for n in fixtures}
    return {obj.get(fold(k), k): fix.get(fold(v), v) for k, v in initial.items()}


def known_scenarios() -> list[str]:
    """The scenario names `SCENARIO` accepts (besides a path to a scenario file).

    The same folder as executive.scenario.SCENARIO_DIR (a test keeps them equal), listed without
    importing that module and pydantic: `teach --help` must start quickly too."""
    import os
    from importlib import resources
    from pathlib import Path
    env = os.environ.get("EXECUTIVE_SCENARIOS")
    folder = Path(env) if env else resources.files("executive") / "scenarios"
    return sorted(x.name[:-len(".toml")] for x in folder.iterdir() if x.name.endswith(".toml"))


def scenario_help(what: str = "the world") -> str:
    """The help text of a SCENARIO argument, listing the known scenarios when help is being printed
    (listing them loads the scenario module, which a client that only runs need not pay for)."""
    if not {"-h", "--help"} & set(sys.argv[1:]):
        return f"{what}: a scenario name or the path to a scenario .toml file"
    return f"{what}: a scenario name ({', '.join(known_scenarios())}) or the path to a scenario .toml file"


def emit(obj: Any) -> None:
    sys.stdout.write(json.dumps(obj, sort_keys=False) + "\n")
    sys.stdout.flush()


def add_world_options(p, *, window_flag: str = "--gui") -> None:
    p.add_argument("--goal", help="which of the scenario's goals (e.g. box_sorting: 'sheet 2'; default: the scenario's)")
    # `run` spells it --window: there --gui serves the teaching page (PROTOCOL.md)
    p.add_argument(window_flag, dest="gui", action="store_true", help="open a PyBullet window (needs a display)")
    p.add_argument("--grasp-failure", type=float, default=0.0, metavar="P",
                   help="seeded probability that a grasp slips (reliability tests; default 0)")
    p.add_argument("--misdetection", type=float, default=0.0, metavar="P",
                   help="seeded probability that perception misplaces an object (default 0)")


def noise_from(args):
    from executive.hw.world import Noise
    for name in ("grasp_failure", "misdetection"):
        value = getattr(args, name, 0.0)
        if not 0.0 <= value <= 1.0:
            raise InputError(f"--{name.replace('_', '-')} must be a probability in 0..1, got {value}")
    return Noise(grasp_failure=args.grasp_failure, misdetection=args.misdetection)


def make_world(scenario: Scenario, args, *, initial=None, goal=None, seed=None):
    """A fresh world; scenario-level input errors (unknown object, fixture or goal) become InputError."""
    from executive.hw.world import World
    from executive.scenario import ScenarioError
    initial = canonical_initial(initial, scenario.object_names, scenario.fixture_names)
    try:
        return World(scenario, initial=initial, goal=goal if goal is not None else getattr(args, "goal", None),
                     seed=args.seed if seed is None else seed, noise=noise_from(args),
                     gui=getattr(args, "gui", False))
    except ScenarioError as exc:
        raise InputError(str(exc)) from exc
