"""Closed-form IK for one 7-DoF PR2 arm, in the arm's root frame (the shoulder pan joint's parent).

Why closed form rather than PyBullet's `calculateInverseKinematics`: the whole-body solver moves base,
torso and head and ignores limits, and a damped-least-squares loop costs tens of iterations per
target. The PR2 arm has a spherical wrist (forearm roll, wrist flex and wrist roll axes meet at the
wrist flex point), so for any shoulder pan angle the wrist point fixes the elbow, upper-arm roll and
shoulder lift in closed form (two roll branches), and the tool orientation fixes the three wrist
joints. The one redundant degree of freedom, the shoulder pan, is swept on a grid (plus a fine grid
around the seed), every candidate is kept only if all seven joints are within limits, and the one
closest to the seed wins. Seeded random pans are the restart when the grid finds nothing.
"""

from __future__ import annotations

import math

import numpy as np

from .pr2_model import FOREARM, SHOULDER_OFFSET, UPPER_ARM, WRIST_TO_TOOL

TWO_PI = 2.0 * math.pi
#: joint-distance weights: moving the big shoulder joints costs more than turning the wrist
WEIGHTS = np.array([1.0, 1.0, 0.8, 0.8, 0.4, 0.4, 0.2])
#: cost (rad²-equivalent) per metre that the elbow hangs below the lower of shoulder and wrist;
#: keeps the elbow up and out of a table's way when the seed does not decide
ELBOW_DROP_COST = 2.0


def _rz(a):
    c, s = np.cos(a), np.sin(a)
    z, o = np.zeros_like(a), np.ones_like(a)
    return np.stack([np.stack([c, -s, z], -1), np.stack([s, c, z], -1), np.stack([z, z, o], -1)], -2)


def _ry(a):
    c, s = np.cos(a), np.sin(a)
    z, o = np.zeros_like(a), np.ones_like(a)
    return np.stack([np.stack([c, z, s], -1), np.stack([z, o, z], -1), np.stack([-s, z, c], -1)], -2)


def _rx(a):
    c, s = np.cos(a), np.sin(a)
    z, o = np.zeros_like(a), np.ones_like(a)
    return np.stack([np.stack([o, z, z], -1), np.stack([z, c, -s], -1), np.stack([z, s, c], -1)], -2)


def fk(q) -> tuple[np.ndarray, np.ndarray]:
    """Tool frame (position, 3×3 rotation) in the arm root frame; the model's chain in numpy."""
    q = np.asarray(q, dtype=float)
    r = _rz(q[0])
    p = r @ np.array([SHOULDER_OFFSET, 0.0, 0.0])
    r = r @ _ry(q[1]) @ _rx(q[2])
    p = p + r @ np.array([UPPER_ARM, 0.0, 0.0])
    r = r @ _ry(q[3]) @ _rx(q[4])
    p = p + r @ np.array([FOREARM, 0.0, 0.0])
    r = r @ _ry(q[5]) @ _rx(q[6])
    return p + r @ np.array([WRIST_TO_TOOL, 0.0, 0.0]), r


def _wrap_near(x, ref):
    return x + TWO_PI * np.round((ref - x) / TWO_PI)


def candidates(pos, lo, hi, seed, pans, *, rot=None, approach=None) -> np.ndarray:
    """All in-limit solutions for the given shoulder pans, as an (n, 7) array (maybe empty).

    Exactly one of `rot` (3×3 tool orientation) or `approach` (unit tool x axis, roll free) is given.
    Continuous joints (infinite limits) come back wrapped to the nearest turn of the seed.
    """
    pos = np.asarray(pos, float)
    axis = rot[:, 0] if rot is not None else np.asarray(approach, float)
    w = pos - WRIST_TO_TOOL * axis                       # wrist flex point
    p = np.asarray(pans, float)
    p = p[(p >= lo[0]) & (p <= hi[0])]
    cp, sp = np.cos(p), np.sin(p)
    dx, dy, dz = w[0] - SHOULDER_OFFSET * cp, w[1] - SHOULDER_OFFSET * sp, np.full_like(p, w[2])
    vx, vy, vz = cp * dx + sp * dy, -sp * dx + cp * dy, dz
    cos_e = (vx * vx + vy * vy + vz * vz - UPPER_ARM ** 2 - FOREARM ** 2) / (2 * UPPER_ARM * FOREARM)
    ok = np.abs(cos_e) <= 1.0
    e = -np.arccos(np.clip(cos_e, -1.0, 1.0))
    ok &= (e >= lo[3]) & (e <= hi[3])
    a = UPPER_ARM + FOREARM * np.cos(e)
    b = -FOREARM * np.sin(e)
    sr = np.where(b > 1e-9, -vy / np.where(b > 1e-9, b, 1.0), 0.0)
    ok &= np.abs(sr) <= 1.0
    r1 = np.arcsin(np.clip(sr, -1.0, 1.0))
    branches = [r1, math.pi - r1, r1 - TWO_PI, r1 + TWO_PI, math.pi - r1 - TWO_PI]
    P, L, R, E = [], [], [], []
    for r in branches:
        c = b * np.cos(r)
        lift = np.arctan2(c, a) + np.arctan2(-vz, vx)
        lift = (lift + math.pi) % TWO_PI - math.pi
        good = ok & (r >= lo[2]) & (r <= hi[2]) & (lift >= lo[1]) & (lift <= hi[1])
        P.append(p[good]); L.append(lift[good]); R.append(r[good]); E.append(e[good])
    p, lift, r, e = (np.concatenate(x) for x in (P, L, R, E))
    if p.size == 0:
        return np.zeros((0, 7))
    r4 = _rz(p) @ _ry(lift) @ _rx(r) @ _ry(e)             # forearm frame before forearm roll
    if rot is not None:
        m = np.einsum("nji,jk->nik", r4, rot)             # r4ᵀ · rot = Rx(fr) Ry(wf) Rx(wr)
        wf = -np.arccos(np.clip(m[:, 0, 0], -1.0, 1.0))
        sw = np.sin(wf)
        safe = np.where(np.abs(sw) > 1e-9, sw, -1.0)
        fr = np.where(np.abs(sw) > 1e-9, np.arctan2(m[:, 1, 0] / safe, -m[:, 2, 0] / safe), seed[4])
        # at wf = 0 only fr + wr is defined: keep the seed's forearm roll
        wr = np.where(np.abs(sw) > 1e-9, np.arctan2(m[:, 0, 1] / safe, m[:, 0, 2] / safe),
                      np.arctan2(m[:, 2, 1], m[:, 1, 1]) - seed[4])
    else:
        d = np.einsum("nji,j->ni", r4, axis)
        wf = -np.arccos(np.clip(d[:, 0], -1.0, 1.0))
        sw = np.sin(wf)
        safe = np.where(np.abs(sw) > 1e-9, sw, -1.0)
        fr = np.where(np.abs(sw) > 1e-9, np.arctan2(d[:, 1] / safe, -d[:, 2] / safe), seed[4])
        wr = np.full_like(wf, seed[6])
    q = np.stack([p, lift, r, e, fr, wf, wr], axis=1)
    for j in (4, 6):
        if math.isinf(lo[j]) and math.isinf(hi[j]):
            q[:, j] = _wrap_near(q[:, j], seed[j])
    good = np.all((q >= np.asarray(lo) - 1e-9) & (q <= np.asarray(hi) + 1e-9), axis=1)
    return np.clip(q[good], lo, hi)


def costs(q: np.ndarray, seed: np.ndarray, elbow_weight: float = ELBOW_DROP_COST) -> np.ndarray:
    """Joint motion from the seed, plus how far the elbow hangs (root frame z up)."""
    dq = q - seed
    cost = (WEIGHTS * dq * dq).sum(axis=1)
    if elbow_weight:
        elbow_z = -UPPER_ARM * np.sin(q[:, 1])
        wrist_z = elbow_z + FOREARM * _forearm_z(q)
        drop = np.maximum(0.0, np.minimum(0.0, wrist_z) - elbow_z)
        cost = cost + elbow_weight * drop
    return cost


def _forearm_z(q):
    """z of the forearm direction Ry(lift)·Rx(roll)·Ry(elbow)·e_x."""
    l, r, e = q[:, 1], q[:, 2], q[:, 3]
    return -np.cos(e) * np.sin(l) - np.sin(e) * np.cos(r) * np.cos(l)


def solve(pos, lo, hi, seed, rng: np.random.Generator, *, rot=None, approach=None,
          elbow_weight: float = ELBOW_DROP_COST, grid: int = 301, restarts: int = 2,
          limit: int = 8, local_first: bool = False) -> np.ndarray:
    """Up to `limit` solutions, best first (by `costs`); empty when none was found.

    `local_first` looks only near the seed's shoulder pan before sweeping the whole range: right for
    small steps along a path, where the nearest solution is always close to the seed.

    The pan grid is the first attempt; each restart adds seeded random pans, which matters only for
    targets whose feasible pan window is narrower than the grid step.
    """
    seed = np.asarray(seed, float)
    lo_p, hi_p = lo[0], hi[0]
    near = np.clip(seed[0] + np.linspace(-0.15, 0.15, 61), lo_p, hi_p)
    sols = np.zeros((0, 7))
    if local_first:
        sols = candidates(pos, lo, hi, seed, near, rot=rot, approach=approach)
    if not len(sols):
        pans = np.concatenate([np.linspace(lo_p, hi_p, grid), near])
        sols = candidates(pos, lo, hi, seed, pans, rot=rot, approach=approach)
    for _ in range(restarts):
        if len(sols):
            break
        sols = candidates(pos, lo, hi, seed, rng.uniform(lo_p, hi_p, 4 * grid), rot=rot,
                          approach=approach)
    if not len(sols):
        return sols
    order = np.argsort(costs(sols, seed, elbow_weight), kind="stable")[:limit]
    return sols[order]
