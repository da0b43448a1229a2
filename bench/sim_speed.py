"""How fast the simulator replays whole demonstrations, per world (what `executive demonstrate` does).

Each row builds a fresh World (PyBullet start-up included), runs the script through a
TeachingSession without a library, and reports wall and simulated seconds, and how much of the
wall time per instruction went into planning its motion (IK, collision checks, path search); CPU
seconds beside wall seconds, because on a shared machine the wall clock also counts others' work. Run:

    python bench/sim_speed.py [--repeat N]

Targets: a whole risotto demonstration replays in under 60 s (the first issue), the seed's whole
risotto in under 10 s with collision-free planning (issue 10).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # studies/ lives at the repository root

from executive.hw.world import World  # noqa: E402
from executive.scenario import load_scenario  # noqa: E402
from executive.session.teaching import TeachingSession  # noqa: E402
from studies import risotto, table_setting  # noqa: E402
from studies.hanoi_instructions import solving_script  # noqa: E402
from studies.natural import natural_risotto  # noqa: E402

from plan_timer import timing_planning  # noqa: E402


def box_sorting_sheet_1() -> list[str]:
    goal = load_scenario("box_sorting").goal("sheet 1").on
    return [t for box, bin_name in goal.items() for t in (f"pick up {box}", f"put {box} in {bin_name}")]


CASES = [
    ("hanoi", "hanoi", "optimal from LLL (7 moves)", lambda: solving_script("LLL")),
    ("box_sorting", "box_sorting", "kit sheet 1", box_sorting_sheet_1),
    ("risotto", "risotto", "whole recipe, Figure 6.10 order", risotto.figure_6_10),
    ("risotto", "risotto", "as a new user writes it (issue 10)", natural_risotto),
    ("table_setting", "table_setting", "all of a kind first", table_setting.all_of_a_kind_first),
    ("table_setting", "table_setting", "place by place", table_setting.place_by_place),
]


def replay(scenario_name: str, instructions: list[str]) -> dict:
    t0, c0 = time.perf_counter(), time.process_time()
    scenario = load_scenario(scenario_name)
    world = World(scenario)
    try:
        session = TeachingSession(world, None, task=scenario_name, instructor="bench", scenario=scenario_name)
        session.start()
        t1 = time.perf_counter()
        with timing_planning() as plans:
            statuses = [session.command(text).status for text in instructions]
        session.finish()
        t2 = time.perf_counter()
        return {"n": len(instructions), "total": t2 - t0, "cpu": time.process_time() - c0, "startup": t1 - t0, "run": t2 - t1,
                "plan": sum(s for _, s, _ in plans) / max(len(instructions), 1),
                "sim": world.sim_time, "goal": world.goal_reached(),
                "ok": sum(1 for s in statuses if s == "success")}
    finally:
        world.close()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=1, help="runs per row; the median is reported")
    args = ap.parse_args()
    header = (f"{'scenario':<14} {'script':<36} {'instr':>5} {'ok':>4} {'goal':>5} {'wall s':>7} {'cpu s':>6} "
              f"{'start s':>7} {'s/instr':>8} {'plan ms/instr':>13} {'sim s':>7} {'sim/wall':>8}")
    print(header)
    print("-" * len(header))
    for name, scenario, label, make in CASES:
        runs = [replay(scenario, make()) for _ in range(max(1, args.repeat))]
        r = sorted(runs, key=lambda x: x["total"])[len(runs) // 2]
        per = statistics.median(x["run"] / max(x["n"], 1) for x in runs)
        plan = statistics.median(x["plan"] for x in runs) * 1000
        print(f"{name:<14} {label:<36} {r['n']:>5} {r['ok']:>4} {str(r['goal']):>5} {r['total']:>7.2f} {r['cpu']:>6.2f} "
              f"{r['startup']:>7.2f} {per:>8.4f} {plan:>13.1f} {r['sim']:>7.0f} {r['sim'] / r['total']:>8.1f}")


if __name__ == "__main__":
    main()
