"""Issue 2 acceptance 5: box sorting with kit sheets 1 and 2, every box physically inside its bin."""

import pytest

from executive.hw.world import World
from executive.session.teaching import TeachingSession


def inside_bin_volume(world, obj, bin_name):
    fb = world.fixtures[bin_name]
    pos, _ = world.object_pose(obj)
    half = world.objects[obj].spec.size[0] / 2
    cx, cy = fb.spec.position
    inner_x, inner_y = fb.half_x - fb.spec.wall, fb.half_y - fb.spec.wall
    return (abs(pos[0] - cx) + half <= inner_x + 1e-3 and abs(pos[1] - cy) + half <= inner_y + 1e-3
            and fb.top - 1e-3 <= pos[2] - half and pos[2] + half <= fb.bottom + fb.spec.size[2] + 0.03)


@pytest.mark.parametrize("sheet", ["sheet 1", "sheet 2"])
def test_kit_sheet_sorted_into_bins(box_sorting, sheet):
    goal = box_sorting.goal(sheet).on
    with World(box_sorting, goal=sheet) as world:
        assert not world.goal_reached()
        s = TeachingSession(world, None, task="box_sorting", instructor="t", scenario="box_sorting")
        s.start()
        for box, bin_name in goal.items():
            assert s.command(f"pick up {box}").status == "success"
            assert s.command(f"put {box} in {bin_name}").status == "success"
        for box, bin_name in goal.items():
            assert inside_bin_volume(world, box, bin_name), (box, bin_name, world.object_pose(box)[0])
        assert world.goal_reached()


def test_sheets_differ_and_wrong_sheet_is_not_reached(box_sorting):
    one, two = box_sorting.goal("sheet 1").on, box_sorting.goal("sheet 2").on
    assert one != two
    with World(box_sorting, goal="sheet 2") as world:
        s = TeachingSession(world, None, task="box_sorting", instructor="t", scenario="box_sorting")
        s.start()
        for box, bin_name in one.items():
            s.command(f"pick up {box}")
            s.command(f"put {box} in {bin_name}")
        assert not world.goal_reached()
        assert any("not bin" in u for u in world.goal_unmet())


def test_two_boxes_at_once_with_both_grippers(box_sorting):
    with World(box_sorting) as world:
        s = TeachingSession(world, None, task="box_sorting", instructor="t", scenario="box_sorting")
        s.start()
        assert s.command("pick up red box").status == "success"
        assert s.command("pick up turquoise box").status == "success"
        assert world.held["left"].obj == "red box" and world.held["right"].obj == "turquoise box"
        r = s.command("pick up blue box")
        assert r.status == "refused" and "no free gripper" in r.reason
        assert s.command("put turquoise box in bin B").status == "success"
        assert s.command("put red box in bin A").status == "success"
