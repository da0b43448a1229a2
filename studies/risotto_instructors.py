"""Twelve (or more) scripted risotto instructors: one recipe, many allowed orders (seed 6.3.2).

Figure 6.11 shows what the seed's 31 instructors did: most took the recipe's own path (warm the
oil first: 22 of 31 began with `move to olive oil`), the rest began with the mushrooms or the
knife, and the paths diverged as the recipe went on. The generator reproduces that shape: a
popular path repeated by several instructors, and the others varying one or two choices the
recipe leaves free (chop before warming the oil, chop the shallots while the mushrooms cook,
stove on before or after the oil, oil before or after the shallots, the order of the final
ingredients, measure the garnish into the bowl first). Every script reaches the recipe's goal
(`World.goal_reached()`); the building blocks are those of `risotto.py`.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field

from studies import risotto as R

FINALS = ("mushrooms", "chives", "parmesan cheese")


@dataclass(frozen=True)
class Style:
    """The free choices one instructor makes; the defaults are the recipe's own order."""

    start: str = "oil"  # oil | chop mushrooms | chop all | measure
    stove_after_oil: bool = False  # pour the oil, then turn the stove on
    shallots_while_cooking: bool = False  # chop the shallots during the mushrooms' 5 minutes
    oil_after_shallots: bool = False  # step 3 the other way round
    finals: tuple[str, ...] = FINALS  # order of mushrooms / chives / parmesan at the end
    extra: tuple[str, ...] = field(default_factory=tuple)  # harmless repeated instructions at the start


def warm_oil(style: Style) -> list[str]:
    if not style.stove_after_oil:
        return R.warm_oil()
    return R.fetch("olive oil") + ["move to sauce pan", "pour olive oil into sauce pan 2 tbsp", "turn on stove",
                                   "move to table", "put olive oil on table"]


def chop(obj: str) -> list[str]:
    """Figure 6.12's order: the food onto the board (fetch and put), then the knife (fetch, chop),
    the knife back on the table; the food stays on the board."""
    return (R.fetch(obj) + ["move to cutting board", f"put {obj} on cutting board"] + R.fetch("knife")
            + ["move to cutting board", f"chop {obj}", "put knife on table"])


def chopped_aside(obj: str) -> list[str]:
    """Chop `obj` and take its cup off the board, so the board is free for the next one."""
    return chop(obj) + [f"pick up {obj}", f"put {obj} on table"]


def add_from_table(obj: str) -> list[str]:
    """A chopped ingredient waiting on the table goes into the pan."""
    return [f"move to {obj}"] + R.add_chopped(obj)


def finals(style: Style, measured: bool) -> list[str]:
    out = ["move to sauce pan", "turn off stove"]
    for what in (("mushrooms",) if measured else style.finals):
        if what == "mushrooms":
            out += ["move to bowl", "pick up bowl", "move to sauce pan", "pour bowl into sauce pan all",
                    "move to table", "put bowl on table"]
        elif what == "chives":
            out += chop("chives") + R.add_chopped("chives")
        else:
            out += R.fetch_pour("parmesan cheese", "sauce pan", "1/2 cup")
    return out + ["move to sauce pan", "pick up spoon", "stir sauce pan", "put spoon on stove"]


def script(style: Style) -> list[str]:
    """The whole demonstration for one style (about 100-120 instructions)."""
    out = list(style.extra)
    measured = style.start == "measure"
    if measured:
        out += chop("chives") + ["pick up chives", "move to bowl", "pour chives into bowl all", "move to table",
                                   "put chives on table"]
        out += R.fetch_pour("parmesan cheese", "bowl", "1/2 cup")
    early = {"chop mushrooms": ("mushrooms",), "chop all": ("mushrooms", "shallots")}.get(style.start, ())
    for obj in early:
        out += chopped_aside(obj)
    out += warm_oil(style)
    out += add_from_table("mushrooms") if "mushrooms" in early else chop("mushrooms") + R.add_chopped("mushrooms")
    shallots_ready = "shallots" in early
    if style.shallots_while_cooking and not shallots_ready:
        out += chopped_aside("shallots")
        shallots_ready = True
    out += ["wait 5 min"] + R.set_aside_mushrooms()
    oil = R.fetch_pour("olive oil", "sauce pan", "1 tbsp")
    shallots = add_from_table("shallots") if shallots_ready else chop("shallots") + R.add_chopped("shallots")
    out += (shallots + oil) if style.oil_after_shallots else (oil + shallots)
    out += R.rice_and_wine() + R.broth()
    return out + finals(style, measured)


#: The instructors, in the order they taught. The recipe's own path is the popular one (as in
#: Figure 6.11's highlighted path); the others each vary one or two free choices.
STYLES: dict[str, Style] = {
    "p01": Style(),
    "p02": Style(),
    "p03": Style(shallots_while_cooking=True),
    "p04": Style(),
    "p05": Style(start="chop mushrooms"),
    "p06": Style(stove_after_oil=True),
    "p07": Style(),
    "p08": Style(oil_after_shallots=True),
    "p09": Style(start="chop all"),
    "p10": Style(finals=("mushrooms", "parmesan cheese", "chives")),
    "p11": Style(start="measure"),
    "p12": Style(shallots_while_cooking=True, finals=("chives", "mushrooms", "parmesan cheese")),
}


def instructors(n: int | None = None) -> list[tuple[str, list[str]]]:
    """(instructor, instructions) for the first n instructors (all by default)."""
    names = list(STYLES)[: n or len(STYLES)]
    return [(name, script(STYLES[name])) for name in names]


def script_lines(n: int | None = None) -> list[str]:
    """JSON Lines for `executive demonstrate risotto --script`."""
    return [json.dumps({"task": "risotto", "instructor": who, "instructions": steps})
            for who, steps in instructors(n)]


def record(library_dir: str, names: list[str] | None = None, *, task: str = "risotto") -> list[dict]:
    """Teach the named instructors' demonstrations in fresh risotto worlds into the library at
    `library_dir`, exactly as `executive demonstrate risotto --script` records them.
    Returns one summary per demonstration (instructor, instructions, goal reached, seconds)."""
    import time

    from executive.hw.world import World
    from executive.memory import Library
    from executive.scenario import load_scenario
    from executive.session.teaching import TeachingSession

    scenario = load_scenario("risotto")
    out = []
    with Library(library_dir) as library:
        for name in names or list(STYLES):
            t0 = time.time()
            with World(scenario) as world:
                session = TeachingSession(world, library, task=task, instructor=name, scenario=scenario.name)
                session.start()
                results = [session.command(text) for text in script(STYLES[name])]
                summary = session.finish()
            out.append({"instructor": name, "instructions": len(results),
                        "bad": sum(r.status != "success" for r in results),
                        "goal_reached": summary["goal_reached"], "seconds": time.time() - t0})
    return out
