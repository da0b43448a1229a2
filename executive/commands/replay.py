"""`executive replay ID [--step K] [--out DIR]`: restore the world of each recorded step, check it, picture it."""

from __future__ import annotations

import json
import sys
from pathlib import Path

from executive.commands.common import emit, open_library
from executive.errors import EXIT_FAILED, InputError


def register(sub) -> None:
    p = sub.add_parser("replay", help="step through a demonstration or execution in simulation (pictures, HTML)",
                       description="Re-run a recorded demonstration or execution in a fresh world, check at every"
                                   " step that the restored world equals the recorded State (and the recorded poses"
                                   " to 1e-6), and with --out write a head-camera and a top-view PNG per step and"
                                   " an HTML page (index.html) that steps forward and back with the State beside"
                                   " the pictures. Steps are numbered as `executive log` numbers them; step K is"
                                   " the world before step K, and the number after the last step is the end.")
    p.add_argument("id", help="record id from `executive library` (demo-…, exec-…)")
    p.add_argument("--step", type=int, metavar="K", help="only the world before step K (default: every step)")
    p.add_argument("--out", metavar="DIR", help="write frame-KKK-camera.png, frame-KKK-top.png and index.html here")
    p.add_argument("--width", type=int, default=320, help="picture width in pixels (default 320)")
    p.add_argument("--height", type=int, default=240, help="picture height in pixels (default 240)")
    p.add_argument("--json", action="store_true", help="one JSON document: the record id and every frame")
    p.set_defaults(func=run)


def run(args) -> int:
    from executive.session.replay import ReplayError, check_frame, frames, load_record, open_world, write_html

    if not (16 <= args.width <= 2048 and 16 <= args.height <= 2048):
        raise InputError("--width and --height must be between 16 and 2048 pixels")
    out = Path(args.out) if args.out else None
    if out is not None:
        if out.exists() and not out.is_dir():
            raise InputError(f"--out {out} exists and is not a directory")
        out.mkdir(parents=True, exist_ok=True)
    library = open_library(args)
    shown = []
    try:
        try:
            record = load_record(library, args.id)
            if args.step is not None:
                check_frame(record, args.step)
            world = open_world(library, record)
        except ReplayError as exc:
            raise InputError(str(exc)) from exc
        try:
            total = len(record.steps) + 1
            for frame in frames(library, record, world, only=args.step):
                if out is not None:
                    from executive.session.pictures import camera_view, top_view, write_png
                    for view, render in (("camera", camera_view), ("top", top_view)):
                        name = f"frame-{frame.number:03d}-{view}.png"
                        write_png(out / name, render(world, args.width, args.height))
                        frame.pictures[view] = name
                    print(f"\rreplay {record.id}: frame {frame.number}/{total}", end="", file=sys.stderr, flush=True)
                shown.append(frame)
            if out is not None:
                print(file=sys.stderr)
        except ReplayError as exc:
            raise InputError(str(exc)) from exc
        finally:
            world.close()
    finally:
        library.close()
    page = write_html(out / "index.html", record, shown) if out is not None else None
    bad = [f for f in shown if not f.matches]
    if args.json:
        emit({"id": record.id, "kind": record.kind, "task": record.task, "steps": len(record.steps),
              "matches": not bad, "html": str(page) if page else None, "frames": [f.to_json() for f in shown]})
    else:
        print(f"{record.id}: {record.kind} of {record.task} on {record.scenario}, {len(record.steps)} steps")
        for f in shown:
            what = "end" if f.step is None else f"[{f.step.chosen_by}] {f.step.instruction}: {f.step.result}"
            pose = "" if f.pose_error is None else f", poses within {f.pose_error:.1e}"
            check = f"state ok{pose}" if f.matches else f"DIFFERS {json.dumps({k: list(v) for k, v in f.differences.items()})}{pose}"
            print(f"  {f.number:3d}. {what} — {check}")
            if args.step is not None:
                for k, v in sorted(f.restored.items()):
                    print(f"       {k}: {v}")
        print(f"restored world {'equals' if not bad else 'DIFFERS from'} the record at "
              f"{len(shown) - len(bad)}/{len(shown)} steps" + (f"; wrote {page}" if page else ""))
    return EXIT_FAILED if bad else 0
