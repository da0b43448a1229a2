"""The head camera as people see it on the teaching page: a framed, pannable PNG of the workspace.

The robot's own head pose is whatever its motions leave; a person watching wants the whole
workspace in view (every peg, every placemat) and to glance left or right (seed Figure 5.7,
"change view"). So each frame is taken from the head camera's position, aimed at the places things
go in front of the robot (pegs, bins, placemats), with the narrowest field of view that shows every
feature there, turned by the viewer's pan. Nothing of the world is changed by looking.

Where it runs: `CameraProcess` renders in a child process from a mirror of the world (poses copied
from the daemon's world, ~1 ms), because a 320×240 ER_TINY_RENDERER frame costs ~25 ms on an idle
core and over 100 ms on a loaded one — on the daemon's main thread that would delay commands and
motion by as much. bench/gui.py measures the cost and the frames' age.
"""

from __future__ import annotations

import logging
import math
import os
import signal
import struct
import time
import zlib

import numpy as np
import pybullet as p

log = logging.getLogger("executive.camera")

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


# -- rendering beside the robot, not on its thread -------------------------------------------------------
def mirror_state(world, joints: dict[int, int] | None = None) -> list[tuple]:
    """Every body's pose and joint positions, in creation order: what a mirror world needs to look the
    same (bodies are all created up front and never change shape or colour). ~1 ms for 40 bodies."""
    client = world.client
    out = []
    for i in range(p.getNumBodies(physicsClientId=client)):
        uid = p.getBodyUniqueId(i, physicsClientId=client)
        n = joints.get(uid) if joints is not None else None
        if n is None:
            n = p.getNumJoints(uid, physicsClientId=client)
            if joints is not None:
                joints[uid] = n
        pos, orn = p.getBasePositionAndOrientation(uid, physicsClientId=client)
        q = tuple(s[0] for s in p.getJointStates(uid, range(n), physicsClientId=client)) if n else ()
        out.append((pos, orn, q))
    return out


def apply_mirror(world, state: list[tuple]) -> None:
    client = world.client
    for i, (pos, orn, q) in enumerate(state):
        uid = p.getBodyUniqueId(i, physicsClientId=client)
        p.resetBasePositionAndOrientation(uid, pos, orn, physicsClientId=client)
        for j, v in enumerate(q):
            p.resetJointState(uid, j, v, 0.0, physicsClientId=client)


def _serve(scenario, width: int, height: int, conn) -> None:
    """The renderer process: a mirror World of the same scenario; render each posted state, send the PNG back."""
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGTERM})  # the daemon's mask blocks it (cli.py)
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C goes to the daemon, which stops us cleanly
    os.nice(10)  # on a busy machine the robot, its commands and the pages go first; a frame can wait
    from executive.hw.world import World

    world = World(scenario)
    camera = HeadCamera(width, height)
    conn.send(("ready",))
    try:
        while True:
            msg = conn.recv()
            if msg[0] == "stop":
                break
            _, state, pan, taken = msg
            started = time.perf_counter()
            try:
                apply_mirror(world, state)
                camera.pan = pan
                png = camera.png(world)
            except Exception as exc:  # a bad frame must not end the camera
                conn.send(("failed", f"{type(exc).__name__}: {exc}"))
                continue
            conn.send(("frame", png, taken, time.perf_counter() - started))
    except (EOFError, OSError, KeyboardInterrupt):
        pass
    finally:
        world.close()


class CameraProcess:
    """The head camera rendered in a child process from a mirror of the world.

    Why: a 320×240 frame costs 25 ms on an idle core and over 100 ms on a loaded one; on the daemon's
    main thread that delays every command's verdict and every motion slice by as much. Here the main
    thread only copies the poses (~1 ms) and posts them; the child renders on the other core and a
    reader thread hands each PNG to `on_frame(png, taken, seconds)`. One frame at a time: while the
    child renders, `request` says no and the caller asks again later (so frames are never stale).
    """

    def __init__(self, scenario, on_frame, width: int = 320, height: int = 240) -> None:
        import multiprocessing
        import threading

        ctx = multiprocessing.get_context("spawn")  # never fork a process that runs Zenoh's threads
        self._conn, child = ctx.Pipe()
        self._proc = ctx.Process(target=_serve, args=(scenario, width, height, child), daemon=True,
                                 name="executive-camera")
        # multiprocessing's resource tracker unblocks SIGINT/SIGTERM in this thread when it starts; the
        # daemon blocks them to take them synchronously (link.ShutdownSignals), so put the mask back
        mask = signal.pthread_sigmask(signal.SIG_BLOCK, [])
        try:
            self._proc.start()
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, mask)
        child.close()
        self._on_frame = on_frame
        self._busy = True  # until the child says it is ready
        self._joints: dict[int, int] = {}
        self._lock = threading.Lock()
        self._reader = threading.Thread(target=self._read, name="camera-reader", daemon=True)
        self._reader.start()

    def _read(self) -> None:
        while True:
            try:
                msg = self._conn.recv()
            except (EOFError, OSError):
                return
            if msg[0] == "frame":
                try:
                    self._on_frame(msg[1], msg[2], msg[3])
                except Exception:
                    log.exception("publishing a camera frame failed")
            elif msg[0] == "failed":
                log.warning("the camera could not render a frame: %s", msg[1])
            with self._lock:
                self._busy = False

    def request(self, world, pan: float) -> bool:
        """Post the world's state for one frame; False (nothing posted) while the last one renders."""
        with self._lock:
            if self._busy or not self._proc.is_alive():
                return False
            self._busy = True
        try:
            self._conn.send(("render", mirror_state(world, self._joints), pan, time.time()))
        except (OSError, ValueError):
            return False
        return True

    def close(self) -> None:
        try:
            self._conn.send(("stop",))
        except (OSError, ValueError):
            pass
        self._proc.join(timeout=10)
        if self._proc.is_alive():
            self._proc.terminate()
            self._proc.join(timeout=5)
        self._conn.close()
