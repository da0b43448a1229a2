"""Issue 10, placement that people use: `put X on Y` where Y is an object with a flat top that carries X
(a bowl on a plate), checked physically; relative placement keeps working; perception reports the stack.
Acceptance 4: bowl on plate, cup right of plate — the stacked table setting reaches its goal."""

import pybullet as p
import pytest

from executive.hw.perception import perceive
from executive.hw.world import World

from kitchen_helpers import run_script


def one_place(i):
    return [f"move to plate {i}", f"pick up plate {i}", f"move to bowl {i}", f"pick up bowl {i}",
            f"move to placemat {i}", f"put plate {i} on placemat {i}", f"put bowl {i} on plate {i}",
            f"move to cup {i}", f"pick up cup {i}", f"move to silverware roll {i}", f"pick up silverware roll {i}",
            f"move to placemat {i}", f"put cup {i} right of plate {i}", f"put silverware roll {i} left of plate {i}"]


def assert_rests_on(world, obj, ref):
    """Physically: obj's bottom touches ref's top, its centre within ref's footprint, no deep overlap."""
    (x, y, z), (rx, ry, rz) = world.object_pose(obj)[0], world.object_pose(ref)[0]
    bottom = z - world.objects[obj].height / 2
    top = rz + world.objects[ref].height / 2
    assert abs(bottom - top) < 0.004, (obj, bottom, ref, top)
    fx, fy = world.objects[ref].footprint
    assert abs(x - rx) <= fx / 2 and abs(y - ry) <= fy / 2
    contacts = p.getContactPoints(world.objects[obj].body, world.objects[ref].body, physicsClientId=world.client)
    assert contacts, f"{obj} does not touch {ref}"
    assert min(c[8] for c in contacts) > -0.003  # contact distance: no interpenetration beyond 3 mm


def test_bowl_on_plate_rests_on_its_top_and_layout_reports_it(dining):
    session, results = run_script(dining, one_place(1), "table_setting")
    assert all(r.status == "success" for r in results), [(r.text, r.reason) for r in results if r.status != "success"]
    assert_rests_on(dining, "bowl 1", "plate 1")
    state = perceive(dining)
    assert state["bowl 1 layout"] == "on plate 1" and state["cup 1 layout"] == "right of plate 1"
    assert state["silverware roll 1 layout"] == "left of plate 1"
    assert state["bowl 1"] == "placemat 1" and state["plate 1"] == "placemat 1"  # the fixture under the stack
    put = results[6].step
    assert put.instruction == "put bowl 1 on plate 1" and put.state_after["bowl 1"] == "placemat 1"
    assert dining.resting_on_top("plate 1") == ["bowl 1"]


def test_refusals_name_what_is_wrong_and_leave_the_world_untouched(dining):
    session, results = run_script(dining, ["move to plate 1", "pick up plate 1", "move to bowl 1", "pick up bowl 1",
                                           "move to placemat 1", "put plate 1 on placemat 1",
                                           "put bowl 1 on plate 1", "move to silverware roll 1",
                                           "pick up silverware roll 1", "move to cup 1", "pick up cup 1",
                                           "move to placemat 1"], "table_setting")
    assert all(r.status == "success" for r in results), [(r.text, r.reason) for r in results if r.status != "success"]
    poses = dining.poses()
    cases = {
        "put cup 1 on plate 1": "plate 1 already carries bowl 1",
        "put cup 1 on bowl 1": "bowl 1 is an object without a flat top",
        "put cup 1 on plate 2": "the robot must be at plate 2 first",
    }
    for text, needle in cases.items():
        result = session.command(text)
        assert result.status == "refused" and needle in result.reason, (text, result.reason)
    assert dining.poses() == poses
    # the plate cannot be lifted from under the bowl
    session.command("put cup 1 right of plate 1")
    result = session.command("pick up plate 1")
    assert result.status == "refused" and "bowl 1 rests on plate 1" in result.reason, result.reason


def test_what_does_not_fit_on_a_plate_is_refused(dining):
    session, results = run_script(dining, ["move to plate 1", "pick up plate 1", "move to placemat 1",
                                           "put plate 1 on placemat 1", "move to silverware roll 1",
                                           "pick up silverware roll 1", "move to placemat 1"], "table_setting")
    assert all(r.status == "success" for r in results), [(r.text, r.reason) for r in results if r.status != "success"]
    result = session.command("put silverware roll 1 on plate 1")
    assert result.status == "refused" and "does not fit on the top of plate 1" in result.reason, result.reason


def test_the_stacks_feature_group_reports_what_each_flat_top_carries(table_setting):
    scenario = table_setting.model_copy(update={"features": (*table_setting.features, "stacks")})
    with World(scenario) as world:
        before = perceive(world)
        assert all(before[f"plate {i} carries"] == "nothing" for i in range(1, 7))
        session, results = run_script(world, one_place(2)[:7], "table_setting")
        assert all(r.status == "success" for r in results), [(r.text, r.reason) for r in results]
        state = perceive(world)
        assert state["plate 2 carries"] == "bowl 2" and state["plate 1 carries"] == "nothing"


@pytest.mark.slow
def test_stacked_table_setting_reaches_its_goal(table_setting):
    with World(table_setting, goal="stacked table") as world:
        assert "placemat 1 holds 0 plates, not 1" in world.goal_unmet()
        script = [line for i in range(1, 7) for line in one_place(i)] + ["done"]
        session, results = run_script(world, script, "table_setting")
        assert all(r.status == "success" for r in results), [(r.text, r.reason) for r in results if r.status != "success"]
        assert world.goal_unmet() == []
        state = perceive(world)
        for i in range(1, 7):
            assert state[f"bowl {i} layout"] == f"on plate {i}" and state[f"cup {i} layout"] == f"right of plate {i}"
            assert_rests_on(world, f"bowl {i}", f"plate {i}")
    # the same world judged by the original goal is set too (stacking does not break it)
    with World(table_setting, goal="set table") as world:
        session, results = run_script(world, one_place(1), "table_setting")
        assert world.goal_unmet()[0].startswith("placemat 2 holds 0 plates")


def test_the_stacked_goal_rejects_a_bowl_beside_the_plate(table_setting):
    with World(table_setting, goal="stacked table") as world:
        script = [line.replace("put bowl 1 on plate 1", "put bowl 1 left of plate 1") for line in one_place(1)]
        script = [s.replace("put silverware roll 1 left of plate 1", "put silverware roll 1 left of bowl 1")
                  for s in script]
        session, results = run_script(world, script, "table_setting")
        assert all(r.status == "success" for r in results), [(r.text, r.reason) for r in results if r.status != "success"]
        assert "bowl 1 lies left of plate 1 on placemat 1, not on plate 1" in world.goal_unmet()
