"""`executive snapshot SCENARIO --out FILE.png`: the head camera's view of the scenario."""

from __future__ import annotations

import struct
import zlib

import numpy as np

from executive.errors import InputError
from executive.commands.common import add_world_options, make_world, parse_initial, scenario_arg, scenario_help


def register(sub) -> None:
    p = sub.add_parser("snapshot", help="write the robot's head-camera view as a PNG")
    p.add_argument("scenario", metavar="SCENARIO", help=scenario_help("the world to look at"))
    p.add_argument("--out", required=True, metavar="FILE.png", help="PNG file to write")
    p.add_argument("--initial", metavar="JSON", help='JSON object movable object → fixture, e.g. {"blue disk": "middle peg"}')
    p.add_argument("--width", type=int, default=320, metavar="PX", help="image width in pixels, 16..4096 (default 320)")
    p.add_argument("--height", type=int, default=240, metavar="PX", help="image height in pixels, 16..4096 (default 240)")
    add_world_options(p)
    p.set_defaults(func=run)


def write_png(path: str, rgb: np.ndarray) -> None:
    """A minimal PNG writer (8-bit RGB) so snapshots need no imaging dependency."""
    h, w, _ = rgb.shape
    raw = b"".join(b"\x00" + rgb[y].astype(np.uint8).tobytes() for y in range(h))

    def chunk(tag: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b"")
    with open(path, "wb") as fh:
        fh.write(png)


def run(args) -> int:
    if not (16 <= args.width <= 4096 and 16 <= args.height <= 4096):
        raise InputError("--width and --height must be between 16 and 4096 pixels")
    scenario = scenario_arg(args.scenario)
    world = make_world(scenario, args, initial=parse_initial(args.initial))
    try:
        centre = np.mean([world.object_pose(o)[0] for o in world.objects], axis=0)
        world.robot.look_at(centre)
        image = world.robot.camera_image(args.width, args.height)
    finally:
        world.close()
    try:
        write_png(args.out, image)
    except OSError as exc:
        raise InputError(f"cannot write {args.out}: {exc.strerror}") from exc
    print(f"wrote {args.out} ({args.width}x{args.height})")
    return 0
