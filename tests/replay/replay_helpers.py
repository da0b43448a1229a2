"""Running the real `executive` entry point and building small Hanoi libraries for replay tests."""

from __future__ import annotations

import json
import os
import struct
import subprocess
import sys
import zlib
from pathlib import Path

import numpy as np


def executive(*args, library=None, check=False, timeout=600):
    cmd = [sys.executable, "-m", "executive"]
    if library is not None:
        cmd += ["--library", str(library)]
    cmd += [str(a) for a in args]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=dict(os.environ))
    if check and proc.returncode != 0:
        raise AssertionError(f"{cmd} exited {proc.returncode}:\n{proc.stdout}\n{proc.stderr}")
    return proc


def hanoi_detour_library(tmp: Path) -> Path:
    """Two instructors demonstrate the detour through LLM, one the optimal path: the learned policy
    reaches the goal from LLL by the worse route (9 disk moves instead of 7)."""
    from executive.session.hanoi_codes import DETOUR_PATH, OPTIMAL_PATH, script_line

    script = tmp / "hanoi.jsonl"
    script.write_text("\n".join([script_line(DETOUR_PATH, "p1"), script_line(DETOUR_PATH, "p2"),
                                 script_line(OPTIMAL_PATH, "p3")]) + "\n")
    lib = tmp / "lib"
    executive("demonstrate", "hanoi", "--script", script, library=lib, check=True)
    executive("learn", "hanoi", library=lib, check=True)
    return lib


def decode_png(path: Path) -> np.ndarray:
    """A strict reader for the 8-bit RGB PNGs the product writes (signature, chunk CRCs, filter 0)."""
    data = Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG"
    pos, idat, width = 8, b"", None
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos:pos + 4])
        tag, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        (crc,) = struct.unpack(">I", data[pos + 8 + n:pos + 12 + n])
        assert zlib.crc32(tag + body) & 0xFFFFFFFF == crc, f"{path}: bad CRC in {tag!r}"
        if tag == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            assert (depth, colour) == (8, 2), f"{path}: not 8-bit RGB"
        elif tag == b"IDAT":
            idat += body
        pos += 12 + n
    raw = np.frombuffer(zlib.decompress(idat), dtype=np.uint8).reshape(height, width * 3 + 1)
    assert (raw[:, 0] == 0).all()
    return raw[:, 1:].reshape(height, width, 3)


def replay_json(lib: Path, rid: str, *extra) -> dict:
    proc = executive("replay", rid, "--json", *extra, library=lib)
    assert proc.returncode in (0, 4), proc.stderr
    return json.loads(proc.stdout)
