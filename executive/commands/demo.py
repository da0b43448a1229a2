"""`executive demo hanoi`: the main job — teach, learn, run 27 starts, correct, run again."""

from __future__ import annotations

import tempfile
from pathlib import Path

from executive.errors import InputError


def register(sub) -> None:
    p = sub.add_parser("demo", help="the main job: teach the Hanoi study over Zenoh, learn, run all 27 starts",
                       description="Start a daemon, teach it the 20 demonstrations of the seed's Hanoi study over "
                                   "Zenoh, learn, run from all 27 start states, answer each help request with one "
                                   "correction, run the 27 again. State codes such as LMR name the peg of the red, "
                                   "green and blue disk (L/M/R = left/middle/right): LLL = all disks on the left peg.")
    p.add_argument("scenario", choices=("hanoi",), help="the demo's world (hanoi)")
    p.add_argument("--speed", type=float, default=0.0, help="daemon real-time factor (default 0: as fast as possible)")
    p.add_argument("--keep", metavar="DIR", type=Path,
                   help="build the library in DIR (new or empty) and keep it afterwards, e.g. for "
                        "`executive --library DIR library`; by default it lives in a temporary directory")
    p.set_defaults(func=run)


def _fresh(directory: Path, option: str) -> Path:
    """The demo teaches a fresh library: refuse a folder that already holds something (nothing half-mixed)."""
    if directory.exists() and (not directory.is_dir() or any(directory.iterdir())):
        what = "is a file" if not directory.is_dir() else "is not empty"
        raise InputError(f"{option} {directory} {what}; the demo builds a fresh library, "
                         "give a new or empty directory (or leave it out to use a temporary one)")
    return directory


def run(args) -> int:
    from executive.session.demo import run_demo

    def say(s: str) -> None:
        print(s, flush=True)

    if args.keep is not None:
        return run_demo(str(_fresh(args.keep, "--keep")), speed=args.speed, say=say, kept=True)
    if args.library:  # the global option (or $EXECUTIVE_LIBRARY): the same rule, a fresh library it keeps
        return run_demo(str(_fresh(Path(args.library), "--library (or $EXECUTIVE_LIBRARY)")), speed=args.speed, say=say, kept=True)
    with tempfile.TemporaryDirectory(prefix="executive-demo-") as tmp:
        return run_demo(tmp, speed=args.speed, say=say)
