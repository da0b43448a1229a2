"""Issue 2 acceptance 3: refused commands name the rule, leave the world untouched, count as bad."""

import numpy as np

from executive.hw.perception import perceive
from executive.session.teaching import TeachingSession


def session_on(world):
    s = TeachingSession(world, None, task="hanoi", instructor="t", scenario="hanoi")
    s.start()
    return s


def assert_refused_untouched(session, world, text, *needles):
    poses, state, q = world.poses(), perceive(world), world.robot.arm_q("right").copy()
    base = world.robot.base()
    bad = session.measures.bad
    result = session.command(text)
    assert result.status == "refused", result
    for needle in needles:
        assert needle in result.reason, result.reason
    after = world.poses()
    for name in poses:
        assert np.allclose(poses[name][0], after[name][0], atol=1e-9)
    assert perceive(world) == state
    assert np.allclose(world.robot.arm_q("right"), q) and world.robot.base() == base
    assert session.measures.bad == bad + 1
    assert session.steps[-1].result == "refused" and session.steps[-1].instruction == text
    return result


def test_pick_up_disk_with_another_on_top(hanoi_world):
    s = session_on(hanoi_world)
    s.command("move to red disk")
    assert_refused_untouched(s, hanoi_world, "pick up red disk", "only the top disk moves", "green disk")


def test_put_larger_on_smaller(hanoi_world):
    s = session_on(hanoi_world)
    for t in ["move to blue disk", "pick up blue disk", "move to right peg", "put blue disk on right peg",
              "move to green disk", "pick up green disk", "move to right peg"]:
        assert s.command(t).status == "success"
    assert_refused_untouched(s, hanoi_world, "put green disk on right peg", "never a larger disk on a smaller",
                             "green disk", "blue disk")


def test_pick_up_with_no_free_gripper(hanoi_world):
    s = session_on(hanoi_world)
    for t in ["move to blue disk", "pick up blue disk", "pick up green disk"]:
        assert s.command(t).status == "success", t
    assert s.command("move to red disk").status == "success"
    assert_refused_untouched(s, hanoi_world, "pick up red disk", "no free gripper", "blue disk", "green disk")


def test_put_object_not_held(hanoi_world):
    s = session_on(hanoi_world)
    s.command("move to right peg")
    assert_refused_untouched(s, hanoi_world, "put blue disk on right peg", "not holding blue disk")


def test_move_to_unknown_lists_valid_objects(hanoi_world):
    s = session_on(hanoi_world)
    r = assert_refused_untouched(s, hanoi_world, "move to unicorn", "unicorn", "red disk", "left peg", "right peg")
    assert "Valid" in r.reason


def test_pick_up_needs_move_to_first(hanoi_world):
    s = session_on(hanoi_world)
    assert_refused_untouched(s, hanoi_world, "pick up blue disk", "must be at blue disk", "move to blue disk")


def test_unknown_verb_names_closest(hanoi_world):
    s = session_on(hanoi_world)
    assert_refused_untouched(s, hanoi_world, "pik up blue disk", "unknown verb", "pick up")
