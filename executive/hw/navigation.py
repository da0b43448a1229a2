"""Base routes between stations: straight when clear, else through the scenario's waypoints.

The PR2's base is holonomic, so a route is a list of straight segments at a fixed heading; it turns
in place only at a waypoint (open floor, checked to have room for the turning footprint), never at
a station beside a table. Clearance is judged in 2-D against floor-standing fixtures with the base's
collision square (plus a margin, more for tall fixtures the arms could brush); the motion itself
still checks every slice for real collisions in PyBullet.
"""

from __future__ import annotations

import heapq
import math

import numpy as np
import pybullet as p

from executive.hw.pr2_model import BASE_COLLISION_SIZE

MARGIN = 0.02
TALL = 1.0  # m: fixtures at least this tall get the arms' margin too
ARM_MARGIN = 0.2
SAMPLE = 0.05  # m between checked poses along a segment
Pose = tuple[float, float, float]


class NoRoute(Exception):
    """No collision-free route; the message names the goal."""


def _obstacles(world) -> list[tuple[float, float, float, float, float]]:
    """(cx, cy, half x, half y, extra margin) of every fixture standing on the floor."""
    out = []
    for fb in world.fixtures.values():
        if fb.spec.on is not None:
            continue
        tall = fb.spec.size[2] >= TALL
        out.append((*fb.spec.position, fb.half_x, fb.half_y, ARM_MARGIN if tall else 0.0))
        if fb.fridge is not None and fb.fridge.angle() > 0.05:  # a door standing open is in the way too
            lo, hi = p.getAABB(fb.body, fb.fridge.hinge, physicsClientId=world.client)
            out.append(((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (hi[0] - lo[0]) / 2, (hi[1] - lo[1]) / 2,
                        ARM_MARGIN))
    return out


def _square_hits_box(x: float, y: float, yaw: float, half: float, box) -> bool:
    """Separating-axis test: the robot's square (centre x, y, heading yaw) against an axis-aligned box."""
    cx, cy, hx, hy, extra = box
    hx, hy = hx + extra, hy + extra
    c, s = abs(math.cos(yaw)), abs(math.sin(yaw))
    # box axes (world x, y): the square's projected half extent is half * (|c| + |s|)
    reach = half * (c + s)
    if abs(x - cx) > hx + reach or abs(y - cy) > hy + reach:
        return False
    # square axes
    ux, uy = math.cos(yaw), math.sin(yaw)
    for ax, ay in ((ux, uy), (-uy, ux)):
        d = abs((cx - x) * ax + (cy - y) * ay)
        box_reach = hx * abs(ax) + hy * abs(ay)
        if d > half + box_reach:
            return False
    return True


def pose_clear(world, x: float, y: float, yaw: float, obstacles=None, margin: float = MARGIN) -> bool:
    half = BASE_COLLISION_SIZE / 2 + margin
    return not any(_square_hits_box(x, y, yaw, half, b) for b in (obstacles or _obstacles(world)))


def clear_behind(world, x: float, y: float, yaw: float) -> tuple[float, float, float] | None:
    """The pose (x, y, yaw), or as little behind it as the floor's clearance needs (up to 16 cm back,
    where what the station serves is still within the arms' reach), else as little to either side
    (up to 12 cm along the face: the counter's station beside the refrigerator's open door, found with
    'open the fridge', then 'move to counter'); None when none of those is clear."""
    c, s = math.cos(yaw), math.sin(yaw)
    for back, side in [(b, 0.0) for b in (0.0, 0.04, 0.08, 0.12, 0.16)] +             [(b, d) for d in (0.04, -0.04, 0.08, -0.08, 0.12, -0.12) for b in (0.0, 0.04, 0.08)]:
        px, py = x - back * c - side * s, y - back * s + side * c
        if pose_clear(world, px, py, yaw):
            return (px, py, yaw)
    return None


def in_the_way(world, x: float, y: float, yaw: float) -> list[str]:
    """What the base would touch standing at (x, y, yaw): fixtures by name, an open door as "the NAME's
    open door" (what a refusal says, so the instructor knows what to clear)."""
    half = BASE_COLLISION_SIZE / 2 + MARGIN
    out = []
    for fb in world.fixtures.values():
        if fb.spec.on is not None:
            continue
        extra = ARM_MARGIN if fb.spec.size[2] >= TALL else 0.0
        if _square_hits_box(x, y, yaw, half, (*fb.spec.position, fb.half_x, fb.half_y, extra)):
            out.append(f"the {fb.spec.name}")
        if fb.fridge is not None and fb.fridge.angle() > 0.05:
            lo, hi = p.getAABB(fb.body, fb.fridge.hinge, physicsClientId=world.client)
            box = ((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (hi[0] - lo[0]) / 2, (hi[1] - lo[1]) / 2, ARM_MARGIN)
            if _square_hits_box(x, y, yaw, half, box):
                out.append(f"the {fb.spec.name}'s open door (close {fb.spec.name} first)")
    return out


def turn_clear(world, x: float, y: float, obstacles=None) -> bool:
    """Room to turn in place: the square's circumscribed circle touches nothing."""
    r = (BASE_COLLISION_SIZE / 2 + MARGIN) * math.sqrt(2)
    for cx, cy, hx, hy, extra in obstacles or _obstacles(world):
        dx = max(abs(x - cx) - hx - extra, 0.0)
        dy = max(abs(y - cy) - hy - extra, 0.0)
        if math.hypot(dx, dy) < r:
            return False
    return True


def segment_clear(world, a, b, yaw: float, obstacles=None) -> bool:
    obstacles = obstacles or _obstacles(world)
    n = max(1, int(math.ceil(math.hypot(b[0] - a[0], b[1] - a[1]) / SAMPLE)))
    # the end points are stations or waypoints; near them (leaving or arriving at a table) the base may
    # come closer than MARGIN, elsewhere it keeps the margin
    length = math.hypot(b[0] - a[0], b[1] - a[1])
    for i in range(1, n):
        f = i / n
        near_end = min(f, 1 - f) * length < 0.15
        if not pose_clear(world, a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), yaw, obstacles,
                          margin=0.0 if near_end else MARGIN):
            return False
    return True


def route(world, start: Pose, goal: Pose) -> list[Pose]:
    """Poses to pass through after `start`, ending at `goal` (shortest over the waypoint graph)."""
    obstacles = _obstacles(world)
    same_yaw = abs(_wrap(goal[2] - start[2])) < 1e-6
    if same_yaw and segment_clear(world, start, goal, start[2], obstacles):
        return [goal]
    points = [(w.position[0], w.position[1]) for w in world.scenario.waypoints]
    turnable = [turn_clear(world, x, y, obstacles) for x, y in points]
    # nodes: 0 = start, 1 = goal, 2.. = waypoints; phase 0 = start heading, 1 = goal heading
    xy = [start[:2], goal[:2], *points]
    yaws = (start[2], goal[2])
    dist = {(0, 0): 0.0}
    prev: dict[tuple[int, int], tuple[int, int]] = {}
    heap = [(0.0, 0, 0)]
    cache: dict[tuple[int, int, int], bool] = {}

    def clear(i: int, j: int, phase: int) -> bool:
        key = (min(i, j), max(i, j), phase)
        if key not in cache:
            cache[key] = segment_clear(world, xy[i], xy[j], yaws[phase], obstacles)
        return cache[key]

    while heap:
        d, node, phase = heapq.heappop(heap)
        if d > dist.get((node, phase), math.inf):
            continue
        if node == 1 and (phase == 1 or same_yaw):
            break
        moves = []
        if phase == 0 and node >= 2 and turnable[node - 2]:
            moves.append((node, 1, 0.3))  # turning costs a little, like 0.3 m of driving
        for j in range(1, len(xy)):
            if j != node and clear(node, j, phase):
                moves.append((j, phase, math.hypot(xy[j][0] - xy[node][0], xy[j][1] - xy[node][1])))
        for j, ph, cost in moves:
            nd = d + cost
            if nd < dist.get((j, ph), math.inf) - 1e-12:
                dist[(j, ph)] = nd
                prev[(j, ph)] = (node, phase)
                heapq.heappush(heap, (nd, j, ph))
    end = (1, 1) if (1, 1) in dist else ((1, 0) if same_yaw and (1, 0) in dist else None)
    if end is None:
        raise NoRoute("no collision-free route for the base from where it stands")
    chain = [end]
    while chain[-1] != (0, 0):
        chain.append(prev[chain[-1]])
    chain.reverse()
    poses: list[Pose] = []
    for node, phase in chain[1:]:
        poses.append((float(xy[node][0]), float(xy[node][1]), float(yaws[phase])))
    poses[-1] = goal
    return poses


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def path_length(start: Pose, poses: list[Pose]) -> float:
    pts = np.array([start[:2]] + [p[:2] for p in poses])
    return float(np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1)))
