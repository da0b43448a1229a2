"""The mushroom risotto of the seed's Figure 6.10, judged from the kitchen's event log.

A recipe is about order, so the goal cannot be read off the final world alone: the log of pours,
stirs and heat changes (`kitchen.py`) is replayed and each direction of the recipe is checked in
turn. Freedom the instructors took is allowed (chopping before or after warming the oil, measuring
ingredients into the bowl first, shallots before or after the second spoon of oil); what breaks
the recipe is reported as the step and the reason, e.g. "step 4: the white wine went in before
the rice".
"""

from __future__ import annotations

from fractions import Fraction

from executive.hw import kitchen

PAN = "sauce pan"
RECIPE_INGREDIENTS = ("olive oil", "mushrooms", "shallots", "rice", "white wine", "chicken broth", "chives",
                      "parmesan cheese")
HALF_CUP = Fraction(8)
COOK_MUSHROOMS = 300.0
WINE_AFTER_RICE = 120.0


def recipe_unmet(world, name: str) -> list[str]:
    if name != "mushroom risotto":
        return [f"unknown recipe {name}"]
    if not kitchen.active(world):
        return ["this world has no kitchen"]
    return _risotto(world)


def _show(world, ingredient: str, qty: Fraction) -> str:
    return kitchen.show(qty, kitchen.unit_of(world, ingredient))


def _risotto(world) -> list[str]:
    log = kitchen.state(world)["log"]
    unmet: list[str] = []
    adds = [e for e in log if e["event"] == "pour" and e["target"] == PAN]
    removes = [e for e in log if e["event"] == "pour" and e["source"] == PAN]
    stirs = [e["t"] for e in log if e["event"] == "stir" and e["container"] == PAN]
    off_heat = [e["t"] for e in log if e["event"] == "heat" and e["container"] == PAN and not e["hot"]]

    def added(what: str, after: float = -1.0, before: float = float("inf")) -> list[dict]:
        return [e for e in adds if e["what"] == what and after < e["t"] < before]

    def stirred_between(a: float, b: float) -> bool:
        return any(a < t < b for t in stirs)

    for e in adds:
        if e["what"] not in RECIPE_INGREDIENTS:
            unmet.append(f"{e['what']} is not in the recipe, but went into the sauce pan")

    # 1. warm 2 tbsp olive oil; 2. chopped mushrooms in, cook 5 min, remove and set aside
    mush_in = added("mushrooms")
    if not mush_in:
        return unmet + ["step 2: the chopped mushrooms never went into the sauce pan"]
    t_mush = mush_in[0]["t"]
    oil = sum((e["qty"] for e in added("olive oil", before=t_mush)), Fraction(0))
    if oil != 2 or not mush_in[0]["hot"]:
        where = "on the lit stove" if mush_in[0]["hot"] else "off the heat"
        unmet.append(f"step 1: the mushrooms went in before 2 tbsp olive oil were warmed in the sauce pan on the"
                     f" stove (it held {_show(world, 'olive oil', oil)} of olive oil, {where})")
    if not mush_in[0]["chopped"]:
        unmet.append("step 2: the mushrooms went into the sauce pan unchopped")
    mush_out = [e for e in removes if e["what"] == "mushrooms" and e["t"] > t_mush]
    first_out = mush_out[0]["t"] if mush_out else float("inf")
    total_mush = sum((e["qty"] for e in mush_in if e["t"] < first_out), Fraction(0))
    if not mush_out or sum((e["qty"] for e in mush_out), Fraction(0)) < total_mush:
        return unmet + ["step 2: the mushrooms were left in the sauce pan: they were never removed and set aside"
                        " after cooking"]
    t_out = mush_out[-1]["t"]
    if mush_out[-1]["cooked"] < COOK_MUSHROOMS:
        unmet.append(f"step 2: the mushrooms cooked only {mush_out[-1]['cooked'] / 60:.1f} min before they were"
                     " removed (5 min needed)")

    # 3. 1 tbsp olive oil and the chopped shallots; 4. rice, stir, after 2 minutes the wine
    rice = added("rice", after=t_out)
    wine = added("white wine")
    if wine and (not rice or wine[0]["t"] < rice[0]["t"]):
        return unmet + ["step 4: the white wine went in before the rice"]
    if not rice:
        return unmet + ["step 4: the rice never went into the sauce pan after the mushrooms were set aside"]
    t_rice = rice[0]["t"]
    oil2 = sum((e["qty"] for e in added("olive oil", after=t_out, before=t_rice)), Fraction(0))
    if oil2 != 1:
        unmet.append(f"step 3: {_show(world, 'olive oil', oil2)} of olive oil went in after the mushrooms were set"
                     " aside and before the rice, not 1 tbsp")
    shallots = added("shallots", after=t_out, before=t_rice)
    if not shallots:
        unmet.append("step 3: the shallots did not go in between setting the mushrooms aside and adding the rice")
    elif not shallots[0]["chopped"]:
        unmet.append("step 3: the shallots went in unchopped")
    rice_qty = sum((e["qty"] for e in rice), Fraction(0))
    if rice_qty != 32:
        unmet.append(f"step 4: {_show(world, 'rice', rice_qty)} of rice went in, not 2 cup")
    if not wine:
        return unmet + ["step 4: the white wine never went in"]
    t_wine = wine[0]["t"]
    if not stirred_between(t_rice, t_wine):
        unmet.append("step 4: the rice was not stirred before the wine went in")
    if t_wine - rice[-1]["t"] < WINE_AFTER_RICE:
        unmet.append(f"step 4: the wine went in {(t_wine - rice[-1]['t']) / 60:.1f} min after the rice, not"
                     " after 2 minutes")
    wine_qty = sum((e["qty"] for e in wine), Fraction(0))
    if wine_qty != 16:
        unmet.append(f"step 4: {_show(world, 'white wine', wine_qty)} of white wine went in, not 1 cup")

    # 5. broth 1/2 cup at a time until 2 cups, stirring between additions
    broth = added("chicken broth", after=t_wine)
    early = added("chicken broth", before=t_wine)
    if early:
        unmet.append("step 5: chicken broth went in before the wine")
    for e in broth:
        if e["qty"] != HALF_CUP:
            unmet.append(f"step 5: chicken broth must go in 1/2 cup at a time, but {_show(world, 'chicken broth', e['qty'])}"
                         " went in at once")
            break
    total = sum((e["qty"] for e in broth), Fraction(0))
    if total != 32:
        unmet.append(f"step 5: {_show(world, 'chicken broth', total)} of chicken broth went in, not 2 cup")
    pours_into_pan = sorted(e["t"] for e in adds)
    for e in broth:
        nxt = [t for t in pours_into_pan if t > e["t"]]
        if not stirred_between(e["t"], nxt[0] if nxt else float("inf")):
            unmet.append("step 5: the rice was not stirred after every addition of chicken broth")
            break
    if not broth:
        return unmet
    t_broth = broth[-1]["t"]

    # 6. off the heat; mushrooms, chives, parmesan; stir
    offs = [t for t in off_heat if t > t_broth]
    if not offs:
        return unmet + ["step 6: the sauce pan was never taken off the heat after the broth"]
    t_off = offs[0]
    finals = {what: added(what, after=t_off) for what in ("mushrooms", "chives", "parmesan cheese")}
    for what, events in finals.items():
        if not events:
            unmet.append(f"step 6: the {what} did not go in after the pan came off the heat")
        elif any(e["hot"] for e in events):
            unmet.append(f"step 6: the {what} went in while the pan was back on the heat")
    back = sum((e["qty"] for e in finals["mushrooms"]), Fraction(0))
    if finals["mushrooms"] and back < total_mush:
        unmet.append(f"step 6: only {_show(world, 'mushrooms', back)} of the mushrooms set aside went back in")
    if finals["chives"] and not finals["chives"][0]["chopped"]:
        unmet.append("step 6: the chives went in unchopped")
    parm = sum((e["qty"] for e in finals["parmesan cheese"]), Fraction(0))
    if finals["parmesan cheese"] and parm != HALF_CUP:
        unmet.append(f"step 6: {_show(world, 'parmesan cheese', parm)} of parmesan cheese went in, not 1/2 cup")
    last = max((e["t"] for events in finals.values() for e in events), default=None)
    if last is not None and not any(t > last for t in stirs):
        unmet.append("step 6: the risotto was not stirred after the mushrooms, chives and parmesan went in")
    return unmet
