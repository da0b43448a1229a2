"""Issue 5 acceptance 2: two instructor styles both set the table; perception reports each layout."""

import math

import pytest

from executive.hw.perception import perceive
from executive.hw.world import World
from studies import table_setting as ts

from kitchen_helpers import run_script


@pytest.fixture(scope="module")
def layouts(table_setting):
    """Each style's final layout features, goal verdict and the rooms the robot passed through."""
    out = {}
    for style in ts.SCRIPTS:
        with World(table_setting) as world:
            session, results = run_script(world, ts.SCRIPTS[style](), "table_setting")
            rooms = {r.step.state_after["robot room"] for r in results if r.step is not None}
            state = perceive(world)
            out[style] = {"bad": [(r.text, r.reason) for r in results if r.status != "success"],
                          "unmet": world.goal_unmet(), "rooms": rooms, "n": len(results),
                          "layout": {k: v for k, v in state.items() if k.endswith(" layout")},
                          "placement": {k: state[k] for k in world.objects},
                          "fridge": state["refrigerator"]}
    return out


@pytest.mark.slow
@pytest.mark.parametrize("style", list(ts.SCRIPTS))
def test_both_styles_set_every_place(layouts, style):
    got = layouts[style]
    assert got["bad"] == [] and got["unmet"] == []
    assert got["rooms"] == {"kitchen", "dining room"}
    assert 90 <= got["n"] <= 110  # the seed's instructors used 54 ± 12 with learned skills; we send them all
    assert got["layout"] == ts.expected_layout(style)
    mats = {f"placemat {i}" for i in range(1, 7)}
    assert set(got["placement"].values()) == mats


@pytest.mark.slow
def test_layouts_differ_where_the_scripts_differ(layouts):
    a, b = layouts["all of a kind first"]["layout"], layouts["place by place"]["layout"]
    assert a["bowl 3 layout"] == "left of plate 3" and b["bowl 3 layout"] == "right of plate 3"
    assert a["cup 5 layout"] == "right of plate 5" and b["cup 5 layout"] == "left of plate 5"
    differ = {k for k in a if a[k] != b[k]}
    assert differ == set(a)  # every item sits on the other side of its plate
    assert layouts["place by place"]["fridge"] == "closed"  # opened and closed again


def test_far_side_left_is_the_diners_left(dining):
    """Placemat 5 faces the other way: its `left` is world -y; the robot drives around the table."""
    script = ["move to plate 5", "pick up plate 5", "move to bowl 5", "pick up bowl 5", "move to placemat 5",
              "put plate 5 on placemat 5", "put bowl 5 left of plate 5"]
    session, results = run_script(dining, script, "table_setting")
    assert all(r.status == "success" for r in results), [(r.text, r.reason) for r in results]
    x, y, yaw = dining.robot.base()
    assert x > 0.4 and abs(abs(yaw) - math.pi) < 1e-6  # on the far side, facing -x
    bowl, plate = dining.object_pose("bowl 5")[0], dining.object_pose("plate 5")[0]
    assert bowl[1] < plate[1] - 0.05 and abs(bowl[0] - plate[0]) < 0.02
    assert perceive(dining)["bowl 5 layout"] == "left of plate 5"
