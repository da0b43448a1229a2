"""Motion planning cost: planning time per motion (median, p99) and path length against the straight
line, per world, in one table. Run:

    python bench/planning.py [--examples N]

Workloads, each on a fresh World through a TeachingSession (what `executive demonstrate` does):
the issue's natural risotto script (studies/natural.py), the Figure 6.10 script, a Hanoi solution,
box sorting's kit sheet, table setting place by place. "median/p99 ms" is the CPU time of one skill's
planning (IK, every leg's collision check, any RRT-Connect search) — one motion per instruction.
The leg rows break it down: `arm` joint-space legs (straight when free, searched when not),
`cartesian` legs (checked only), `base` routes (checked only); "length ratio" is the planned joint
path length over the straight line's (1.00: the straight line was free). Target: median < 50 ms.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # studies/ lives at the repository root
sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np  # noqa: E402

from executive.hw import planning  # noqa: E402
from executive.hw.world import World  # noqa: E402
from executive.scenario import load_scenario  # noqa: E402
from executive.session.teaching import TeachingSession  # noqa: E402
from plan_timer import timing_planning  # noqa: E402
from sim_speed import box_sorting_sheet_1  # noqa: E402
from studies import risotto, table_setting  # noqa: E402
from studies.hanoi_instructions import solving_script  # noqa: E402
from studies.natural import natural_risotto  # noqa: E402

CASES = [
    ("hanoi", "optimal from LLL", lambda: solving_script("LLL")),
    ("box_sorting", "kit sheet 1", box_sorting_sheet_1),
    ("risotto", "Figure 6.10 order", risotto.figure_6_10),
    ("risotto", "natural (issue 10)", natural_risotto),
    ("table_setting", "place by place", table_setting.place_by_place),
]


def run(scenario: str, script: list[str]) -> tuple[list[tuple[str, float]], list, float, int]:
    world = World(load_scenario(scenario))
    planning.STATS.legs.clear()
    planning.STATS.enabled = True
    try:
        session = TeachingSession(world, None, task=scenario, instructor="bench", scenario=scenario)
        session.start()
        cpu = time.process_time()
        with timing_planning() as plans:
            ok = sum(session.command(t).status == "success" for t in script)
        return plans, list(planning.STATS.legs), time.process_time() - cpu, ok
    finally:
        planning.STATS.enabled = False
        world.close()


def _ms(xs: list[float], q: float) -> float:
    return float(np.percentile(np.array(xs) * 1000, q)) if xs else float("nan")


def main() -> None:
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args()
    head = (f"{'world':<14} {'script':<20} {'rows':<14} {'n':>5} {'ok':>4} {'median ms':>9} {'p99 ms':>8} "
            f"{'wall med':>9} {'searched':>8} {'length ratio':>12} {'cpu s':>6}")
    print(head)
    print("-" * len(head))
    every: list[float] = []
    every_wall: list[float] = []
    for scenario, label, make in CASES:
        script = make()
        plans, legs, cpu, ok = run(scenario, script)
        times = [c for _, _, c in plans]
        walls = [w for _, w, _ in plans]
        every += times
        every_wall += walls
        print(f"{scenario:<14} {label:<20} {'motions':<14} {len(times):>5} {ok:>4} {_ms(times, 50):>9.1f} "
              f"{_ms(times, 99):>8.1f} {_ms(walls, 50):>9.1f} {'':>8} {'':>12} {cpu:>6.2f}")
        for kind in ("arm", "cartesian", "base"):
            rows = [leg for leg in legs if leg[0] == kind]
            if not rows:
                continue
            searched = sum(1 for leg in rows if leg[4])
            ratios = [leg[2] / leg[3] for leg in rows if leg[3] > 1e-9]
            ratio = statistics.mean(ratios) if ratios else 1.0
            sratios = [leg[2] / leg[3] for leg in rows if leg[4] and leg[3] > 1e-9]
            shown = f"{ratio:.2f}" + (f" ({statistics.mean(sratios):.2f})" if sratios else "")
            print(f"{'':<14} {'':<20} {kind + ' legs':<14} {len(rows):>5} {'':>4} "
                  f"{_ms([leg[1] for leg in rows], 50):>9.2f} {_ms([leg[1] for leg in rows], 99):>8.2f} "
                  f"{'':>9} {searched:>8} {shown:>12} {'':>6}")
    print("-" * len(head))
    print(f"{'all':<14} {'':<20} {'motions':<14} {len(every):>5} {'':>4} {_ms(every, 50):>9.1f} {_ms(every, 99):>8.1f} "
          f"{_ms(every_wall, 50):>9.1f}")
    print("median/p99 ms: CPU time of this process (the shared machine's other work left out); wall med: wall clock")
    print("length ratio: mean planned / straight-line joint path; in brackets: the searched legs only")


if __name__ == "__main__":
    main()
