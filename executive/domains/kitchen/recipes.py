"""Recipes the kitchen judges (`recipe = "mushroom risotto"` in a goal), from the event log, in order.

A recipe is about order, so the goal cannot be read off the final world alone: the log of pours,
stirs and heat changes (`state.py`) is replayed and each direction of the recipe is checked in
turn. Each recipe is a judge registered in `RECIPES` under the name a scenario's goal uses; the
pot is the kitchen's pan (the empty container that starts on a stove), not a name in code.

The mushroom risotto is the seed's Figure 6.10. Freedom the instructors took is allowed (chopping
before or after warming the oil, measuring ingredients into the bowl first, shallots before or
after the second spoon of oil); what breaks the recipe is reported as the step and the reason,
e.g. "step 4: the white wine went in before the rice".
"""

from __future__ import annotations

from collections.abc import Callable
from fractions import Fraction

from executive.domains.kitchen.state import Heat, Pour, Stir, active, show, state, unit_of
from executive.hw.world import World
from executive.scenario import Goal

Judge = Callable[[World], list[str]]
RECIPES: dict[str, Judge] = {}


def recipe(name: str) -> Callable[[Judge], Judge]:
    def register(judge: Judge) -> Judge:
        RECIPES[name] = judge
        return judge

    return register


def recipe_unmet(world: World, goal: Goal) -> list[str]:
    """The goal's recipe judged on `world` (the kitchen domain's judge of the goal field `recipe`)."""
    name = goal.recipe
    if name is None:
        return []
    if name not in RECIPES:
        return [f"unknown recipe {name}; recipes: {', '.join(RECIPES)}"]
    if not active(world) or state(world).pan is None:
        return ["this world has no kitchen with a pan to cook in"]
    return RECIPES[name](world)


RISOTTO_INGREDIENTS = ("olive oil", "mushrooms", "shallots", "rice", "white wine", "chicken broth", "chives",
                       "parmesan cheese")
HALF_CUP = Fraction(8)
COOK_MUSHROOMS = 300.0
WINE_AFTER_RICE = 120.0


@recipe("mushroom risotto")
def risotto(world: World) -> list[str]:
    k = state(world)
    pan = k.pan

    def _show(ingredient: str, qty: Fraction) -> str:
        return show(qty, unit_of(world, ingredient))

    unmet: list[str] = []
    adds = [e for e in k.log if isinstance(e, Pour) and e.target == pan]
    removes = [e for e in k.log if isinstance(e, Pour) and e.source == pan]
    stirs = [e.t for e in k.log if isinstance(e, Stir) and e.container == pan]
    off_heat = [e.t for e in k.log if isinstance(e, Heat) and e.container == pan and not e.hot]

    def added(what: str, after: float = -1.0, before: float = float("inf")) -> list[Pour]:
        return [e for e in adds if e.what == what and after < e.t < before]

    def stirred_between(a: float, b: float) -> bool:
        return any(a < t < b for t in stirs)

    def total(events: list[Pour]) -> Fraction:
        return sum((e.qty for e in events), Fraction(0))

    for e in adds:
        if e.what not in RISOTTO_INGREDIENTS:
            unmet.append(f"{e.what} is not in the recipe, but went into the {pan}")

    # 1. warm 2 tbsp olive oil; 2. chopped mushrooms in, cook 5 min, remove and set aside
    mush_in = added("mushrooms")
    if not mush_in:
        return unmet + [f"step 2: the chopped mushrooms never went into the {pan}"]
    t_mush = mush_in[0].t
    oil = total(added("olive oil", before=t_mush))
    if oil != 2 or not mush_in[0].hot:
        where = "on the lit stove" if mush_in[0].hot else "off the heat"
        unmet.append(f"step 1: the mushrooms went in before 2 tbsp olive oil were warmed in the {pan} on the"
                     f" stove (it held {_show('olive oil', oil)} of olive oil, {where})")
    if not mush_in[0].chopped:
        unmet.append(f"step 2: the mushrooms went into the {pan} unchopped")
    mush_out = [e for e in removes if e.what == "mushrooms" and e.t > t_mush]
    first_out = mush_out[0].t if mush_out else float("inf")
    total_mush = total([e for e in mush_in if e.t < first_out])
    if not mush_out or total(mush_out) < total_mush:
        return unmet + [f"step 2: the mushrooms were left in the {pan}: they were never removed and set aside"
                        " after cooking"]
    t_out = mush_out[-1].t
    if mush_out[-1].cooked < COOK_MUSHROOMS:
        unmet.append(f"step 2: the mushrooms cooked only {mush_out[-1].cooked / 60:.1f} min before they were"
                     " removed (5 min needed)")

    # 3. 1 tbsp olive oil and the chopped shallots; 4. rice, stir, after 2 minutes the wine
    rice = added("rice", after=t_out)
    wine = added("white wine")
    if wine and (not rice or wine[0].t < rice[0].t):
        return unmet + ["step 4: the white wine went in before the rice"]
    if not rice:
        return unmet + [f"step 4: the rice never went into the {pan} after the mushrooms were set aside"]
    t_rice = rice[0].t
    oil2 = total(added("olive oil", after=t_out, before=t_rice))
    if oil2 != 1:
        unmet.append(f"step 3: {_show('olive oil', oil2)} of olive oil went in after the mushrooms were set"
                     " aside and before the rice, not 1 tbsp")
    shallots = added("shallots", after=t_out, before=t_rice)
    if not shallots:
        unmet.append("step 3: the shallots did not go in between setting the mushrooms aside and adding the rice")
    elif not shallots[0].chopped:
        unmet.append("step 3: the shallots went in unchopped")
    rice_qty = total(rice)
    if rice_qty != 32:
        unmet.append(f"step 4: {_show('rice', rice_qty)} of rice went in, not 2 cup")
    if not wine:
        return unmet + ["step 4: the white wine never went in"]
    t_wine = wine[0].t
    if not stirred_between(t_rice, t_wine):
        unmet.append("step 4: the rice was not stirred before the wine went in")
    if t_wine - rice[-1].t < WINE_AFTER_RICE:
        unmet.append(f"step 4: the wine went in {(t_wine - rice[-1].t) / 60:.1f} min after the rice, not"
                     " after 2 minutes")
    wine_qty = total(wine)
    if wine_qty != 16:
        unmet.append(f"step 4: {_show('white wine', wine_qty)} of white wine went in, not 1 cup")

    # 5. broth 1/2 cup at a time until 2 cups, stirring between additions
    broth = added("chicken broth", after=t_wine)
    if added("chicken broth", before=t_wine):
        unmet.append("step 5: chicken broth went in before the wine")
    for e in broth:
        if e.qty != HALF_CUP:
            unmet.append(f"step 5: chicken broth must go in 1/2 cup at a time, but {_show('chicken broth', e.qty)}"
                         " went in at once")
            break
    broth_qty = total(broth)
    if broth_qty != 32:
        unmet.append(f"step 5: {_show('chicken broth', broth_qty)} of chicken broth went in, not 2 cup")
    pours_into_pan = sorted(e.t for e in adds)
    for e in broth:
        nxt = [t for t in pours_into_pan if t > e.t]
        if not stirred_between(e.t, nxt[0] if nxt else float("inf")):
            unmet.append("step 5: the rice was not stirred after every addition of chicken broth")
            break
    if not broth:
        return unmet
    t_broth = broth[-1].t

    # 6. off the heat; mushrooms, chives, parmesan; stir
    offs = [t for t in off_heat if t > t_broth]
    if not offs:
        return unmet + [f"step 6: the {pan} was never taken off the heat after the broth"]
    t_off = offs[0]
    finals = {what: added(what, after=t_off) for what in ("mushrooms", "chives", "parmesan cheese")}
    for what, events in finals.items():
        if not events:
            unmet.append(f"step 6: the {what} did not go in after the pan came off the heat")
        elif any(e.hot for e in events):
            unmet.append(f"step 6: the {what} went in while the pan was back on the heat")
    back = total(finals["mushrooms"])
    if finals["mushrooms"] and back < total_mush:
        unmet.append(f"step 6: only {_show('mushrooms', back)} of the mushrooms set aside went back in")
    if finals["chives"] and not finals["chives"][0].chopped:
        unmet.append("step 6: the chives went in unchopped")
    parm = total(finals["parmesan cheese"])
    if finals["parmesan cheese"] and parm != HALF_CUP:
        unmet.append(f"step 6: {_show('parmesan cheese', parm)} of parmesan cheese went in, not 1/2 cup")
    last = max((e.t for events in finals.values() for e in events), default=None)
    if last is not None and not any(t > last for t in stirs):
        unmet.append("step 6: the risotto was not stirred after the mushrooms, chives and parmesan went in")
    return unmet
