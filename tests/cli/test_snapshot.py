"""Issue 2 acceptance 8: the head camera's view is a valid, non-uniform PNG."""

import struct
import zlib

import numpy as np

from cli_helpers import executive


def read_png(path):
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, header = 8, b"", None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        tag, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + length]
        (crc,) = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])
        assert crc == zlib.crc32(tag + body) & 0xFFFFFFFF
        if tag == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif tag == b"IDAT":
            idat += body
        pos += 12 + length
    w, h, depth, colour = header[:4]
    assert depth == 8 and colour == 2
    raw = zlib.decompress(idat)
    rows = [raw[y * (3 * w + 1) + 1:(y + 1) * (3 * w + 1)] for y in range(h)]
    return np.frombuffer(b"".join(rows), np.uint8).reshape(h, w, 3)


def test_snapshot_writes_png_showing_the_scene(tmp_path):
    out = tmp_path / "x.png"
    proc = executive("snapshot", "hanoi", "--out", out, check=True)
    assert out.exists(), proc.stderr
    img = read_png(out)
    assert img.shape == (240, 320, 3)
    assert img.std() > 10
    # the disks are in view: strongly red, green and blue pixels all occur
    r, g, b = (img[..., i].astype(int) for i in range(3))
    assert ((r > 150) & (g < 80) & (b < 80)).sum() > 5
    assert ((b > 150) & (r < 80) & (g < 120)).sum() > 5


def test_snapshot_bad_path_is_input_error(tmp_path):
    proc = executive("snapshot", "hanoi", "--out", tmp_path / "no" / "such" / "dir" / "x.png")
    assert proc.returncode == 2 and "cannot write" in proc.stderr
