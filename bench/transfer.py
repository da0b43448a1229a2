"""Skill transfer and per-instructor policies in table setting (seed 6.4; issue 6 acceptance 3, 4).

1. Risotto demonstrated by three scripted cooks (risotto.ALLOWED) and learned: the library.
2. Each table-setting style taught by its scripted instructor without and with that library:
   instructions sent (a subtask call counts one), reduction, simulated and wall seconds.
3. Both styles demonstrated once, `learn_task`, then an autonomous run per instructor policy:
   outcome, steps, goal, whether the placement order and layout are the instructor's.

    python bench/transfer.py
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # studies/ lives at the repository root

from executive.hw.perception import perceive  # noqa: E402
from executive.hw.world import World  # noqa: E402
from executive.memory import Library  # noqa: E402
from executive.scenario import load_scenario  # noqa: E402
from executive.session.execution import ExecutionSession  # noqa: E402
from executive.session.learning import learn_task, load_policy  # noqa: E402
from studies import table_setting as ts  # noqa: E402
from studies import transfer  # noqa: E402


def transfer_table(library: Library) -> None:
    t0 = time.perf_counter()
    report = transfer.demonstrate_risotto(library)
    print(f"risotto library: {report.demonstrations} demonstrations, subtasks "
          f"{sorted(s.signature for s in report.policy.subtasks.values())} ({time.perf_counter() - t0:.1f} s)")
    print(f"{'style':<22} {'library':<8} {'plan':<14} {'instr':>5} {'calls':>5} {'bad':>4} {'goal':>5} "
          f"{'layout':>6} {'sim s':>7} {'wall s':>7}")
    for style in ts.SCRIPTS:
        rows = [transfer.teach_table(None, style, use_library=False),
                transfer.teach_table(library, style, use_library=True)]
        for r in rows:
            print(f"{style:<22} {'with' if r.with_library else 'without':<8} {r.plan:<14} {r.instructions:>5} "
                  f"{len(r.calls) + len(r.selected):>5} {r.bad:>4} {str(r.goal_reached):>5} {str(r.layout_ok):>6} "
                  f"{r.sim_time:>7.0f} {r.wall_time:>7.2f}")
        cut = 100.0 * (1 - rows[1].instructions / rows[0].instructions)
        print(f"{'':<22} reduction {cut:.1f}% ({rows[0].instructions} -> {rows[1].instructions}); "
              f"first calls {rows[1].calls[:2]}")


def _order(steps) -> list[tuple[str, int]]:
    out = []
    for s in steps:
        if s.result == "success" and s.instruction.startswith("put "):
            item = s.instruction[4:].split(" on ")[0].split(" left of ")[0].split(" right of ")[0]
            kind, i = item.rsplit(" ", 1)
            out.append((kind, int(i)))
    return out


def per_instructor(library: Library) -> None:
    t0 = time.perf_counter()
    names = transfer.demonstrate_styles(library)
    t1 = time.perf_counter()
    report = learn_task(library, "table_setting")
    t2 = time.perf_counter()
    print(f"table setting: {report.demonstrations} demonstrations ({t1 - t0:.1f} s), learned in {t2 - t1:.1f} s; "
          f"subtasks {sorted(s.signature for s in report.policy.subtasks.values())}; "
          f"task decides on {list(report.diagram.decision_parents)}")
    print(f"{'instructor':<22} {'outcome':<11} {'reason':<13} {'steps':>5} {'puts in order':>13} {'goal':>5} "
          f"{'layout':>6}  options")
    scenario = load_scenario("table_setting")
    for style, who in names.items():
        policy = load_policy(library, "table_setting", instructor=who)
        with World(scenario) as world:
            run = ExecutionSession(world, policy, None, task="table_setting", scenario="table_setting",
                                   instructor=who, max_steps=150)
            run.start()
            result = run.run()
            placed = _order(run.steps)
            in_order = sum(1 for a, b in zip(placed, ts.item_order(style)) if a == b)
            layout = {k: v for k, v in perceive(world).items() if k.endswith(" layout")}
            print(f"{who:<22} {result.outcome:<11} {str(result.reason):<13} {len(run.steps):>5} "
                  f"{in_order:>6} of {len(ts.item_order(style)):<4} {str(world.goal_reached()):>5} "
                  f"{str(layout == ts.expected_layout(style)):>6}  {list(result.options)}")


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        with Library(Path(tmp) / "transfer", durable=False) as library:
            transfer_table(library)
        with Library(Path(tmp) / "styles", durable=False) as library:
            per_instructor(library)


if __name__ == "__main__":
    main()
