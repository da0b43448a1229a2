"""Risotto learned from many instructors and executed with corrections (issue 6 acceptance 2, seed 6.3.2).

    python bench/risotto_learning.py [--library DIR] [--quick]

Records the twelve scripted instructors (studies.risotto_instructors) in a fresh
library, learns as `executive learn risotto` does (`learn_task`: the shared policy and one per
instructor; `--quick`: the shared one only), then for the shared policy and for each
instructor's own policy: one autonomous run with the recipe corrector answering every help
request and replacing every wrong step (stored on-line as the daemon stores it), and a second run
of the stored policy. The seed needed 21 corrections before a correct run.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from executive.decision import learn_policy  # noqa: E402
from executive.hw.world import World  # noqa: E402
from executive.memory import Library  # noqa: E402
from executive.scenario import load_scenario  # noqa: E402
from executive.session.execution import ExecutionSession  # noqa: E402
from executive.session.learning import demonstrations, learn_task, load_policy, saver  # noqa: E402
from studies import risotto_instructors as RI  # noqa: E402
from studies.risotto_corrector import corrected_run  # noqa: E402


def run(scenario, policy, library, instructor=None) -> tuple[dict, float, float]:
    t0 = time.time()
    with World(scenario) as world:
        on_update = saver(library, "risotto", policy, instructor=instructor) if library is not None else None
        session = ExecutionSession(world, policy, library, task="risotto", scenario="risotto", wait_for_help=True,
                                   max_steps=400, on_diagram_update=on_update)
        session.start()
        result = corrected_run(session)
        sim = world.sim_time
    return result, time.time() - t0, sim


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--library", help="library directory (default: a fresh temporary one)")
    ap.add_argument("--quick", action="store_true", help="learn the shared policy only (no per-instructor ones)")
    args = ap.parse_args()
    path = args.library or tempfile.mkdtemp(prefix="risotto-bench-")
    scenario = load_scenario("risotto")

    t0 = time.time()
    summaries = RI.record(path)
    t_record = time.time() - t0
    sizes = [s["instructions"] for s in summaries]
    print(f"instructors: {len(summaries)}  demonstrations: {len(summaries)}  instructions per demonstration: "
          f"{min(sizes)}-{max(sizes)} (mean {sum(sizes) / len(sizes):.0f})  all reach the goal: "
          f"{all(s['goal_reached'] for s in summaries)}  recording: {t_record:.1f} s")

    with Library(path) as lib:
        t0 = time.time()
        if args.quick:
            shared = learn_policy(demonstrations(lib, "risotto"), task="risotto")
            lib.save_diagram("risotto", shared.to_json(), meta={"format": "hierarchical"})
            who = []
        else:
            report = learn_task(lib, "risotto")
            shared = report.policy
            who = sorted(report.instructors)
        t_learn = time.time() - t0
    print(f"learning: {t_learn:.1f} s ({'shared policy only' if args.quick else f'shared + {len(who)} per-instructor policies'})")
    print("subtasks found:")
    for st in sorted(shared.subtasks.values(), key=lambda s: (len(s.flat), s.name)):
        print(f"  {st.signature:32s} = {', '.join(st.template)}")
    print(f"task diagram: {len(shared.diagrams['risotto'].options)} options, decision parents "
          f"{list(shared.diagrams['risotto'].decision_parents)}")

    rows = [("shared", None)] + [(w, w) for w in who]
    print()
    print(f"{'policy':8s} {'1st run':>8s} {'goal':>5s} {'steps':>6s} {'wall s':>7s} {'sim min':>8s}   "
          f"{'2nd run':>8s} {'goal':>5s} {'wall s':>7s}   corrections in the first run")
    total = 0
    for label, instructor in rows:
        with Library(path) as lib:
            policy = load_policy(lib, "risotto", instructor=instructor)
            first, wall1, sim1 = run(scenario, policy, lib, instructor)
            stored = load_policy(lib, "risotto", instructor=instructor)
        second, wall2, _ = run(scenario, stored, None)
        total += len(first["corrections"])
        fixes = "; ".join(f"{c.get('wrong', c.get('reason'))} -> {c['answer']}" for c in first["corrections"]) or "-"
        print(f"{label:8s} {len(first['corrections']):8d} {str(first['goal_reached']):>5s} {first['steps']:6d} "
              f"{wall1:7.1f} {sim1 / 60:8.1f}   {len(second['corrections']):8d} {str(second['goal_reached']):>5s} "
              f"{wall2:7.1f}   {fixes}")
    print(f"\ncorrections over {len(rows)} policies: {total} (seed: 21 before a correct run); library {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
