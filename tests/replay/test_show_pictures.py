"""`executive show NAME --format svg|png` and `--tree`: the learned diagrams and the run's behaviour tree
as pictures (issue 14), through the real CLI on a real library."""

from __future__ import annotations

import struct
import xml.etree.ElementTree as ET
import zlib

import pytest

from replay_helpers import executive, hanoi_detour_library

pytestmark = pytest.mark.slow


def check_png(path) -> tuple[int, int]:
    """Signature, chunk CRCs, IHDR first, IEND last, and the image data inflates: a valid PNG."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, tags, idat = 8, [], b""
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos:pos + 4])
        tag, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        assert zlib.crc32(tag + body) & 0xFFFFFFFF == struct.unpack(">I", data[pos + 8 + n:pos + 12 + n])[0]
        tags.append(tag)
        if tag == b"IHDR":
            width, height = struct.unpack(">II", body[:8])
        if tag == b"IDAT":
            idat += body
        pos += 12 + n
    assert tags[0] == b"IHDR" and tags[-1] == b"IEND"
    assert len(zlib.decompress(idat)) > 0
    return width, height


def svg_texts(path) -> list[str]:
    root = ET.parse(path).getroot()
    assert root.tag.endswith("svg")
    return [t.text or "" for t in root.iter() if t.tag.endswith("text")]


@pytest.fixture(scope="module")
def lib(tmp_path_factory):
    return hanoi_detour_library(tmp_path_factory.mktemp("show"))


def test_diagrams_as_svg_and_png_each_named(lib, tmp_path):
    svg = tmp_path / "hanoi.svg"
    proc = executive("show", "hanoi", "--format", "svg", "--out", svg, library=lib)
    assert proc.returncode == 0, proc.stderr
    texts = svg_texts(svg)
    assert "hanoi (task)" in texts and "fetch_put(A, B)" in texts  # one panel each, named
    assert "action" in texts and "blue disk" in texts
    png = tmp_path / "hanoi.png"
    executive("show", "hanoi", "--format", "png", "--out", png, library=lib, check=True)
    w, h = check_png(png)
    assert w > 600 and h > 300
    # a subtask alone, and svg on standard output
    proc = executive("show", "fetch_put", "--format", "svg", library=lib, check=True)
    (tmp_path / "sub.svg").write_text(proc.stdout)
    texts = svg_texts(tmp_path / "sub.svg")
    assert "hanoi (task)" not in texts and any(t.startswith("fetch_put") for t in texts)


def test_behaviour_tree_as_dot_and_png(lib, tmp_path):
    dot = executive("show", "hanoi", "--tree", "--format", "dot", library=lib, check=True).stdout
    assert "Decide" in dot and "->" in dot
    png = tmp_path / "tree.png"
    executive("show", "hanoi", "--tree", "--format", "png", "--out", png, library=lib, check=True)
    check_png(png)
    svg = tmp_path / "tree.svg"
    executive("show", "hanoi", "--tree", "--format", "svg", "--out", svg, library=lib, check=True)
    texts = " ".join(svg_texts(svg))
    assert "Decide" in texts and "pick up" in texts


def test_png_needs_a_file(lib):
    proc = executive("show", "hanoi", "--format", "png", library=lib)
    assert proc.returncode == 2 and "--out" in proc.stderr
