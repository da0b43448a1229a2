"""Risotto's task level on held-out data: a bounded parent set against the combined situation feature.

    python bench/heldout_risotto.py [--library DIR] [--heldout DIR]

Records (or reads) the twelve scripted instructors and the held-out demonstrations of
tests/decision/data/risotto_waits.jsonl, then for three ways of learning the task level counts,
at every task-level decision of (a) the training demonstrations, (b) each instructor left out in
turn (trained on the other eleven) and (c) the held-out demonstrations: right, wrong, a tie (asks),
unknown (asks). Each test demonstration is rewritten with the learned subtasks first, so the
task level is judged on the decisions it has to make. docs/hierarchy.md quotes the result.
"""

from __future__ import annotations

import argparse
import collections
import json
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from executive.decision import learn_hierarchy as LH, learn_policy  # noqa: E402
from executive.decision.demonstration import as_demonstrations  # noqa: E402
from executive.memory import Library  # noqa: E402
from executive.session.learning import demonstrations  # noqa: E402

HELD_OUT = ROOT / "tests" / "decision" / "data" / "risotto_waits.jsonl"


def record_heldout(path: str) -> None:
    from executive.hw.world import World
    from executive.scenario import load_scenario
    from executive.session.teaching import TeachingSession
    scenario = load_scenario("risotto")
    with Library(path) as lib:
        for line in HELD_OUT.read_text().splitlines():
            script = json.loads(line)
            with World(scenario) as world:
                s = TeachingSession(world, lib, task="risotto", instructor=script["instructor"], scenario="risotto")
                s.start()
                for text in script["instructions"]:
                    if text != "done":
                        s.command(text)
                s.finish()


def load(path: str):
    with Library(path) as lib:
        return demonstrations(lib, "risotto")


def task_rows(policy, demo):
    seg = LH._segment(as_demonstrations([demo]), "risotto", policy.library(), 2, 4, 0.1, False)
    return seg.top[0]


def evaluate(policy, demo) -> collections.Counter:
    c: collections.Counter = collections.Counter()
    for state, option in task_rows(policy, demo):
        dec = policy.diagrams[policy.task].decide(policy.view(policy.task, state))
        if dec.kind == "unknown_state":
            c["unknown"] += 1
        elif dec.kind == "ambiguous":
            c["tie"] += 1
        else:
            c["right" if dec.option == option else "wrong"] += 1
    return c


EVERY = lambda rows, feats: tuple(f for f in feats if len({repr(s.get(f)) for s, _o, _w in rows}) > 1)  # noqa: E731
FEWEST = LH._situation


def learn(ds, variant):
    saved = (LH._unreproduced, LH._situation)
    if variant is None:
        LH._unreproduced = lambda d, rows: 0.0  # never add the combined feature
    else:
        LH._situation = variant
    try:
        return learn_policy(ds, task="risotto")
    finally:
        LH._unreproduced, LH._situation = saved


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--library", help="library with the twelve instructors (default: record them, ~2 min)")
    ap.add_argument("--heldout", help="library with the held-out demonstrations (default: record them)")
    args = ap.parse_args()
    if args.library is None:
        from studies import risotto_instructors
        args.library = tempfile.mkdtemp(prefix="heldout-train-")
        risotto_instructors.record(args.library)
    if args.heldout is None:
        args.heldout = tempfile.mkdtemp(prefix="heldout-test-")
        record_heldout(args.heldout)
    train, held = load(args.library), load(args.heldout)
    print("| task level | training | leave one instructor out | held-out |\n|---|---|---|---|")
    for variant, label in ((None, "8 parents, no combined feature"), (EVERY, "combined feature, every varying feature"),
                           (FEWEST, "combined feature, fewest reproducing features")):
        p = learn(train, variant)
        tr = sum((evaluate(p, d) for d in train), collections.Counter())
        ho = sum((evaluate(p, d) for d in held), collections.Counter())
        loo: collections.Counter = collections.Counter()
        for i in range(len(train)):
            loo += evaluate(learn(train[:i] + train[i + 1:], variant), train[i])
        print(f"| {label} | {dict(tr)} | {dict(loo)} | {dict(ho)} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
