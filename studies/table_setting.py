"""Table-setting demonstrations as instruction scripts (seed section 6.4): the two styles the seed saw.

"Three instructors placed all tableware of the same type first, while the remainder fully set each
table setting before moving to the next one." Both carry two things at a time (one per gripper)
from the kitchen counter to the dining room; they also lay the places out differently (the
relative layout is the instructor's choice), which perception reports as `<item> layout`.
"""

from __future__ import annotations

import json

PLACEMATS = tuple(range(1, 7))

#: where each item goes relative to the place's plate (or to another item), per style
BY_KIND_LAYOUT = {"bowl": ("left of", "plate"), "cup": ("right of", "plate"),
                  "silverware roll": ("left of", "bowl")}
BY_PLACE_LAYOUT = {"bowl": ("right of", "plate"), "cup": ("left of", "plate"),
                   "silverware roll": ("right of", "bowl")}


def put(kind: str, i: int, layout: dict) -> str:
    if kind == "plate":
        return f"put plate {i} on placemat {i}"
    rel, ref = layout[kind]
    return f"put {kind} {i} {rel} {ref} {i}"


def carry(items: list[tuple[str, int]], layout: dict, *, move_once: bool = False) -> list[str]:
    """Fetch up to two items (one per gripper), then put each at its place.

    `move_once`: no second `move to placemat i` when both go to the same place (that move changes
    nothing, so a policy over the state could not tell it from the put that follows it).
    """
    out = []
    for kind, i in items:
        out += [f"move to {kind} {i}", f"pick up {kind} {i}"]
    at = None
    for kind, i in items:
        if not (move_once and at == i):
            out.append(f"move to placemat {i}")
        at = i
        out.append(put(kind, i, layout))
    return out


def all_of_a_kind_first() -> list[str]:
    """Every plate, then every bowl, every cup, every silverware roll; two at a time."""
    out = []
    for kind in ("plate", "bowl", "cup", "silverware roll"):
        for a in range(1, 7, 2):
            out += carry([(kind, a), (kind, a + 1)], BY_KIND_LAYOUT)
    return out


def place_by_place(look_in_fridge: bool = True) -> list[str]:
    """Each place fully set before the next: plate and bowl, then cup and silverware roll.

    `look_in_fridge`: the seed's superfluous open and close first, and a second move to the same
    placemat. Both leave the world as it was, so a policy over the state alone cannot learn them;
    False gives the script a per-instructor policy can reproduce.
    """
    out = ["move to refrigerator", "open refrigerator", "close refrigerator"] if look_in_fridge else []
    for i in PLACEMATS:
        out += carry([("plate", i), ("bowl", i)], BY_PLACE_LAYOUT, move_once=not look_in_fridge)
        out += carry([("cup", i), ("silverware roll", i)], BY_PLACE_LAYOUT, move_once=not look_in_fridge)
    return out


def expected_layout(style: str) -> dict[str, str]:
    """The `<item> layout` features the style should leave."""
    layout = BY_KIND_LAYOUT if style == "all of a kind first" else BY_PLACE_LAYOUT
    side = {"bowl": layout["bowl"][0], "cup": layout["cup"][0], "silverware roll": layout["bowl"][0]}
    return {f"{kind} {i} layout": f"{side[kind]} plate {i}" for kind in side for i in PLACEMATS}


SCRIPTS = {"all of a kind first": all_of_a_kind_first, "place by place": place_by_place}
#: the styles as a per-instructor policy can learn them (no state-preserving detour, see place_by_place)
MARKOV_SCRIPTS = {"all of a kind first": all_of_a_kind_first, "place by place": lambda: place_by_place(False)}
LAYOUTS = {"all of a kind first": BY_KIND_LAYOUT, "place by place": BY_PLACE_LAYOUT}
KINDS = ("plate", "bowl", "cup", "silverware roll")


def item_order(style: str) -> list[tuple[str, int]]:
    """The order in which the style sets the 24 items (the same whatever the robot carries per trip)."""
    if style == "all of a kind first":
        return [(kind, i) for kind in KINDS for i in PLACEMATS]
    return [(kind, i) for i in PLACEMATS for kind in KINDS]


def one_at_a_time(style: str) -> list[str]:
    """The style's order and layout, one item per trip: how the seed's instructors worked once the
    robot knew `fetch` (fetch an item to its placemat, then put it down, section 6.4.2)."""
    out = ["move to refrigerator", "open refrigerator", "close refrigerator"] if style == "place by place" else []
    for kind, i in item_order(style):
        out += carry([(kind, i)], LAYOUTS[style])
    return out


def script_line(style: str, instructor: str | None = None, scripts: dict | None = None) -> str:
    return json.dumps({"task": "table_setting", "instructor": instructor or style.replace(" ", "_"),
                       "instructions": (scripts or SCRIPTS)[style]()})
