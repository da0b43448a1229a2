"""`executive demo hanoi`: the main job — teach, learn, run 27 starts, correct, run again."""

from __future__ import annotations

import tempfile


def register(sub) -> None:
    p = sub.add_parser("demo", help="the main job: teach the Hanoi study over Zenoh, learn, run all 27 starts")
    p.add_argument("scenario", choices=("hanoi",), help="the demo's world (hanoi)")
    p.add_argument("--speed", type=float, default=0.0, help="daemon real-time factor (default 0: as fast as possible)")
    p.set_defaults(func=run)


def run(args) -> int:
    from executive.session.demo import run_demo

    if args.library:
        return run_demo(args.library, speed=args.speed, say=lambda s: print(s, flush=True))
    with tempfile.TemporaryDirectory(prefix="executive-demo-") as tmp:
        return run_demo(tmp, speed=args.speed, say=lambda s: print(s, flush=True))
