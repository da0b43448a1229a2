"""A PR2-like robot authored from primitive shapes and the measured PR2 facts (DESIGN.md).

The kinematic constants live here, once, because two consumers must agree on them exactly: the URDF
that PyBullet loads and the closed-form arm IK in `ik.py`. If they drifted apart the IK would still
return answers, and only the forward-kinematics check would notice.

Frames follow the PR2 conventions: the base faces +x, z is up, every arm link points along its own
+x, roll joints turn about x and flex/lift joints about y (positive lift lowers the arm, negative
elbow/wrist flex bends it). The root link is the base (moved kinematically, no planar joints).
"""

from __future__ import annotations

import atexit
import math
import os
import shutil
import tempfile
from dataclasses import dataclass

# --- the measured facts -----------------------------------------------------------------------
BASE_SIZE = 0.668            # visual footprint, square
BASE_COLLISION_SIZE = 0.676  # collision footprint, square
BASE_TOP = 0.30              # casters + body
TORSO_TRAVEL = (0.0, 0.31)
SHOULDER_Z0 = 0.79           # shoulder pan axis height at torso 0 (→ 1.10 at full lift)
SHOULDER_Y = 0.188
# How far ahead of the base centre the shoulder pan axes stand. Not a PR2 fact; chosen so that a
# top-down grasp reaches 0.80 m ahead of the base centre with the arm on that side (the PR2's own
# −0.05 m leaves the far table edge just out of reach with these link lengths).
SHOULDER_X = 0.06
SHOULDER_OFFSET = 0.1        # shoulder pan axis → shoulder lift axis, along the pan link's x
UPPER_ARM = 0.4
FOREARM = 0.321
WRIST_TO_TOOL = 0.18
GRIPPER_MAX_GAP = 0.09
HEAD_PAN_XYZ = (-0.07, 0.0, 0.38)    # from the torso link
HEAD_TILT_XYZ = (0.07, 0.0, 0.0)     # from the head pan link
CAMERA_XYZ = (0.11, 0.0, 0.05)       # from the head tilt link

ARM_JOINTS = ("shoulder_pan", "shoulder_lift", "upper_arm_roll", "elbow_flex",
              "forearm_roll", "wrist_flex", "wrist_roll")
PREFIX = {"left": "l", "right": "r"}

_INF = math.inf
#: (lower, upper) per arm joint; ±inf marks a continuous joint
LIMITS = {
    "left": ((-0.71, 2.29), (-0.52, 1.40), (-0.8, 3.9), (-2.32, 0.0), (-_INF, _INF),
             (-2.18, 0.0), (-_INF, _INF)),
    "right": ((-2.29, 0.71), (-0.52, 1.40), (-3.9, 0.8), (-2.32, 0.0), (-_INF, _INF),
              (-2.18, 0.0), (-_INF, _INF)),
}
HEAD_LIMITS = {"head_pan_joint": (-3.0, 3.0), "head_tilt_joint": (-0.47, 1.39)}


def joint_names(arm: str) -> tuple[str, ...]:
    p = PREFIX[arm]
    return tuple(f"{p}_{j}_joint" for j in ARM_JOINTS)


# --- URDF authoring -----------------------------------------------------------------------------
WHITE, GREY, DARK, RED = "0.92 0.92 0.92 1", "0.55 0.57 0.6 1", "0.2 0.2 0.22 1", "0.75 0.12 0.1 1"


@dataclass(frozen=True)
class Shape:
    kind: str                   # box | cylinder | sphere
    dims: tuple[float, ...]     # box: sx sy sz; cylinder: radius length; sphere: radius
    xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)
    color: str = WHITE
    collide: bool = True
    visual: bool = True


_ALONG_X = (0.0, math.pi / 2, 0.0)   # turns a z-aligned cylinder onto x


def _fmt(v) -> str:
    return " ".join(f"{x:.6g}" for x in v)


def _geometry(s: Shape, grow: float = 0.0) -> str:
    if s.kind == "box":
        return f'<box size="{_fmt(d + grow for d in s.dims)}"/>'
    if s.kind == "cylinder":
        return f'<cylinder radius="{s.dims[0]:.6g}" length="{s.dims[1]:.6g}"/>'
    return f'<sphere radius="{s.dims[0]:.6g}"/>'


def _material(rgba: str) -> str:
    return "rgba_" + rgba.replace(" ", "_").replace(".", "p")


def _link(name: str, mass: float, shapes: list[Shape], grow: float = 0.0) -> str:
    out = [f'<link name="{name}">',
           f'<inertial><origin xyz="0 0 0"/><mass value="{mass:.6g}"/>'
           f'<inertia ixx="{0.01 * mass:.6g}" iyy="{0.01 * mass:.6g}" izz="{0.01 * mass:.6g}"'
           ' ixy="0" ixz="0" iyz="0"/></inertial>']
    for s in shapes:
        origin = f'<origin xyz="{_fmt(s.xyz)}" rpy="{_fmt(s.rpy)}"/>'
        if s.visual:
            out.append(f'<visual>{origin}<geometry>{_geometry(s)}</geometry>'
                       f'<material name="{_material(s.color)}"><color rgba="{s.color}"/>'
                       '</material></visual>')
        if s.collide:
            out.append(f'<collision>{origin}<geometry>{_geometry(s, grow)}</geometry></collision>')
    out.append("</link>")
    return "".join(out)


def _joint(name: str, kind: str, parent: str, child: str, xyz=(0, 0, 0), axis=(0, 0, 1),
           limits: tuple[float, float] | None = None, effort: float = 100.0) -> str:
    lim = ""
    if limits is not None and kind != "continuous":
        lim = (f'<limit lower="{limits[0]:.6g}" upper="{limits[1]:.6g}" effort="{effort:.6g}"'
               ' velocity="3"/>')
    elif kind == "continuous":
        lim = f'<limit effort="{effort:.6g}" velocity="3"/>'
    ax = f'<axis xyz="{_fmt(axis)}"/>' if kind != "fixed" else ""
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
            f'<origin xyz="{_fmt(xyz)}" rpy="0 0 0"/>{ax}{lim}</joint>')


def _base() -> list[str]:
    h = BASE_TOP - 0.06
    c = BASE_SIZE / 2 - 0.08
    shapes = [Shape("box", (BASE_SIZE, BASE_SIZE, h), (0, 0, 0.06 + h / 2), color=GREY,
                    collide=False),
              Shape("box", (BASE_COLLISION_SIZE, BASE_COLLISION_SIZE, h), (0, 0, 0.06 + h / 2),
                    visual=False),
              # the fixed lower column the torso slides over
              Shape("box", (0.22, 0.28, 0.5), (SHOULDER_X - 0.22, 0, BASE_TOP + 0.25), color=DARK)]
    for sx in (-1, 1):
        for sy in (-1, 1):
            shapes.append(Shape("cylinder", (0.06, 0.04), (sx * c, sy * c, 0.06),
                                (math.pi / 2, 0, 0), color=DARK))
    return [_link("base_link", 100.0, shapes)]


def _torso_and_head() -> list[str]:
    parts = [
        _link("torso_lift_link", 20.0, [
            # behind and between the shoulders, so no arm pose is inside it by construction
            Shape("box", (0.26, 0.32, 0.5), (-0.22, 0, -0.05)),
            Shape("box", (0.2, 0.1, 0.12), (-0.16, 0, 0.26), color=GREY)]),   # neck
        _joint("torso_lift_joint", "prismatic", "base_link", "torso_lift_link",
               (SHOULDER_X, 0, SHOULDER_Z0), (0, 0, 1), TORSO_TRAVEL, effort=10000.0),
        _link("head_pan_link", 1.0, [Shape("cylinder", (0.06, 0.06), (0, 0, -0.04), color=GREY)]),
        _joint("head_pan_joint", "revolute", "torso_lift_link", "head_pan_link", HEAD_PAN_XYZ,
               (0, 0, 1), HEAD_LIMITS["head_pan_joint"]),
        _link("head_tilt_link", 1.0, [Shape("box", (0.18, 0.3, 0.12), (0, 0, 0.02)),
                                      Shape("box", (0.02, 0.12, 0.04), (0.095, 0, 0.05),
                                            color=DARK, collide=False)]),
        _joint("head_tilt_joint", "revolute", "head_pan_link", "head_tilt_link", HEAD_TILT_XYZ,
               (0, 1, 0), HEAD_LIMITS["head_tilt_joint"]),
        _link("head_camera_link", 0.05, []),
        _joint("head_camera_joint", "fixed", "head_tilt_link", "head_camera_link", CAMERA_XYZ),
    ]
    return parts


def _arm(arm: str) -> list[str]:
    p = PREFIX[arm]
    side = 1.0 if arm == "left" else -1.0
    lim = LIMITS[arm]
    j = joint_names(arm)
    acc = RED if arm == "left" else GREY
    out = [
        _link(f"{p}_shoulder_pan_link", 5.0, [
            Shape("cylinder", (0.09, 0.26), (0, 0, -0.03), color=acc)]),
        _joint(j[0], "revolute", "torso_lift_link", f"{p}_shoulder_pan_link",
               (0, side * SHOULDER_Y, 0), (0, 0, 1), lim[0]),
        _link(f"{p}_shoulder_lift_link", 3.0, [Shape("sphere", (0.085,), color=GREY)]),
        _joint(j[1], "revolute", f"{p}_shoulder_pan_link", f"{p}_shoulder_lift_link",
               (SHOULDER_OFFSET, 0, 0), (0, 1, 0), lim[1]),
        _link(f"{p}_upper_arm_roll_link", 3.0, [
            Shape("cylinder", (0.06, UPPER_ARM - 0.14), _mid(UPPER_ARM, 0.08, 0.06), _ALONG_X)]),
        _joint(j[2], "revolute", f"{p}_shoulder_lift_link", f"{p}_upper_arm_roll_link",
               (0, 0, 0), (1, 0, 0), lim[2]),
        _link(f"{p}_elbow_flex_link", 1.5, [Shape("sphere", (0.065,), color=GREY)]),
        _joint(j[3], "revolute", f"{p}_upper_arm_roll_link", f"{p}_elbow_flex_link",
               (UPPER_ARM, 0, 0), (0, 1, 0), lim[3]),
        _link(f"{p}_forearm_roll_link", 1.5, [
            Shape("cylinder", (0.05, FOREARM - 0.12), _mid(FOREARM, 0.07, 0.05), _ALONG_X)]),
        _joint(j[4], "continuous", f"{p}_elbow_flex_link", f"{p}_forearm_roll_link",
               (0, 0, 0), (1, 0, 0)),
        _link(f"{p}_wrist_flex_link", 0.5, [Shape("sphere", (0.045,), color=GREY)]),
        _joint(j[5], "revolute", f"{p}_forearm_roll_link", f"{p}_wrist_flex_link",
               (FOREARM, 0, 0), (0, 1, 0), lim[5]),
        _link(f"{p}_wrist_roll_link", 0.5, [
            Shape("cylinder", (0.035, 0.04), (0.02, 0, 0), _ALONG_X, color=DARK),
            Shape("box", (0.09, 0.1, 0.05), (0.085, 0, 0), color=GREY)]),   # palm
        _joint(j[6], "continuous", f"{p}_wrist_flex_link", f"{p}_wrist_roll_link",
               (0, 0, 0), (1, 0, 0)),
        _link(f"{p}_gripper_tool_frame", 0.01, []),
        _joint(f"{p}_gripper_tool_joint", "fixed", f"{p}_wrist_roll_link",
               f"{p}_gripper_tool_frame", (WRIST_TO_TOOL, 0, 0)),
    ]
    for finger, sign in (("l", 1.0), ("r", -1.0)):
        out += [
            _link(f"{p}_gripper_{finger}_finger_link", 0.1, [
                Shape("box", (0.065, 0.012, 0.024), (WRIST_TO_TOOL - 0.015, sign * 0.006, 0),
                      color=DARK)]),
            _joint(f"{p}_gripper_{finger}_finger_joint", "prismatic", f"{p}_wrist_roll_link",
                   f"{p}_gripper_{finger}_finger_link", (0, 0, 0), (0, sign, 0),
                   (0.0, GRIPPER_MAX_GAP / 2), effort=50.0),
        ]
    return out


def _mid(length: float, start: float, end_clear: float) -> tuple[float, float, float]:
    return ((start + length - end_clear) / 2, 0.0, 0.0)


def urdf_text() -> str:
    """The whole robot as URDF text; pure function of the constants above."""
    parts = ['<?xml version="1.0"?><robot name="pr2">']
    parts += _base() + _torso_and_head() + _arm("left") + _arm("right")
    parts.append("</robot>")
    return "\n".join(parts)


_WRITTEN: dict[str, str] = {}


def private_file(filename: str, text: str) -> str:
    """A file holding `text` (PyBullet loads URDFs only from files), private to this process.

    Written once per process and text into a fresh directory only this user can read (`mkdtemp`,
    mode 0700) and removed at exit: a file someone planted at a predictable temp path is never
    loaded. Every model the simulator loads from a file (the robot, an articulated fixture) comes
    through here.
    """
    key = f"{filename}\0{text}"
    path = _WRITTEN.get(key)
    if path is None or not os.path.exists(path):
        directory = tempfile.mkdtemp(prefix="executive-model-")
        atexit.register(shutil.rmtree, directory, ignore_errors=True)
        path = os.path.join(directory, filename)
        with open(path, "w") as f:
            f.write(text)
        _WRITTEN[key] = path
    return path


def urdf_path() -> str:
    """The robot's URDF (`urdf_text()`) as a private file (`private_file`)."""
    return private_file("pr2.urdf", urdf_text())
