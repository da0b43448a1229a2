"""Pictures of a world for people: the head camera's view and a view from above, as PNG files.

The head camera shows the view the teaching page shows (from the robot's head, aimed at the workspace
in front of it, hw/camera.py); the top view
shows the whole workspace (every fixture and the robot), which is what a person needs to see at a
glance where things went. Both read the world and never change it, so a replay that renders every
step restores exactly the same world as one that does not.
"""

from __future__ import annotations

import math
import struct
import zlib
from pathlib import Path

import numpy as np
import pybullet as p


def png_bytes(rgb: np.ndarray) -> bytes:
    """8-bit RGB PNG (no imaging dependency: the renderer gives raw pixels)."""
    rgb = np.ascontiguousarray(rgb, dtype=np.uint8)
    h, w, _ = rgb.shape
    rows = np.zeros((h, w * 3 + 1), dtype=np.uint8)  # filter byte 0 in front of each row
    rows[:, 1:] = rgb.reshape(h, w * 3)

    def chunk(tag: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(rows.tobytes(), 6)) + chunk(b"IEND", b""))


def write_png(path: str | Path, rgb: np.ndarray) -> Path:
    path = Path(path)
    path.write_bytes(png_bytes(rgb))
    return path


def _render(world, width: int, height: int, view, proj) -> np.ndarray:
    _, _, rgba, _, _ = p.getCameraImage(width, height, view, proj, renderer=p.ER_TINY_RENDERER,
                                        physicsClientId=world.client)
    return np.asarray(rgba, dtype=np.uint8).reshape(height, width, 4)[:, :, :3].copy()


def camera_view(world, width: int = 320, height: int = 240) -> np.ndarray:
    """The head camera as the teaching page shows it (hw/camera.py: from the head, aimed at the
    workspace in front of the robot, framed so every place fits); it only reads the world."""
    from executive.hw.camera import HeadCamera
    return HeadCamera(width, height).render(world)


def raw_head_view(world, width: int = 320, height: int = 240) -> np.ndarray:
    """What the head camera itself sees now (the robot's own head pose, 60° field of view)."""
    view, proj = world.robot.camera_matrices(width, height)
    return _render(world, width, height, view, proj)


def workspace_bounds(world) -> tuple[np.ndarray, np.ndarray]:
    """(low, high) corners of every fixture, object and the robot, in metres."""
    bodies = [fb.body for fb in world.fixtures.values()] + [ob.body for ob in world.objects.values()]
    bodies.append(world.robot.body)
    lows, highs = [], []
    for body in bodies:
        lo, hi = p.getAABB(body, physicsClientId=world.client)
        lows.append(lo)
        highs.append(hi)
        for j in range(p.getNumJoints(body, physicsClientId=world.client)):
            lo, hi = p.getAABB(body, j, physicsClientId=world.client)
            lows.append(lo)
            highs.append(hi)
    return np.min(np.array(lows), axis=0), np.max(np.array(highs), axis=0)


def top_view(world, width: int = 320, height: int = 240, fov_deg: float = 20.0) -> np.ndarray:
    """The workspace seen from straight above, turned so that the robot's home heading points up the
    picture (the robot at the bottom, its left on the left), framed to hold everything."""
    lo, hi = workspace_bounds(world)
    yaw = world.scenario.robot.home[2]
    fwd, side = np.array([math.cos(yaw), math.sin(yaw)]), np.array([-math.sin(yaw), math.cos(yaw)])
    corners = np.array([[x, y] for x in (lo[0], hi[0]) for y in (lo[1], hi[1])])
    along, across = corners @ fwd, corners @ side
    centre = (lo[:2] + hi[:2]) / 2
    span_v, span_h = (along.max() - along.min()) * 1.05 + 0.2, (across.max() - across.min()) * 1.05 + 0.2
    half = math.tan(math.radians(fov_deg) / 2)
    aspect = width / height
    dist = max(span_v / 2 / half, span_h / 2 / (half * aspect))
    eye = [float(centre[0]), float(centre[1]), float(hi[2] + dist)]
    view = p.computeViewMatrix(eye, [float(centre[0]), float(centre[1]), 0.0], [float(fwd[0]), float(fwd[1]), 0.0],
                               physicsClientId=world.client)
    proj = p.computeProjectionMatrixFOV(fov_deg, aspect, 0.1, dist + hi[2] + 1.0, physicsClientId=world.client)
    return _render(world, width, height, view, proj)
