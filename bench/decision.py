"""Benchmark of the decision layer against pyAgrum and pgmpy, measured in one run.

Prints one table (acceptance 8 of issue 3, acceptance 3 of issue 11): decision latency with full
evidence and with one decision parent missing, ours and pyAgrum's (ID built once; per query
setEvidence + makeInference + optimalDecision); structure learning time and BIC (natural log,
scored by the same function on the same data) for ours, pyAgrum greedy hill climbing and pgmpy
HillClimbSearch; the time of one on-line correction; risotto: every policy of twelve
instructors learned from scratch, and one more demonstration added to a learned library.

Learning times are CPU seconds of this process (`time.process_time`, best of --repeat), so the
other jobs of a shared machine do not distort the comparison; wall seconds are printed beside
them. pyAgrum runs with one thread (its default uses every core, which on a loaded two-core
machine only adds contention to its wall time and CPU to its process time).

Run: python bench/decision.py [--queries N] [--repeat N] [--risotto-library DIR | --no-risotto]
(without a library the twelve risotto instructors are first recorded in the simulator, ~2 min).
"""

from __future__ import annotations

import argparse
import logging
import os
import statistics
import sys
import tempfile
import time
import warnings

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from executive.decision import InfluenceDiagram, learn, learn_policy, structure_score  # noqa: E402
from executive.decision.learn_hierarchy import clear_cache  # noqa: E402
from studies import hanoi  # noqa: E402


def synthetic_rows(seed: int = 0, n_features: int = 9, n: int = 2000):
    """A random 9-feature network plus the decision (10 variables), sampled n times."""
    rng = np.random.default_rng(seed)
    names = [f"x{i}" for i in range(n_features)]
    domains = {f: [f"v{j}" for j in range(int(rng.integers(2, 4)))] for f in names}
    parents, counts = {}, {}
    for i, f in enumerate(names):
        k = int(rng.integers(0, min(i, 2) + 1))
        parents[f] = sorted(rng.choice(names[:i], size=k, replace=False).tolist()) if k else []
        shape = tuple(len(domains[p]) for p in parents[f]) + (len(domains[f]),)
        counts[f] = rng.gamma(0.6, 5.0, size=shape)
    dps = sorted(rng.choice(names, size=3, replace=False).tolist())
    options = ["move to A", "pick up A", "done"]
    dcounts = rng.gamma(0.4, 5.0, size=tuple(len(domains[p]) for p in dps) + (3,))
    src = InfluenceDiagram(features=names, domains=domains, options=options, parents=parents,
                           counts=counts, decision_parents=dps, decision_counts=dcounts, prior=0.1)
    return [(s, o) for s, o in src.sample(n, seed=seed) if o is not None]


def percentiles(xs):
    xs = sorted(xs)
    return statistics.median(xs), xs[min(len(xs) - 1, int(0.99 * len(xs)))]


def pyagrum_id(diagram, informational):
    import pyagrum as gum
    fd, path = tempfile.mkstemp(suffix=".bifxml")
    with os.fdopen(fd, "w") as fh:
        fh.write(diagram.to_bifxml(informational=informational))
    try:
        return gum.loadID(path)
    finally:
        os.unlink(path)


def latency(diagram, states, drop):
    import pyagrum as gum
    out = {}
    for label, informational, ev_of in (
        ("full evidence", True, lambda s: s),
        ("one feature missing", False, lambda s: {k: v for k, v in s.items() if k != drop}),
    ):
        evs = [ev_of(s) for s in states]
        ours = []
        for e in evs:
            t = time.perf_counter()
            diagram.decide(e)
            ours.append(time.perf_counter() - t)
        pid = pyagrum_id(diagram, informational)
        ie = gum.ShaferShenoyLIMIDInference(pid)
        theirs = []
        for e in evs:
            se = {k: str(v) for k, v in e.items() if k in diagram.features}
            t = time.perf_counter()
            ie.setEvidence(se)
            ie.makeInference()
            ie.optimalDecision("action")
            theirs.append(time.perf_counter() - t)
        out[label] = (percentiles(ours), percentiles(theirs))
    return out


def frame(rows):
    import pandas as pd
    return pd.DataFrame([{**{k: str(v) for k, v in s.items()}, "action": o} for s, o in rows])


def timed(fn, repeat):
    """(result, best CPU seconds, wall seconds of that run) over `repeat` runs."""
    best = None
    for _ in range(repeat):
        t, w = time.process_time(), time.perf_counter()
        out = fn()
        cpu, wall = time.process_time() - t, time.perf_counter() - w
        if best is None or cpu < best[1]:
            best = (out, cpu, wall)
    return best


def structures(rows, max_parents, repeat=3):
    import pyagrum as gum
    results = {}
    features = sorted({k for s, _ in rows for k in s})

    def score(parents, dps):
        return structure_score(rows, {f: parents.get(f, []) for f in features}, dps)

    for label, reproduce in (("ours (reproduction-constrained)", True), ("ours (plain BIC)", False)):
        d, cpu, wall = timed(lambda: learn(rows, max_parents=max_parents, reproduce=reproduce), repeat)
        results[label] = (cpu, wall, score({f: d.parents(f) for f in features}, d.decision_parents))

    df = frame(rows)

    def agrum():
        learner = gum.BNLearner(df)
        learner.setNumberOfThreads(1)
        learner.useScoreBIC()
        learner.useNoPrior()
        learner.useGreedyHillClimbing()
        learner.setMaxIndegree(max_parents)
        for f in features:
            learner.addForbiddenArc("action", f)
        dag = learner.learnDAG()
        return {learner.nameFromId(n): [learner.nameFromId(p) for p in dag.parents(n)] for n in dag.nodes()}

    pp, cpu, wall = timed(agrum, repeat)
    results["pyAgrum greedy hill climbing"] = (cpu, wall, score(pp, pp["action"]))

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        logging.getLogger("pgmpy").setLevel(logging.ERROR)
        from pgmpy.causal_discovery import ExpertKnowledge
        from pgmpy.estimators import HillClimbSearch

        def pgm():
            ek = ExpertKnowledge(forbidden_edges=[("action", f) for f in features])
            dag = HillClimbSearch(df).estimate(scoring_method="bic-d", max_indegree=max_parents,
                                               expert_knowledge=ek, show_progress=False)
            return {n: list(dag.get_parents(n)) for n in dag.nodes()}

        pp, cpu, wall = timed(pgm, 1)
    results["pgmpy HillClimbSearch"] = (cpu, wall, score(pp, pp.get("action", [])))
    return results


def risotto_demonstrations(library_dir):
    """The twelve scripted instructors' risotto demonstrations as the learner takes them."""
    from executive.memory import Library
    from executive.session.learning import demonstrations
    if library_dir is None:
        from studies import risotto_instructors
        library_dir = tempfile.mkdtemp(prefix="bench-risotto-")
        risotto_instructors.record(library_dir)
    with Library(library_dir) as lib:
        return demonstrations(lib, "risotto")


def risotto_learning(demos, repeat):
    """(label, CPU s, wall s, what) rows: all policies from scratch; one demonstration added."""
    who = sorted({d["instructor"] for d in demos})

    def everything(ds):
        out = [learn_policy(ds, task="risotto")]
        return out + [learn_policy(ds, task="risotto", instructor=w) for w in sorted({d["instructor"] for d in ds})]

    def scratch():
        clear_cache()
        return everything(demos)

    pols, cpu, wall = timed(scratch, repeat)
    rows = [("risotto, 12 instructors: every policy from scratch (shared + 12 own)", cpu, wall,
             f"{len(pols)} policies, {sum(len(d['steps']) for d in demos)} steps")]
    last = demos[-1]

    def added():
        from executive.session.learning import Update, compute_update
        clear_cache()
        everything(demos[:-1])  # the learned library, as a running daemon holds it
        # what the daemon's on-line worker runs (session/online.py): learning.compute_update for
        # the shared policy and the demonstrator's own, nothing else
        update = Update("risotto", demos, [], None, None, [last["instructor"]] if last["instructor"] else [])
        t, w = time.process_time(), time.perf_counter()
        compute_update(update)
        return time.process_time() - t, time.perf_counter() - w

    best = min((added() for _ in range(repeat)), key=lambda x: x[0])
    rows.append(("risotto: one demonstration added to a learned library (the on-line worker's"
                 " compute_update: shared + its instructor's)",
                 best[0], best[1], f"{len(who) - 1} -> {len(who)} demonstrations"))
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--queries", type=int, default=2000)
    ap.add_argument("--repeat", type=int, default=3, help="runs per learning measurement (best CPU time counts)")
    ap.add_argument("--risotto-library", help="a library with the twelve risotto demonstrations (else recorded)")
    ap.add_argument("--no-risotto", action="store_true", help="skip the risotto learning rows")
    args = ap.parse_args(argv)

    hanoi_rows = hanoi.study_rows()
    synth = synthetic_rows()
    hd = learn(hanoi_rows)
    sd = learn(synth)
    rng = np.random.default_rng(0)
    lines = ["| measure | data | ours | pyAgrum | pgmpy | ratio (pyAgrum / ours) |",
             "|---|---|---|---|---|---|"]

    for name, d, rows in (("Hanoi", hd, hanoi_rows), ("synthetic 10 var", sd, synth)):
        seen = [s for s, _ in rows]
        states = [seen[i] for i in rng.integers(0, len(seen), size=args.queries)]
        for label, ((om, op), (tm, tp)) in latency(d, states, d.decision_parents[0]).items():
            lines.append(f"| decision {label}, median / p99 (µs) | {name} | {om*1e6:.1f} / {op*1e6:.1f} "
                         f"| {tm*1e6:.0f} / {tp*1e6:.0f} | n/a | {tm/om:.0f}× |")

    for name, rows in (("synthetic 10 var × 2000", synth), ("Hanoi study (164 rows)", hanoi_rows)):
        res = structures(rows, 4, args.repeat)
        for label, (cpu, wall, bic) in res.items():
            col = {"pyAgrum greedy hill climbing": 1, "pgmpy HillClimbSearch": 2}.get(label, 0)
            cells = ["", "", ""]
            cells[col] = f"{cpu*1e3:.1f} ms CPU ({wall*1e3:.0f} wall), BIC {bic:.2f}"
            ratio = f"{res['pyAgrum greedy hill climbing'][0] / cpu:.2f}×" if col == 0 else ""
            lines.append(f"| structure learning: {label} | {name} | {cells[0]} | {cells[1]} | {cells[2]} | {ratio} |")

    s = hanoi.state_from_code("RML")
    times = []
    for _ in range(200):
        t = time.perf_counter()
        hd.update(s, "move blue disk to middle peg")
        times.append(time.perf_counter() - t)
    m, p = percentiles(times)
    lines.append(f"| one correction (update), median / p99 (ms) | Hanoi | {m*1e3:.2f} / {p*1e3:.2f} | | | |")
    if not args.no_risotto:
        for label, cpu, wall, what in risotto_learning(risotto_demonstrations(args.risotto_library), args.repeat):
            lines.append(f"| {label} | {what} | {cpu:.2f} s CPU ({wall:.1f} s wall) | n/a | n/a | |")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
