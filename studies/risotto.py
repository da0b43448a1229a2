"""Risotto demonstrations as instruction scripts (seed section 6.3): the recipe's order, allowed
variations, and the three ways of breaking it that the acceptance tests name.

Each script is what an instructor would send, about 80 instructions, built from the seed's own
sub-skills (Figure 6.12): fetch (move to, pick up), fetch and pour, fetch and put, chop.
"""

from __future__ import annotations

import json


def fetch(obj: str) -> list[str]:
    return [f"move to {obj}", f"pick up {obj}"]


def fetch_pour(src: str, dst: str, amount: str, *, back: str | None = "table") -> list[str]:
    """Fetch `src`, pour it into `dst`, take it `back` to the table (None: keep holding it)."""
    out = fetch(src) + [f"move to {dst}", f"pour {src} into {dst} {amount}"]
    if back == "table":
        out += ["move to table", f"put {src} on table"]
    elif back:
        out += [f"put {src} on {back}"]
    return out


def chop(obj: str) -> list[str]:
    """Knife and `obj` to the cutting board, chop, knife back on the table (obj stays on the board)."""
    return (fetch("knife") + fetch(obj) + ["move to cutting board", f"put {obj} on cutting board",
                                           f"chop {obj}", "put knife on table"])


def add_chopped(obj: str) -> list[str]:
    """The chopped food from the board into the pan; the empty cup goes back to the table."""
    return [f"pick up {obj}", "move to sauce pan", f"pour {obj} into sauce pan all", "move to table",
            f"put {obj} on table"]


def stir() -> list[str]:
    return ["stir sauce pan"]


def warm_oil() -> list[str]:
    return ["move to sauce pan", "turn on stove"] + fetch_pour("olive oil", "sauce pan", "2 tbsp")


def set_aside_mushrooms() -> list[str]:
    return ["move to sauce pan", "pick up sauce pan", "move to bowl", "pour sauce pan into bowl all",
            "move to stove", "put sauce pan on stove"]


def rice_and_wine(wait: str = "2 min", *, wine: bool = True) -> list[str]:
    out = fetch_pour("rice", "sauce pan", "2 cup") + fetch("spoon") + ["move to sauce pan"] + stir() + [f"wait {wait}"]
    out += ["put spoon on stove"]
    return out + (fetch_pour("white wine", "sauce pan", "1 cup") if wine else [])


def broth(step: str = "1/2 cup", times: int = 4) -> list[str]:
    out = fetch("spoon") + fetch("chicken broth") + ["move to sauce pan"]
    for _ in range(times):
        out += [f"pour chicken broth into sauce pan {step}", "stir sauce pan"]
    return out + ["put spoon on stove", "move to table", "put chicken broth on table"]


def finish(measured_in_bowl: bool = False, pour_bowl: bool = True) -> list[str]:
    """Off the heat; mushrooms (and, when measured there first, chives and parmesan) back in; stir."""
    out = ["move to sauce pan", "turn off stove"]
    if pour_bowl:
        out += ["move to bowl", "pick up bowl", "move to sauce pan", "pour bowl into sauce pan all",
                "move to table", "put bowl on table"]
    if not measured_in_bowl:
        out += chop("chives") + add_chopped("chives")
        out += fetch_pour("parmesan cheese", "sauce pan", "1/2 cup")
    out += ["move to sauce pan", "pick up spoon", "stir sauce pan", "put spoon on stove"]
    return out


def figure_6_10(*, broth_step: str = "1/2 cup", broth_times: int = 4, wine_first: bool = False,
                set_aside: bool = True) -> list[str]:
    """The recipe's own order: warm the oil, then chop and cook the mushrooms, and so on.
    The keywords break it in the ways the acceptance tests name."""
    out = warm_oil() + chop("mushrooms") + add_chopped("mushrooms") + ["wait 5 min"]
    if set_aside:
        out += set_aside_mushrooms()
    out += fetch_pour("olive oil", "sauce pan", "1 tbsp") + chop("shallots") + add_chopped("shallots")
    if wine_first:
        out += fetch_pour("white wine", "sauce pan", "1 cup") + rice_and_wine(wine=False)
    else:
        out += rice_and_wine()
    return out + broth(broth_step, broth_times) + finish(pour_bowl=set_aside)


def chop_first() -> list[str]:
    """Chop the mushrooms and shallots before the stove is even on (allowed)."""
    return (chop("mushrooms") + ["pick up mushrooms", "put mushrooms on table"] + chop("shallots") + warm_oil()
            + ["move to mushrooms"] + add_chopped("mushrooms") + ["wait 5 min"] + set_aside_mushrooms()
            + fetch_pour("olive oil", "sauce pan", "1 tbsp") + ["move to shallots"]
            + add_chopped("shallots") + rice_and_wine() + broth() + finish())


def measure_first() -> list[str]:
    """Chives and parmesan measured into the bowl first; everything goes in together at the end."""
    prep = chop("chives") + ["pick up chives", "move to bowl", "pour chives into bowl all", "move to table",
                             "put chives on table"]
    prep += fetch_pour("parmesan cheese", "bowl", "1/2 cup")
    return (prep + warm_oil() + chop("mushrooms") + add_chopped("mushrooms") + ["wait 5 min"]
            + set_aside_mushrooms() + fetch_pour("olive oil", "sauce pan", "1 tbsp")
            + chop("shallots") + add_chopped("shallots") + rice_and_wine() + broth() + finish(measured_in_bowl=True))


def wine_before_rice() -> list[str]:
    return figure_6_10(wine_first=True)


def broth_all_at_once() -> list[str]:
    return figure_6_10(broth_step="2 cup", broth_times=1)


def mushrooms_left_in_pan() -> list[str]:
    return figure_6_10(set_aside=False)


SCRIPTS = {
    "figure 6.10": figure_6_10, "chop first": chop_first, "measure first": measure_first,
    "wine before rice": wine_before_rice, "broth all at once": broth_all_at_once,
    "mushrooms left in pan": mushrooms_left_in_pan,
}
ALLOWED = ("figure 6.10", "chop first", "measure first")
BROKEN = ("wine before rice", "broth all at once", "mushrooms left in pan")


def script_line(name: str, instructor: str | None = None) -> str:
    """One JSON Lines demonstration for `executive demonstrate risotto --script`."""
    return json.dumps({"task": "risotto", "instructor": instructor or name.replace(" ", "_"),
                       "instructions": SCRIPTS[name]()})
