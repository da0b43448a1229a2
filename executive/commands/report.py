"""`executive report [--out DIR] [--from-library LIB]`: the studies' HTML report with plots."""

from __future__ import annotations

import sys
from pathlib import Path

from executive.errors import InputError


def register(sub) -> None:
    p = sub.add_parser("report", description="Write DIR/index.html with the studies' figures (PNG and SVG) next to"
                       " the seed's numbers, and DIR/report.json with every number shown. Without --from-library it"
                       " first runs the product's Hanoi study (the daemon, 20 demonstrations, 27 runs, corrections,"
                       " 27 runs: about a minute) into the fresh library DIR/library; the risotto and transfer"
                       " figures need a library the studies/ instructors produced (--from-library).")
    p.add_argument("--out", default="report", metavar="DIR", help="where to write the report (default ./report)")
    p.add_argument("--from-library", metavar="LIB", help="read this library instead of running the Hanoi study")
    p.set_defaults(func=run)


def _say(text: str) -> None:
    print(text, file=sys.stderr, flush=True)


def run(args) -> int:
    from executive.memory import Library
    from executive.session.report import write_report

    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise InputError(f"--out {out} exists and is not a directory")
    if args.from_library:
        source = Path(args.from_library)
        if not source.is_dir():
            raise InputError(f"--from-library {source} is not a directory (a library is a directory with"
                             " library.sqlite)")
    else:
        source = out / "library"
        if source.exists() and any(source.iterdir()):
            raise InputError(f"{source} already holds a library; give a new --out, or read it with"
                             f" --from-library {source}")
        from executive.session.demo import run_demo
        out.mkdir(parents=True, exist_ok=True)
        _say(f"report: running the Hanoi study into {source} (progress below)")
        run_demo(str(source), say=_say, kept=True)
    try:
        library = Library(source)
    except ValueError as exc:
        raise InputError(str(exc)) from exc
    try:
        data = write_report(library, out, source=str(source), say=_say)
    finally:
        library.close()
    f64 = data.get("fig_6_4")
    print(f"wrote {out / 'index.html'} and {out / 'report.json'} from {source}")
    for task, rows in sorted(data["fig_4_3"].items()):
        print(f"  Figure 4.3 {task}: instances per length " + ", ".join(f"{r['length']}:{r['instances']}" for r in rows))
    if f64:
        for k in ("before", "after"):
            c = f64[f"counts_{k}"]
            print(f"  Figure 6.4 {k} repair: {c.get('solved', 0)} solved, {c.get('ambiguous', 0)} ambiguous,"
                  f" {c.get('unknown_state', 0)} unknown")
    for task, runs in sorted(data["corrections"].items()):
        print(f"  corrections {task}: {sum(r['corrections'] for r in runs)} over {len(runs)} runs")
    missing = [k for k in ("fig_4_3", "fig_6_4", "fig_6_5", "fig_6_11", "fig_6_12", "transfer") if not data.get(k)]
    if missing:
        print("  not in this library: " + ", ".join(missing))
    return 0
