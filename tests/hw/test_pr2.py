"""The PR2 model, its arm IK and its head camera, in a real PyBullet DIRECT client."""

from __future__ import annotations

import math

import numpy as np
import pybullet as p
import pytest

from executive.hw.pr2 import PR2

TABLE_TOP = 0.75
TABLE_NEAR_EDGE = 0.334 + 0.12      # 0.12 m in front of the base's front face


@pytest.fixture(scope="module")
def client():
    cid = p.connect(p.DIRECT)
    yield cid
    p.disconnect(cid)


@pytest.fixture()
def robot(client):
    p.resetSimulation(physicsClientId=client)
    return PR2(client)


def _box(cid, half, pos, rgba=(0.6, 0.4, 0.2, 1)):
    col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=cid)
    vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=rgba, physicsClientId=cid)
    return p.createMultiBody(0, col, vis, pos, physicsClientId=cid)


def _table(cid):
    return _box(cid, [0.3, 0.7, 0.02], [TABLE_NEAR_EDGE + 0.3, 0.0, TABLE_TOP - 0.02])


def _targets(n_side=5, seed=7):
    """A seeded jittered grid over the required region: 0.45–0.80 m ahead, ±0.35 m, 0.02–0.25 m up."""
    rng = np.random.default_rng(seed)
    xs, ys, zs = (np.linspace(0.45, 0.80, n_side), np.linspace(-0.35, 0.35, n_side),
                  np.linspace(TABLE_TOP + 0.02, TABLE_TOP + 0.25, 4))
    pts = np.array([(x, y, z) for x in xs for y in ys for z in zs])
    jitter = rng.uniform(-1, 1, pts.shape) * [0.03, 0.03, 0.02]
    lo, hi = [0.45, -0.35, TABLE_TOP + 0.02], [0.80, 0.35, TABLE_TOP + 0.25]
    return np.clip(pts + jitter, lo, hi)


def _link_pos(robot, name):
    s = p.getLinkState(robot.body, robot.link_index[name], computeForwardKinematics=True,
                       physicsClientId=robot.client)
    return np.array(s[4])


def _tool_axis(robot, arm):
    _, quat = robot.tool_pose(arm)
    return np.array(p.getMatrixFromQuaternion(quat)).reshape(3, 3)[:, 0]


def _everything(robot):
    n = p.getNumJoints(robot.body, physicsClientId=robot.client)
    joints = tuple(s[0] for s in p.getJointStates(robot.body, range(n), physicsClientId=robot.client))
    return robot.base(), joints


# --- the model -----------------------------------------------------------------------------------
def test_model_loads_into_an_existing_client(client):
    p.resetSimulation(physicsClientId=client)
    robot = PR2(client, base=(1.0, -0.5, 0.3), torso=0.1)
    x, y, yaw = robot.base()
    assert (x, y, yaw) == pytest.approx((1.0, -0.5, 0.3), abs=1e-6)
    assert robot.torso() == pytest.approx(0.1)
    assert robot.ARMS == ("left", "right")


def test_arm_joint_names_and_limits_are_the_pr2_ones(robot):
    expected = {
        "left": [(-0.71, 2.29), (-0.52, 1.40), (-0.8, 3.9), (-2.32, 0.0), None, (-2.18, 0.0), None],
        "right": [(-2.29, 0.71), (-0.52, 1.40), (-3.9, 0.8), (-2.32, 0.0), None, (-2.18, 0.0), None],
    }
    names = ["shoulder_pan", "shoulder_lift", "upper_arm_roll", "elbow_flex", "forearm_roll",
             "wrist_flex", "wrist_roll"]
    for arm, prefix in (("left", "l"), ("right", "r")):
        lo, hi = robot.joint_limits(arm)
        for k, (name, lim) in enumerate(zip(names, expected[arm])):
            info = p.getJointInfo(robot.body, robot.joint_index[f"{prefix}_{name}_joint"],
                                  physicsClientId=robot.client)
            assert info[2] == p.JOINT_REVOLUTE
            if lim is None:                                   # continuous: no limit in PyBullet
                assert info[8] > info[9] and math.isinf(lo[k]) and math.isinf(hi[k])
            else:
                assert (info[8], info[9]) == pytest.approx(lim)
                assert (lo[k], hi[k]) == pytest.approx(lim)
        for finger in "lr":
            info = p.getJointInfo(robot.body, robot.joint_index[f"{prefix}_gripper_{finger}_finger_joint"],
                                  physicsClientId=robot.client)
            assert info[2] == p.JOINT_PRISMATIC
        assert f"{prefix}_gripper_tool_frame" in robot.link_index
    for name in ("torso_lift_joint", "head_pan_joint", "head_tilt_joint"):
        assert name in robot.joint_index


def test_chain_lengths_and_shoulder_heights_match_the_facts(robot):
    for torso, height in ((0.0, 0.79), (0.31, 1.10)):
        robot.set_torso(torso)
        for arm, prefix, side in (("left", "l", 1), ("right", "r", -1)):
            shoulder = _link_pos(robot, f"{prefix}_shoulder_pan_link")
            assert shoulder[2] == pytest.approx(height, abs=1e-6)
            assert shoulder[1] == pytest.approx(side * 0.188, abs=1e-6)
            for q in (robot.home_q(arm), np.zeros(7)):
                robot.set_arm_q(arm, q)
                lift = _link_pos(robot, f"{prefix}_shoulder_lift_link")
                elbow = _link_pos(robot, f"{prefix}_elbow_flex_link")
                wrist = _link_pos(robot, f"{prefix}_wrist_flex_link")
                tool = robot.tool_pose(arm)[0]
                assert np.linalg.norm(elbow - lift) == pytest.approx(0.4, abs=1e-6)
                assert np.linalg.norm(wrist - elbow) == pytest.approx(0.321, abs=1e-6)
                assert np.linalg.norm(tool - wrist) == pytest.approx(0.18, abs=1e-6)
    robot.set_torso(0.5)
    assert robot.torso() == pytest.approx(0.31)


def test_base_footprint_is_the_pr2_square(robot):
    lo, hi = p.getAABB(robot.body, -1, physicsClientId=robot.client)
    size = np.array(hi) - np.array(lo)
    assert size[0] == pytest.approx(0.676, abs=0.01) and size[1] == pytest.approx(0.676, abs=0.01)
    assert 0.25 <= hi[2] <= 0.85      # body plus the fixed lower torso column


def test_gripper_gap_is_set_and_clamped(robot):
    for arm in robot.ARMS:
        robot.set_gripper(arm, 0.05)
        assert robot.gripper_gap(arm) == pytest.approx(0.05)
        robot.set_gripper(arm, 0.5)
        assert robot.gripper_gap(arm) == pytest.approx(0.09)
        robot.set_gripper(arm, -1)
        assert robot.gripper_gap(arm) == pytest.approx(0.0)


def test_home_pose_leaves_a_table_in_front_clear_at_any_torso_height(robot, client):
    table = _table(client)
    for torso in (0.0, 0.2, 0.31):
        robot.set_torso(torso)
        robot.home()
        assert robot.collisions([table], margin=0.02) == []
        for arm in robot.ARMS:
            assert robot.tool_pose(arm)[0][0] < TABLE_NEAR_EDGE


# --- IK ------------------------------------------------------------------------------------------
def test_near_arm_reaches_the_table_region_top_down(robot):
    targets = _targets()
    assert len(targets) >= 100
    reached = 0
    for target in targets:
        arm = "left" if target[1] >= 0 else "right"
        robot.home()
        q = robot.solve_ik(arm, target)
        if q is None:
            continue
        reached += 1
        lo, hi = robot.joint_limits(arm)
        assert np.all(q >= lo) and np.all(q <= hi)
        robot.set_arm_q(arm, q)
        assert np.linalg.norm(robot.tool_pose(arm)[0] - target) < 0.005
        assert _tool_axis(robot, arm) @ [0, 0, -1] > math.cos(0.05)
    assert reached / len(targets) >= 0.95


def test_ik_solutions_keep_the_arm_off_the_table(robot, client):
    table = _table(client)
    for target in _targets(n_side=4, seed=3)[::3]:
        arm = "left" if target[1] >= 0 else "right"
        robot.home()
        q = robot.solve_ik(arm, target)
        assert q is not None
        robot.set_arm_q(arm, q)
        assert robot.collisions([table], arm=arm) == []


def test_a_solve_moves_nothing_on_the_robot(robot):
    robot.set_base(0.3, -0.2, 0.4)
    robot.set_torso(0.25)
    robot.look_at((1.0, 0.0, 0.7))
    before = _everything(robot)
    x, y, yaw = robot.base()
    ahead = np.array([x + 0.6 * math.cos(yaw), y + 0.6 * math.sin(yaw), 0.85])
    assert robot.solve_ik("left", ahead) is not None
    assert robot.solve_ik("right", ahead + [0, 0, 5.0]) is None
    after = _everything(robot)
    assert after[0] == pytest.approx(before[0], abs=1e-9)
    assert after[1] == pytest.approx(before[1], abs=1e-12)


def test_ik_works_in_the_world_frame_after_the_base_moves(robot):
    robot.set_base(2.0, 1.0, math.pi / 2)
    target = np.array([2.0 + 0.1, 1.0 + 0.6, 0.9])      # 0.6 ahead (+y), 0.1 to the right (+x)
    q = robot.solve_ik("right", target)
    assert q is not None
    robot.set_arm_q("right", q)
    assert np.linalg.norm(robot.tool_pose("right")[0] - target) < 0.005


def test_a_full_orientation_target_is_met(robot):
    quat = p.getQuaternionFromEuler([0.3, 0.2, -0.4])   # a tilted grasp
    for arm in robot.ARMS:
        q = robot.solve_ik(arm, (0.6, 0.0, 1.0), quat)
        assert q is not None
        robot.set_arm_q(arm, q)
        pos, got = robot.tool_pose(arm)
        assert np.linalg.norm(pos - [0.6, 0.0, 1.0]) < 0.005
        dot = abs(float(np.dot(got, quat)))
        assert 2 * math.acos(min(1.0, dot)) < 0.05


def test_unreachable_targets_are_refused(robot):
    assert robot.solve_ik("left", (2.0, 0.0, 0.9)) is None
    assert robot.solve_ik("left", (0.6, 0.0, 0.1)) is None          # near the floor


def test_same_seed_gives_the_same_solution(client):
    results = []
    for _ in range(2):
        p.resetSimulation(physicsClientId=client)
        robot = PR2(client, seed=4)
        results.append([robot.solve_ik(arm, t) for arm in robot.ARMS for t in _targets(3)[:12]])
    for a, b in zip(*results):
        assert (a is None and b is None) or np.array_equal(a, b)


def test_tool_descends_vertically_along_a_cartesian_path(robot):
    robot.home()
    start, end = np.array([0.62, 0.2, 0.95]), np.array([0.62, 0.2, 0.77])
    path = robot.cartesian_path("left", start, end, 20)
    assert path is not None and len(path) == 21
    yaws = []
    for k, q in enumerate(path):
        robot.set_arm_q("left", q)
        pos, quat = robot.tool_pose("left")
        assert np.linalg.norm(pos - (start + (end - start) * k / 20)) < 0.005
        assert _tool_axis(robot, "left") @ [0, 0, -1] > math.cos(0.05)
        yaws.append(np.array(p.getMatrixFromQuaternion(quat)).reshape(3, 3)[:, 1])
    assert all(y @ yaws[0] > math.cos(0.05) for y in yaws)           # the gripper does not twist
    assert max(np.max(np.abs(a - b)) for a, b in zip(path, path[1:])) < 0.2
    assert robot.cartesian_path("left", start, start + [1.0, 0, 0], 10) is None


def test_interpolation_bounds_every_joint_step(robot):
    a, b = robot.home_q("left"), np.array([0.2, 0.4, 0.5, -1.0, 3.0, -0.5, -2.0])
    path = robot.interpolate(a, b, max_step_rad=0.1)
    assert np.allclose(path[-1], b)
    steps = [np.max(np.abs(q1 - q0)) for q0, q1 in zip([a] + path, path)]
    assert max(steps) <= 0.1 + 1e-9
    assert len(path) == math.ceil(np.max(np.abs(b - a)) / 0.1)
    assert len(robot.interpolate(b, b)) == 1


# --- collisions ----------------------------------------------------------------------------------
def test_collisions_name_the_robot_link_and_honour_filters(robot, client):
    robot.home()
    tool = robot.tool_pose("left")[0]
    block = _box(client, [0.06, 0.06, 0.06], tool.tolist())     # wider than the open fingers
    far = _box(client, [0.05, 0.05, 0.05], [3.0, 3.0, 0.05])
    hits = robot.collisions([block, far])
    assert hits and all(body == block for _, body in hits)
    assert {name for name, _ in hits} & {"l_gripper_l_finger_link", "l_gripper_r_finger_link",
                                          "l_wrist_roll_link"}
    assert robot.collisions([block], arm="right") == []
    assert robot.collisions([block], ignore={block}) == []
    assert robot.collisions([far], margin=0.2) == []
    assert robot.collisions([far], margin=5.0) != []


# --- head camera ---------------------------------------------------------------------------------
def test_camera_sees_a_coloured_box_it_looks_at(robot, client):
    box = _box(client, [0.1, 0.1, 0.1], [1.2, -0.6, 0.1], rgba=(0.0, 1.0, 0.0, 1.0))   # green: not on the robot
    robot.look_at((1.2, -0.6, 0.1))
    img = robot.camera_image(160, 120)
    assert img.shape == (120, 160, 3) and img.dtype == np.uint8
    assert img.std() > 5
    green = (img[:, :, 1] > 150) & (img[:, :, 0] < 60) & (img[:, :, 2] < 60)
    ys, xs = np.nonzero(green)
    assert green.sum() > 50
    assert abs(xs.mean() - 80) < 15 and abs(ys.mean() - 60) < 15     # centred in the image
    robot.look_at((0.8, 1.5, 0.1))                                       # look away
    img = robot.camera_image(160, 120)
    assert ((img[:, :, 1] > 150) & (img[:, :, 0] < 60)).sum() == 0
    p.removeBody(box, physicsClientId=client)


# --- physics -------------------------------------------------------------------------------------
def test_robot_holds_still_while_physics_settles(robot, client):
    p.setGravity(0, 0, -9.81, physicsClientId=client)
    q = robot.solve_ik("left", (0.7, 0.2, 0.8))
    robot.set_arm_q("left", q)
    tool = robot.tool_pose("left")[0]
    before = _everything(robot)
    for _ in range(240):
        p.stepSimulation(physicsClientId=client)
    assert np.linalg.norm(robot.tool_pose("left")[0] - tool) < 1e-3
    assert _everything(robot)[1] == pytest.approx(before[1], abs=1e-3)


def test_hold_reissues_motor_targets_after_restore_state(robot, client):
    p.setGravity(0, 0, -9.81, physicsClientId=client)
    state = p.saveState(physicsClientId=client)
    saved = robot.arm_q("left")
    robot.set_arm_q("left", robot.solve_ik("left", (0.7, 0.2, 0.8)))
    p.restoreState(state, physicsClientId=client)
    robot.hold()
    for _ in range(120):
        p.stepSimulation(physicsClientId=client)
    assert robot.arm_q("left") == pytest.approx(saved, abs=1e-3)
    p.removeState(state, physicsClientId=client)


def test_self_collisions_flag_crossed_arms_but_not_home_or_near_arm_reaches(robot):
    for torso in (0.0, 0.31):
        robot.set_torso(torso)
        robot.home()
        assert robot.self_collisions(margin=0.01) == []
    robot.set_torso(0.2)
    for target in _targets(n_side=3, seed=5):
        arm = "left" if target[1] >= 0 else "right"
        robot.home()
        robot.set_arm_q(arm, robot.solve_ik(arm, target))
        assert robot.self_collisions(arm) == []
    robot.home()
    spot = np.array([0.55, 0.0, 0.85])                 # both grippers at the same point
    for arm in robot.ARMS:
        robot.set_arm_q(arm, robot.solve_ik(arm, spot))
    hits = robot.self_collisions()
    assert any(a.startswith("l_") and b.startswith("r_") or a.startswith("r_") and b.startswith("l_")
               for a, b in hits)
