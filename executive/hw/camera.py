"""The head camera as people see it on the teaching page: a framed, pannable PNG of the workspace.

The robot's own head pose is whatever its motions leave; a person watching wants the whole
workspace in view (every peg, every placemat) and to glance left or right (seed Figure 5.7,
"change view"). So each frame points the head at the workspace in front of the robot, widens the
field of view until every feature there fits, adds the viewer's pan, renders, and puts the head
back exactly: the camera never changes the world a demonstration records or a snapshot restores.

Cost (measured, bench/gui.py): ER_TINY_RENDERER 320×240 ≈ 25 ms plus ≈ 2 ms PNG encoding, paid on the
daemon's main thread between motion slices; the daemon renders at most `CAMERA_PERIOD` apart while
something moves and once after every step.
"""

from __future__ import annotations

import math
import struct
import zlib

import numpy as np
import pybullet as p

#: one "look left/right" click turns the head this far (rad); the pan stays within ±MAX_PAN of the framing
PAN_STEP = 0.6
MAX_PAN = 1.8
MIN_FOV, MAX_FOV = 40.0, 75.0  # vertical field of view (degrees) the framing may choose from
BACK, UP = 0.0, 0.2  # m: where the view is taken from, behind and above the head camera


def encode_png(rgb: np.ndarray, level: int = 1) -> bytes:
    """8-bit RGB PNG bytes; zlib level 1 because encoding time is paid on the daemon's main thread."""
    h, w, _ = rgb.shape
    rows = np.zeros((h, w * 3 + 1), dtype=np.uint8)  # filter byte 0 (None) in front of each row
    rows[:, 1:] = rgb.reshape(h, w * 3)

    def chunk(tag: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(rows.tobytes(), level)) + chunk(b"IEND", b""))


def workspace_points(world) -> list[tuple[np.ndarray, bool]]:
    """Where the features of the world in front of the robot are (objects, and fixtures that stand on
    something, i.e. not the tables and floors themselves), within 2.5 m and ahead of the base;
    each with whether it is a fixture."""
    x, y, yaw = world.robot.base()
    heading = np.array([math.cos(yaw), math.sin(yaw)])
    points = []
    names = [(n, fb.spec.on is not None) for n, fb in world.fixtures.items()] + [(n, True) for n in world.objects]
    for name, small in names:
        if not small:
            continue
        pos = np.asarray(world.object_pose(name)[0] if name in world.objects else _fixture_pos(world, name), float)
        d = pos[:2] - np.array([x, y])
        ahead = float(d @ heading)
        if 0.2 < ahead and float(np.linalg.norm(d)) < 2.5:
            points.append((pos, name in world.fixtures))
    return points


def _fixture_pos(world, name: str) -> tuple[float, float, float]:
    pos, _ = p.getBasePositionAndOrientation(world.fixtures[name].body, physicsClientId=world.client)
    return pos


class HeadCamera:
    """Renders the head camera's framed view; `pan` is the viewer's offset (rad, + = left)."""

    def __init__(self, width: int = 320, height: int = 240) -> None:
        self.width, self.height = width, height
        self.pan = 0.0

    def look(self, direction: str) -> float:
        """'left' / 'right' turn the view one PAN_STEP, 'ahead' recentres; returns the new pan (rad)."""
        if direction == "left":
            self.pan = min(MAX_PAN, self.pan + PAN_STEP)
        elif direction == "right":
            self.pan = max(-MAX_PAN, self.pan - PAN_STEP)
        elif direction == "ahead":
            self.pan = 0.0
        else:
            raise ValueError(f"unknown view direction {direction!r}; valid: left, right, ahead")
        return self.pan

    def render(self, world) -> np.ndarray:
        """RGB (height, width, 3): the view from the head, pulled back behind and above it so that the
        robot's own arms and what they hold stay in view, aimed at the workspace and panned by `pan`.
        Nothing of the world is changed (the head's joints are only read)."""
        robot, client = world.robot, world.client
        head, _quat = robot.camera_pose()
        x, y, yaw = robot.base()
        points = workspace_points(world)
        places = [pt for pt, fixture in points if fixture] or [pt for pt, _ in points]
        points = [pt for pt, _ in points]
        if places:  # the places things go (pegs, bins, placemats) centre the view; every feature must fit
            target = np.mean(places, axis=0)
        else:
            target = np.array([x + 0.9 * math.cos(yaw), y + 0.9 * math.sin(yaw), 0.75])
        d = target[:2] - head[:2]
        aim = math.atan2(d[1], d[0]) + self.pan
        dist = max(0.5, float(np.hypot(*d)))
        target = np.array([head[0] + dist * math.cos(aim), head[1] + dist * math.sin(aim), target[2]])
        eye = np.array([head[0] - BACK * math.cos(aim), head[1] - BACK * math.sin(aim), head[2] + UP])
        fov = self._fov(eye, target, points) if self.pan == 0.0 else 60.0
        view = p.computeViewMatrix(eye.tolist(), target.tolist(), [0, 0, 1], physicsClientId=client)
        proj = p.computeProjectionMatrixFOV(fov, self.width / self.height, 0.05, 8.0, physicsClientId=client)
        _, _, rgba, _, _ = p.getCameraImage(self.width, self.height, view, proj, renderer=p.ER_TINY_RENDERER,
                                            physicsClientId=client)
        return np.asarray(rgba, dtype=np.uint8).reshape(self.height, self.width, 4)[:, :, :3].copy()

    def png(self, world) -> bytes:
        return encode_png(self.render(world))

    def _fov(self, eye: np.ndarray, target: np.ndarray, points: list[np.ndarray]) -> float:
        """The narrowest vertical field of view (within MIN..MAX_FOV) that shows every point with a margin."""
        if not points:
            return 60.0
        fwd = target - eye
        fwd /= np.linalg.norm(fwd)
        left = np.cross([0.0, 0.0, 1.0], fwd)
        left /= np.linalg.norm(left)
        up = np.cross(fwd, left)
        aspect = self.width / self.height
        need = 0.0
        for pt in points:
            rel = np.asarray(pt, float) - eye
            depth = float(rel @ fwd)
            if depth <= 0.05:
                continue
            need = max(need, abs(float(rel @ left)) / depth / aspect, abs(float(rel @ up)) / depth)
        fov = 2.0 * math.degrees(math.atan(need * 1.2 + 0.1))  # 20% margin plus a little for object size
        return float(min(MAX_FOV, max(MIN_FOV, fov)))
