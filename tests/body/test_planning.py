"""The planner itself: a blocked straight line is searched around (and the path found is free and the
same every time), an impossible goal is refused before anything moves with the obstacle named."""

from __future__ import annotations

import numpy as np
import pytest
from body_helpers import penetrations, session

from executive.hw import planning
from executive.hw.motion import ARM_SLICE
from executive.hw.world import World
from executive.scenario import load_scenario


@pytest.fixture
def hanoi():
    with World(load_scenario("hanoi")) as w:
        yield w


def _blocked_leg(world):
    """The right arm from above the right peg to above the left one, with the blue disk hung where
    the wrist passes half-way along the straight line (start and goal stay free)."""
    arm = "right"
    world.robot.set_base(*world.station("middle peg"))
    start = world.robot.solve_ik(arm, np.array([0.62, -0.35, 0.95]), None, q_seed=world.robot.arm_q(arm))
    goal = world.robot.solve_ik(arm, np.array([0.62, 0.30, 0.95]), None, q_seed=start)
    assert start is not None and goal is not None
    world.robot.set_arm_q(arm, start)
    mid = (start + goal) / 2
    with planning.scope(world):
        world.robot.set_arm_q(arm, mid)
        wrist = world.robot._link_frame(world.robot.link_index["r_wrist_flex_link"])[0]
    world.set_object_pose("blue disk", wrist, (0, 0, 0, 1))
    assert planning.free(world, arm, start) is None and planning.free(world, arm, goal) is None
    assert "blue disk" in (planning.free(world, arm, mid) or "")
    return arm, start, goal


def test_a_blocked_straight_line_is_searched_around(hanoi):
    arm, start, goal = _blocked_leg(hanoi)
    path = planning.arm_path(hanoi, arm, start, goal, what="above the left peg")
    assert len(path) > 2  # not the straight line
    np.testing.assert_allclose(path[0], start)
    np.testing.assert_allclose(path[-1], goal)
    np.testing.assert_allclose(hanoi.robot.arm_q(arm), start)  # planning moved nothing
    for q in planning.densify(path, ARM_SLICE / 4):
        hanoi.robot.set_arm_q(arm, q)
        assert planning.contact(hanoi) is None
        assert penetrations(hanoi) == []
    hanoi.robot.set_arm_q(arm, start)
    again = planning.arm_path(hanoi, arm, start, goal, what="above the left peg")
    assert len(again) == len(path) and all(np.array_equal(a, b) for a, b in zip(path, again))


def test_an_arm_boxed_in_gets_no_path_naming_the_obstacle(hanoi):
    arm, start, goal = _blocked_leg(hanoi)
    with planning.scope(hanoi):
        hanoi.robot.set_arm_q(arm, goal)
        wrist = hanoi.robot._link_frame(hanoi.robot.link_index["r_wrist_flex_link"])[0]
    hanoi.set_object_pose("red disk", wrist, (0, 0, 0, 1))  # right where the goal puts the wrist
    with pytest.raises(planning.NoPath, match=r"the red disk is in the way \(above the left peg\)"):
        planning.arm_path(hanoi, arm, start, goal, what="above the left peg")


def test_knob_blocked_refuses_turn_on_before_moving():
    with World(load_scenario("risotto")) as world:
        s = session(world, "risotto")
        assert s.command("move to stove").status == "success"
        fb = world.fixtures["stove"]
        knob = (fb.spec.position[0] - fb.half_x - 0.05, fb.spec.position[1], fb.top - 0.28)
        world.set_object_pose("salt", knob, (0, 0, 0, 1))
        before = {a: world.robot.arm_q(a) for a in world.robot.ARMS}
        result = s.command("turn on stove")
        assert result.status == "refused"
        assert "salt is in the way" in result.reason
        for a in world.robot.ARMS:
            np.testing.assert_allclose(world.robot.arm_q(a), before[a])
        world.set_object_pose("salt", (0.66, 1.55, 0.80), (0, 0, 0, 1))
        assert s.command("turn on stove").status == "success"


def test_without_the_ompl_wheel_the_search_still_finds_the_same_free_path_every_time(hanoi, monkeypatch):
    """A plain `pip install` has no `ompl` (it is not a dependency): the search must not crash with
    "No module named 'ompl'" (found picking a silverware roll on the table-setting counter)."""
    import sys
    monkeypatch.setitem(sys.modules, "ompl", None)  # `import ompl` now raises ImportError
    arm, start, goal = _blocked_leg(hanoi)
    path = planning.arm_path(hanoi, arm, start, goal, what="above the left peg")
    assert len(path) > 2
    np.testing.assert_allclose(path[0], start)
    np.testing.assert_allclose(path[-1], goal)
    for q in planning.densify(path, ARM_SLICE / 4):
        hanoi.robot.set_arm_q(arm, q)
        assert planning.contact(hanoi) is None
    hanoi.robot.set_arm_q(arm, start)
    again = planning.arm_path(hanoi, arm, start, goal, what="above the left peg")
    assert len(again) == len(path) and all(np.array_equal(a, b) for a, b in zip(path, again))
