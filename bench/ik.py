"""Arm IK benchmark: solve time and top-down coverage of the table region, per arm and torso height.

    python bench/ik.py [--n 6] [--json]

Region (the brief's): 0.45–0.80 m ahead of the base centre, ±0.35 m lateral, 0.02–0.25 m above a
0.75 m table top. Each solve starts from the home pose. The descent figures are for a vertical
Cartesian path in 20 slices from 0.20 m down to 0.02 m above the table at each (x, y) of the grid
(each slice solved from the previous one): time, and the share of points where the near arm made it.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
import pybullet as p

from executive.hw.pr2 import PR2


def grid(n: int) -> np.ndarray:
    return np.array([(x, y, z) for x in np.linspace(0.45, 0.80, n) for y in np.linspace(-0.35, 0.35, n)
                     for z in np.linspace(0.77, 1.00, 4)])


def run(n: int, torsos: list[float]) -> dict:
    cid = p.connect(p.DIRECT)
    t0 = time.perf_counter()
    robot = PR2(cid)
    load = time.perf_counter() - t0
    targets = grid(n)
    out = {"load_s": load, "targets": len(targets), "torso": {}}
    for torso in torsos:
        robot.set_torso(torso)
        times, paths, row = [], [], {}
        near_ok = all_ok = 0
        for arm in robot.ARMS:
            ok = 0
            for t in targets:
                robot.home()
                s = time.perf_counter()
                q = robot.solve_ik(arm, t)
                times.append(time.perf_counter() - s)
                if q is None:
                    continue
                ok += 1
                all_ok += 1
                near_ok += (arm == "left") == (t[1] >= 0)
            row[arm] = ok / len(targets)
            if torso == torsos[0]:
                for x, y, _ in targets[::4]:
                    if (arm == "left") != (y >= 0):
                        continue
                    robot.home()
                    s = time.perf_counter()
                    path = robot.cartesian_path(arm, (x, y, 0.95), (x, y, 0.77), 20)
                    paths.append((time.perf_counter() - s, path is not None))
        row["near_arm"] = near_ok / len(targets)
        row["far_arm"] = (all_ok - near_ok) / len(targets)
        row["solve_ms_median"] = 1e3 * float(np.median(times))
        row["solve_ms_p99"] = 1e3 * float(np.percentile(times, 99))
        if paths:
            row["descent_ms_median"] = 1e3 * float(np.median([d for d, _ in paths]))
            row["descent_ok"] = float(np.mean([ok for _, ok in paths]))
        out["torso"][torso] = row
    p.disconnect(cid)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=6, help="grid points per horizontal axis (×4 heights)")
    ap.add_argument("--torso", type=float, nargs="*", default=[0.2, 0.0, 0.1, 0.31])
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    res = run(args.n, args.torso)
    if args.json:
        print(json.dumps(res, indent=2))
        return
    print(f"model load {res['load_s'] * 1e3:.1f} ms; {res['targets']} targets per arm")
    print("torso  left   right  near-arm  far-arm  solve median/p99 ms  descent median ms (ok)")
    for torso, r in res["torso"].items():
        descent = (f"{r['descent_ms_median']:.1f} ({r['descent_ok']:.0%})"
                   if "descent_ms_median" in r else "-")
        print(f"{torso:5.2f}  {r['left']:5.0%}  {r['right']:5.0%}  {r['near_arm']:7.0%}  {r['far_arm']:6.0%}"
              f"   {r['solve_ms_median']:6.2f} / {r['solve_ms_p99']:5.2f}        {descent}")


if __name__ == "__main__":
    main()
