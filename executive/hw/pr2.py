"""The simulated PR2: kinematic control of base, torso, head, arms and grippers in a PyBullet client.

Everything here is kinematic (resetJointState / resetBasePositionAndOrientation), because skills move
the robot by slices and check collisions between them; physics is only stepped by others to let
placed objects settle. So that such steps do not make the arms sag, every setter also re-issues a
position-motor target for the joints it moved (`hold()` re-issues all of them, e.g. after
`restoreState`, which does not restore motor targets).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

import numpy as np
import pybullet as p

from . import ik
from . import pr2_model as model

DOWN = np.array([0.0, 0.0, -1.0])
POS_TOL = 0.005      # m, forward-kinematics check of every IK answer
ANG_TOL = 0.05       # rad
MAX_PATH_JUMP = 0.5  # rad, largest joint change between neighbouring Cartesian waypoints


def _quat_yaw(yaw: float) -> list[float]:
    return [0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)]


def _rot(quat) -> np.ndarray:
    return np.array(p.getMatrixFromQuaternion(quat)).reshape(3, 3)


def _angle_between(r1: np.ndarray, r2: np.ndarray) -> float:
    return float(np.arccos(np.clip((np.trace(r1.T @ r2) - 1.0) / 2.0, -1.0, 1.0)))


class PR2:
    """One PR2 loaded into an existing PyBullet client (DIRECT or GUI)."""

    ARMS = ("left", "right")
    #: a ready pose (per arm, left values; right mirrors pan/roll): grippers above and behind the
    #: base's front edge, pointing down, elbows out, so a 0.75 m table in front is clear at any lift
    HOME_LEFT = np.array([1.3, -0.35, 1.6, -2.1, 0.0, -1.0, 0.0])

    def __init__(self, client_id: int, *, base: tuple[float, float, float] = (0.0, 0.0, 0.0),
                 torso: float = 0.2, seed: int = 0) -> None:
        self.client = client_id
        self.seed = int(seed)
        self.body = p.loadURDF(model.urdf_path(), [base[0], base[1], 0.0], _quat_yaw(base[2]),
                               useFixedBase=True, physicsClientId=client_id)
        self.joint_index: dict[str, int] = {}
        self.link_index: dict[str, int] = {
            p.getBodyInfo(self.body, physicsClientId=client_id)[0].decode(): -1}
        for j in range(p.getNumJoints(self.body, physicsClientId=client_id)):
            info = p.getJointInfo(self.body, j, physicsClientId=client_id)
            self.joint_index[info[1].decode()] = j
            self.link_index[info[12].decode()] = j
        self.link_name = {i: n for n, i in self.link_index.items()}
        self._movable = [j for j in range(p.getNumJoints(self.body, physicsClientId=client_id))
                         if p.getJointInfo(self.body, j, physicsClientId=client_id)[2] != p.JOINT_FIXED]
        self._arm_joints = {a: [self.joint_index[n] for n in model.joint_names(a)] for a in self.ARMS}
        self._limits = {a: (np.array([lo for lo, _ in model.LIMITS[a]]),
                            np.array([hi for _, hi in model.LIMITS[a]])) for a in self.ARMS}
        pre = model.PREFIX
        self._tool = {a: self.link_index[f"{pre[a]}_gripper_tool_frame"] for a in self.ARMS}
        self._fingers = {a: [self.joint_index[f"{pre[a]}_gripper_{f}_finger_joint"] for f in "lr"]
                         for a in self.ARMS}
        self._torso = self.joint_index["torso_lift_joint"]
        # motor strength: the torso carries the whole upper body; fingers must not crush
        self._force = {self._torso: 1e5, **{j: 100.0 for a in self.ARMS for j in self._fingers[a]}}
        self._pan, self._tilt = self.joint_index["head_pan_joint"], self.joint_index["head_tilt_joint"]
        self._camera = self.link_index["head_camera_link"]
        first = {a: self.link_index[f"{pre[a]}_shoulder_pan_link"] for a in self.ARMS}
        self._arm_links = {a: self._subtree(first[a]) for a in self.ARMS}
        self.set_torso(torso)
        for arm in self.ARMS:
            self.set_gripper(arm, model.GRIPPER_MAX_GAP)
        self.home()

    # --- bookkeeping ----------------------------------------------------------------------------
    def _subtree(self, root: int) -> frozenset[int]:
        out = {root}
        for j in range(p.getNumJoints(self.body, physicsClientId=self.client)):
            if p.getJointInfo(self.body, j, physicsClientId=self.client)[16] in out:
                out.add(j)
        return frozenset(out)

    def _get(self, joints: Sequence[int]) -> np.ndarray:
        states = p.getJointStates(self.body, joints, physicsClientId=self.client)
        return np.array([s[0] for s in states])

    def _reset(self, joints: Sequence[int], values: Iterable[float], hold: bool = True) -> None:
        values = [float(v) for v in values]
        for j, v in zip(joints, values):
            p.resetJointState(self.body, j, v, 0.0, physicsClientId=self.client)
        if hold:
            p.setJointMotorControlArray(self.body, list(joints), p.POSITION_CONTROL,
                                        targetPositions=values,
                                        forces=[self._force.get(j, 1000.0) for j in joints],
                                        physicsClientId=self.client)

    def hold(self) -> None:
        """Re-issue position targets at the current joint values for every movable joint."""
        self._reset(self._movable, self._get(self._movable))

    def _link_frame(self, link: int) -> tuple[np.ndarray, np.ndarray]:
        s = p.getLinkState(self.body, link, computeForwardKinematics=True,
                           physicsClientId=self.client)
        return np.array(s[4]), np.array(s[5])

    # --- base, torso ----------------------------------------------------------------------------
    def set_base(self, x: float, y: float, yaw: float) -> None:
        p.resetBasePositionAndOrientation(self.body, [x, y, 0.0], _quat_yaw(yaw),
                                          physicsClientId=self.client)

    def base(self) -> tuple[float, float, float]:
        pos, quat = p.getBasePositionAndOrientation(self.body, physicsClientId=self.client)
        return float(pos[0]), float(pos[1]), float(p.getEulerFromQuaternion(quat)[2])

    def set_torso(self, h: float) -> None:
        self._reset([self._torso], [float(np.clip(h, *model.TORSO_TRAVEL))])

    def torso(self) -> float:
        return float(self._get([self._torso])[0])

    # --- arms -----------------------------------------------------------------------------------
    def _check_arm(self, arm: str) -> None:
        if arm not in self.ARMS:
            raise ValueError(f"unknown arm {arm!r}; expected one of {self.ARMS}")

    def arm_q(self, arm: str) -> np.ndarray:
        self._check_arm(arm)
        return self._get(self._arm_joints[arm])

    def set_arm_q(self, arm: str, q) -> None:
        self._check_arm(arm)
        lo, hi = self._limits[arm]
        self._reset(self._arm_joints[arm], np.clip(np.asarray(q, float), lo, hi))

    def joint_limits(self, arm: str) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) of the 7 arm joints; continuous joints report ±inf."""
        self._check_arm(arm)
        lo, hi = self._limits[arm]
        return lo.copy(), hi.copy()

    def tool_pose(self, arm: str) -> tuple[np.ndarray, np.ndarray]:
        """World position and quaternion (x, y, z, w) of the gripper tool frame; its x axis is
        the approach direction, its y axis the direction the fingers open."""
        self._check_arm(arm)
        return self._link_frame(self._tool[arm])

    def _arm_root(self, arm: str) -> tuple[np.ndarray, np.ndarray]:
        """World pose (position, rotation) of the frame `ik` works in: the shoulder pan axis at
        the torso link's height."""
        pos, quat = self._link_frame(self._torso)
        rot = _rot(quat)
        side = 1.0 if arm == "left" else -1.0
        return pos + rot @ np.array([0.0, side * model.SHOULDER_Y, 0.0]), rot

    def _fk_ok(self, arm: str, q: np.ndarray, pos: np.ndarray, rot: np.ndarray | None) -> bool:
        """Whether PyBullet's own forward kinematics puts the tool on target (q applied briefly)."""
        joints = self._arm_joints[arm]
        saved = self._get(joints)
        self._reset(joints, q, hold=False)
        tpos, tquat = self._link_frame(self._tool[arm])
        self._reset(joints, saved, hold=False)
        trot = _rot(tquat)
        if np.linalg.norm(tpos - pos) >= POS_TOL:
            return False
        if rot is None:
            return float(np.arccos(np.clip(trot[:, 0] @ DOWN, -1.0, 1.0))) < ANG_TOL
        return _angle_between(trot, rot) < ANG_TOL

    def solve_ik(self, arm: str, pos, quat=None, *, q_seed=None,
                 elbow_weight: float = ik.ELBOW_DROP_COST, local_first: bool = False
                 ) -> np.ndarray | None:
        """Arm joints that put the tool frame at `pos` (world), or None if out of reach.

        `quat` (x, y, z, w) is the tool frame's world orientation; None asks for the gripper pointing
        straight down with free yaw (the wrist roll then stays where the seed has it). Among all
        solutions the one nearest `q_seed` (default: the arm's current joints) wins, with the elbow
        kept up (`elbow_weight` 0 turns that preference off). `local_first` searches near the
        seed's shoulder pan before the whole range (for small steps along a path). Every answer is
        checked by PyBullet's forward kinematics (5 mm, 0.05 rad). Nothing on the robot moves.
        """
        self._check_arm(arm)
        lo, hi = self._limits[arm]
        seed = self.arm_q(arm) if q_seed is None else np.asarray(q_seed, float)
        target = np.asarray(pos, float)
        root_p, root_r = self._arm_root(arm)
        local = root_r.T @ (target - root_p)
        rot = None if quat is None else _rot(quat)
        rng = np.random.default_rng(self.seed)
        sols = ik.solve(local, lo, hi, seed, rng, elbow_weight=elbow_weight, local_first=local_first,
                        rot=None if rot is None else root_r.T @ rot,
                        approach=root_r.T @ DOWN if rot is None else None)
        for q in sols:
            if self._fk_ok(arm, q, target, rot):
                return q
        return None

    def interpolate(self, q_from, q_to, max_step_rad: float = 0.1) -> list[np.ndarray]:
        """Joint-space slices from q_from (excluded) to q_to (included), no joint moving more than
        `max_step_rad` between neighbours; [q_to] when they are equal."""
        a, b = np.asarray(q_from, float), np.asarray(q_to, float)
        n = max(1, int(math.ceil(float(np.max(np.abs(b - a))) / max_step_rad - 1e-9)))
        return [a + (b - a) * (i / n) for i in range(1, n + 1)]

    def cartesian_path(self, arm: str, pos_from, pos_to, steps: int, *, quat=None,
                       q_seed=None) -> list[np.ndarray] | None:
        """Joint waypoints (steps + 1, both ends included) that move the tool frame along the
        straight line pos_from → pos_to at a constant orientation (top-down with the yaw of the
        first solution when `quat` is None); None if any point is unreachable or the arm would
        have to jump (change branch) between neighbouring points."""
        q = self.solve_ik(arm, pos_from, quat, q_seed=q_seed)
        if q is None:
            return None
        if quat is None:
            joints = self._arm_joints[arm]
            saved = self._get(joints)
            self._reset(joints, q, hold=False)
            quat = self._link_frame(self._tool[arm])[1]
            self._reset(joints, saved, hold=False)
        a, b = np.asarray(pos_from, float), np.asarray(pos_to, float)
        path = [q]
        for i in range(1, steps + 1):
            nxt = self.solve_ik(arm, a + (b - a) * (i / steps), quat, q_seed=path[-1],
                                elbow_weight=0.0, local_first=True)
            if nxt is None or np.max(np.abs(nxt - path[-1])) > MAX_PATH_JUMP:
                return None
            path.append(nxt)
        return path

    # --- grippers -------------------------------------------------------------------------------
    def set_gripper(self, arm: str, gap_m: float) -> None:
        self._check_arm(arm)
        half = float(np.clip(gap_m, 0.0, model.GRIPPER_MAX_GAP)) / 2
        self._reset(self._fingers[arm], [half, half])

    def gripper_gap(self, arm: str) -> float:
        self._check_arm(arm)
        return float(self._get(self._fingers[arm]).sum())

    # --- poses ----------------------------------------------------------------------------------
    def home_q(self, arm: str) -> np.ndarray:
        q = self.HOME_LEFT.copy()
        if arm == "right":
            q[[0, 2, 4, 6]] *= -1
        return q

    def home(self) -> None:
        """Both arms to the ready pose and the head at the table in front; torso and grippers
        stay as they are."""
        for arm in self.ARMS:
            self.set_arm_q(arm, self.home_q(arm))
        x, y, yaw = self.base()
        self.look_at((x + 0.7 * math.cos(yaw), y + 0.7 * math.sin(yaw), 0.75))

    # --- collisions -----------------------------------------------------------------------------
    def collisions(self, others: Iterable[int], *, margin: float = 0.0,
                   ignore: Iterable[int] = frozenset(), arm: str | None = None,
                   ignore_links: Iterable[str] = ()) -> list[tuple[str, int]]:
        """(robot link name, other body) pairs closer than `margin` (m; negative distances are
        penetrations). `ignore` holds other bodies to skip (e.g. the object being grasped),
        `ignore_links` robot links to skip (e.g. the fingers), `arm` limits the check to that
        arm's links (shoulder to fingertips)."""
        skip = set(ignore) | {self.body}
        links = None
        if arm is not None:
            self._check_arm(arm)
            links = self._arm_links[arm]
        skip_links = {self.link_index[n] for n in ignore_links}
        hits: list[tuple[str, int]] = []
        seen = set()
        for other in others:
            if other in skip:
                continue
            for pt in p.getClosestPoints(self.body, other, margin, physicsClientId=self.client):
                link = pt[3]
                if pt[8] >= margin or link in skip_links or (links is not None and link not in links):
                    continue
                if (link, other) not in seen:
                    seen.add((link, other))
                    hits.append((self.link_name[link], other))
        return hits

    def self_collisions(self, arm: str | None = None, *, margin: float = 0.0) -> list[tuple[str, str]]:
        """(arm link, robot link) pairs closer than `margin`: an arm against the other arm or the
        body (base, torso, head). PyBullet does not check these unless asked; the shoulder pan
        link's overlap with the torso it is mounted in is by construction and not reported."""
        arms = self.ARMS if arm is None else (arm,)
        for a in arms:
            self._check_arm(a)
        body = [-1, self._torso, self._pan, self._tilt]
        hits: list[tuple[str, str]] = []
        done: set[frozenset[int]] = set()
        for a in arms:
            other = self._arm_links["right" if a == "left" else "left"]
            mount = self.link_index[f"{model.PREFIX[a]}_shoulder_pan_link"]
            for i in sorted(self._arm_links[a]):
                for j in [*body, *sorted(other)]:
                    pair = frozenset((i, j))
                    if pair in done or (i == mount and j == self._torso):
                        continue
                    done.add(pair)
                    pts = p.getClosestPoints(self.body, self.body, margin, linkIndexA=i,
                                             linkIndexB=j, physicsClientId=self.client)
                    if any(pt[8] < margin for pt in pts):
                        hits.append((self.link_name[i], self.link_name[j]))
        return hits

    # --- head and camera ------------------------------------------------------------------------
    def look_at(self, point) -> None:
        """Pan and tilt the head so that the camera's optical axis passes through `point`."""
        pan_p, pan_q = self._link_frame(self._pan)
        rot = _rot(pan_q) @ _rot(p.getQuaternionFromEuler(
            [0.0, 0.0, -self._get([self._pan])[0]]))          # pan link frame at pan = 0
        d = rot.T @ (np.asarray(point, float) - pan_p)
        pan = math.atan2(d[1], d[0])
        # in the panned frame, measured from the tilt axis, the camera sits `dz` above its axis
        tx, _, _ = model.HEAD_TILT_XYZ
        fwd = math.hypot(d[0], d[1]) - tx
        up = d[2]
        rho = math.hypot(fwd, up)
        dz = model.CAMERA_XYZ[2]
        tilt = math.asin(max(-1.0, min(1.0, dz / rho))) - math.atan2(up, fwd) if rho > 1e-6 else 0.0
        lo, hi = model.HEAD_LIMITS["head_pan_joint"]
        tlo, thi = model.HEAD_LIMITS["head_tilt_joint"]
        self._reset([self._pan, self._tilt], [min(max(pan, lo), hi), min(max(tilt, tlo), thi)])

    def camera_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """World pose of the head camera; it looks along its x axis, z up."""
        return self._link_frame(self._camera)

    def camera_matrices(self, width: int, height: int, fov_deg: float = 60.0):
        """(view, projection) matrices of the head camera, for rendering or back-projection."""
        pos, quat = self.camera_pose()
        rot = _rot(quat)
        view = p.computeViewMatrix(pos.tolist(), (pos + rot[:, 0]).tolist(), rot[:, 2].tolist(),
                                   physicsClientId=self.client)
        proj = p.computeProjectionMatrixFOV(fov_deg, width / height, 0.05, 8.0,
                                            physicsClientId=self.client)
        return view, proj

    def camera_image(self, width: int = 320, height: int = 240) -> np.ndarray:
        """RGB image (height, width, 3) uint8 from the head camera, rendered by the tiny renderer."""
        view, proj = self.camera_matrices(width, height)
        _, _, rgba, _, _ = p.getCameraImage(width, height, view, proj,
                                            renderer=p.ER_TINY_RENDERER,
                                            physicsClientId=self.client)
        return np.asarray(rgba, dtype=np.uint8).reshape(height, width, 4)[:, :, :3].copy()
