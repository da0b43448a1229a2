"""The refrigerator is an articulated body the gripper opens (issue 10, "faithful behaviours").

Real PyBullet throughout: the door is a link on a revolute joint with limits, `open` / `close` swing
it through that joint with the hand on the handle, perception reads open/closed from the joint angle,
the closed door physically keeps the arm from what is inside, and the motions make no contact
PyBullet can find (nothing allowed, not even the hand on the handle: the fingers close around the
bar without pressing into it).
"""

from __future__ import annotations

import math

import pybullet as p
import pytest
from body_helpers import penetrations

from executive.hw import refrigerator
from executive.hw.perception import perceive
from executive.hw.world import World
from executive.language import parse
from executive.scenario import load_scenario
from executive.skills.run import SkillRun


def _run(world, text, log=None):
    run = SkillRun(world, parse(text, world.scenario.lexicon()))
    if run.start() != "running":
        return run
    while run.step() == "running":
        if log is not None:
            log += penetrations(world)
    if log is not None:
        log += penetrations(world)
    return run


def _opening(kitchen):
    """From the start, at the refrigerator, an `open` begun and not yet stepped: (world, door, run)."""
    world, start = kitchen
    world.restore(start)
    assert _run(world, "move to refrigerator").status == "success"
    run = SkillRun(world, parse("open refrigerator", world.scenario.lexicon()))
    assert run.start() == "running"
    return world, world.doors["refrigerator"], run


@pytest.fixture(scope="module")
def kitchen():
    with World(load_scenario("table_setting")) as world:
        yield world, world.snapshot()


def test_the_door_is_a_revolute_link_with_limits_and_a_handle(kitchen):
    world, start = kitchen
    world.restore(start)
    fridge = world.doors["refrigerator"]
    cid = world.client
    joints = {p.getJointInfo(fridge.body, j, physicsClientId=cid)[1].decode(): p.getJointInfo(fridge.body, j,
                                                                                                 physicsClientId=cid)
              for j in range(p.getNumJoints(fridge.body, physicsClientId=cid))}
    hinge = joints["door_hinge"]
    assert hinge[2] == p.JOINT_REVOLUTE
    assert (hinge[8], hinge[9]) == pytest.approx((0.0, refrigerator.DOOR_LIMIT))
    assert hinge[12].decode() == "door" and joints["handle_mount"][12].decode() == "handle"
    # the door link collides: the robot's wrist put where the closed door stands is a contact
    lo, hi = p.getAABB(fridge.body, fridge.hinge, physicsClientId=cid)
    probe = p.createCollisionShape(p.GEOM_SPHERE, radius=0.02, physicsClientId=cid)
    body = p.createMultiBody(0, probe, -1, [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, 1.2], physicsClientId=cid)
    try:
        assert any(pt[8] < 0 for pt in p.getClosestPoints(body, fridge.body, 0.0, linkIndexB=fridge.hinge,
                                                           physicsClientId=cid))
    finally:
        p.removeBody(body, physicsClientId=cid)


@pytest.mark.slow
def test_open_swings_the_door_past_the_threshold_and_close_brings_it_back(kitchen):
    world, start = kitchen
    world.restore(start)
    fridge = world.doors["refrigerator"]
    assert fridge.angle() == pytest.approx(0.0, abs=1e-6)
    assert perceive(world)["refrigerator"] == "closed"
    contacts: list[str] = []
    assert _run(world, "move to refrigerator", contacts).status == "success"
    station = world.robot.base()
    run = _run(world, "open refrigerator", contacts)
    assert run.status == "success", run.reason
    assert fridge.angle() > refrigerator.OPEN_THRESHOLD
    assert fridge.angle() == pytest.approx(refrigerator.OPEN_ANGLE, abs=1e-6)
    assert perceive(world)["refrigerator"] == "open"
    assert world.robot.base() == pytest.approx(station)  # back at its station, arms tucked
    run = _run(world, "close refrigerator", contacts)
    assert run.status == "success", run.reason
    assert fridge.angle() == pytest.approx(0.0, abs=1e-6)
    assert perceive(world)["refrigerator"] == "closed"
    assert contacts == []


def test_the_hand_holds_the_handle_while_the_door_turns(kitchen):
    """Mid-swing, the tool frame is on the handle bar and the door stands part-way open."""
    world, fridge, run = _opening(kitchen)
    seen = []
    while run.step() == "running":
        a = fridge.angle()
        if 0.2 < a < refrigerator.OPEN_ANGLE - 0.2:
            tool = world.robot.tool_pose("right")[0]
            seen.append(math.dist(tool, fridge.handle_point(a)))
    assert run.status == "success"
    assert len(seen) >= 10 and max(seen) < 0.01


def test_the_state_is_read_from_the_joint_angle_not_a_flag(kitchen):
    world, start = kitchen
    world.restore(start)
    fridge = world.doors["refrigerator"]
    fridge.set_angle(refrigerator.OPEN_THRESHOLD + 0.05)  # turned by hand, no command ran
    assert perceive(world)["refrigerator"] == "open"
    assert _run(world, "open refrigerator").reason == "the refrigerator is already open"
    fridge.set_angle(refrigerator.OPEN_THRESHOLD - 0.05)
    assert perceive(world)["refrigerator"] == "closed"
    world.restore(start)
    assert fridge.angle() == pytest.approx(0.0, abs=1e-6)


@pytest.mark.slow
def test_undo_puts_the_door_back(kitchen):
    world, start = kitchen
    world.restore(start)
    assert _run(world, "move to refrigerator").status == "success"
    before = world.snapshot()
    assert _run(world, "open refrigerator").status == "success"
    world.restore(before)
    assert world.doors["refrigerator"].angle() == pytest.approx(0.0, abs=1e-6)
    assert perceive(world)["refrigerator"] == "closed"


@pytest.mark.slow
def test_what_is_behind_the_closed_door_cannot_be_picked_until_it_is_opened():
    with World(load_scenario("table_setting"), initial={"cup 1": "refrigerator"}) as world:
        assert world.support("cup 1") == "refrigerator"
        contacts: list[str] = []
        assert _run(world, "move to refrigerator", contacts).status == "success"
        pick = _run(world, "pick up cup 1", contacts)
        assert pick.status == "refused"
        # said as a person would need it (the door, and what to say), not as the planner's contact
        assert "door is closed" in pick.reason and "'open refrigerator'" in pick.reason, pick.reason
        assert world.support("cup 1") == "refrigerator"
        assert _run(world, "open refrigerator", contacts).status == "success"
        pick = _run(world, "pick up cup 1", contacts)
        assert pick.status == "success", pick.reason
        assert world.holder_of("cup 1") is not None
        put = _run(world, "put cup 1 in refrigerator", contacts)
        assert put.status == "success", put.reason
        assert world.support("cup 1") == "refrigerator"
        assert _run(world, "close refrigerator", contacts).status == "success"
        assert perceive(world)["refrigerator"] == "closed"
        assert contacts == []


def test_putting_into_the_closed_refrigerator_is_refused_naming_the_door_not_a_contact():
    """Regression (a newcomer's table-setting script): `put cup 1 in refrigerator` with the door shut was
    refused with "the refrigerator is in the way: robot link r_wrist_flex_link touches refrigerator"."""
    with World(load_scenario("table_setting")) as world:
        for text in ("move to cup 1", "pick up cup 1", "move to refrigerator"):
            assert _run(world, text).status == "success", text
        for text in ("put cup 1 in refrigerator", "put cup 1 in the fridge", "put cup 1 into refrigerator"):
            put = _run(world, text)
            assert put.status == "refused", text
            assert "door is closed" in put.reason and "'open refrigerator'" in put.reason, put.reason
            assert world.holder_of("cup 1") == "right"  # nothing happened


@pytest.mark.slow
def test_a_swing_halted_half_way_can_be_finished_or_undone(kitchen):
    """Halted with the hand on the handle and the door half open (the base beside the door, the door
    over the station): `close` swings it back from there, and the robot can go on."""
    world, fridge, run = _opening(kitchen)
    while fridge.angle() < 0.8:
        assert run.step() == "running"
    run.halt()
    assert run.status == "failed" and 0.8 <= fridge.angle() < refrigerator.OPEN_ANGLE
    contacts: list[str] = penetrations(world)
    close = _run(world, "close refrigerator", contacts)
    assert close.status == "success", close.reason
    assert fridge.angle() == pytest.approx(0.0, abs=1e-6)
    for text in ("move to refrigerator", "open refrigerator", "close refrigerator", "move to counter"):
        assert _run(world, text, contacts).status in ("success", "refused"), text
    assert _run(world, "move to placemat 1", contacts).status == "success"
    assert contacts == []
