"""Issue 2 acceptance 1, 2, 4, 6: Hanoi scripts on the real simulator, checked from PyBullet poses."""

import numpy as np

from executive.hw.world import Noise, World
from executive.session.teaching import TeachingSession
from studies.hanoi_instructions import solving_script

DISKS = ("red disk", "green disk", "blue disk")  # bottom to top when solved


def physically_stacked_on(world, fixture, order):
    """True when the disks sit on the fixture's pad, centred, in `order` from the bottom (poses only)."""
    peg = world.fixtures[fixture]
    cx, cy = peg.spec.position
    zs = []
    for name in order:
        pos, _ = world.object_pose(name)
        if abs(pos[0] - cx) > 0.01 or abs(pos[1] - cy) > 0.01:
            return False
        zs.append(pos[2])
    expected = peg.top + np.cumsum([world.objects[n].height for n in order]) - \
        np.array([world.objects[n].height / 2 for n in order])
    return bool(np.all(np.abs(np.array(zs) - expected) < 0.005))


def run_script(world, instructions):
    session = TeachingSession(world, None, task="hanoi", instructor="t", scenario="hanoi")
    session.start()
    results = [session.command(t) for t in instructions]
    return session, results


def test_optimal_script_stacks_all_disks_on_right_peg(hanoi_world):
    script = solving_script("LLL")
    assert len(script) == 28
    session, results = run_script(hanoi_world, script)
    assert [r.status for r in results] == ["success"] * 28
    assert physically_stacked_on(hanoi_world, "right peg", DISKS)
    assert not physically_stacked_on(hanoi_world, "left peg", DISKS)
    assert hanoi_world.goal_reached()
    assert session.summary()["goal_reached"] is True


def test_non_default_initial_reaches_goal(hanoi):
    with World(hanoi, initial={"blue disk": "middle peg"}) as world:
        assert physically_stacked_on(world, "middle peg", ("blue disk",))
        assert not world.goal_reached()
        _, results = run_script(world, solving_script("LLM"))
        assert all(r.status == "success" for r in results)
        assert physically_stacked_on(world, "right peg", DISKS)
        assert world.goal_reached()


def test_initial_stacks_larger_below_smaller(hanoi):
    with World(hanoi, initial={"blue disk": "right peg", "red disk": "right peg", "green disk": "right peg"}) as w:
        assert physically_stacked_on(w, "right peg", DISKS)
        assert w.goal_reached()


def test_undo_after_put_restores_poses_and_state(hanoi_world):
    from executive.hw.perception import perceive
    session, _ = run_script(hanoi_world, ["move to blue disk", "pick up blue disk", "move to right peg"])
    poses_before = hanoi_world.poses()
    state_before = perceive(hanoi_world)
    q_before = hanoi_world.robot.arm_q("right")
    put = session.command("put blue disk on right peg")
    assert put.status == "success"
    assert perceive(hanoi_world)["blue disk"] == "right peg"
    undone = session.undo()
    assert undone.status == "undone"
    for name, (pos, orn) in hanoi_world.poses().items():
        assert np.allclose(pos, poses_before[name][0], atol=1e-6), name
        assert np.allclose(orn, poses_before[name][1], atol=1e-6), name
    assert np.allclose(hanoi_world.robot.arm_q("right"), q_before, atol=1e-9)
    assert perceive(hanoi_world) == state_before
    assert [s.instruction for s in session.steps] == ["move to blue disk", "pick up blue disk", "move to right peg"]
    # the world really is back: the put can be done again
    assert session.command("put blue disk on right peg").status == "success"


def grasp_record(seed):
    with World(load_scenario_cached(), seed=seed, noise=Noise(grasp_failure=0.3)) as world:
        session, results = run_script(world, solving_script("LLL"))
        return [(s.instruction, s.result, s.retries, s.reason) for s in session.steps], world.goal_reached()


_cache = {}


def load_scenario_cached():
    from executive.scenario import load_scenario
    return _cache.setdefault("hanoi", load_scenario("hanoi"))


def test_seeded_grasp_failures_retry_or_fail_with_reason_and_repeat():
    record, _ = grasp_record(7)
    picks = [r for r in record if r[0].startswith("pick up")]
    assert len(picks) == 7
    assert sum(r[2] for r in picks) > 0, "with p=0.3 some grasp must have needed a retry"
    for instruction, result, retries, reason in picks:
        assert result in ("success", "failed")
        if result == "failed":
            assert reason and "grasp" in reason and retries == 3
    again, _ = grasp_record(7)
    assert again == record
    other, _ = grasp_record(8)
    assert other != record
