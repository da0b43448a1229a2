"""What the commands print goes through here when it may carry names people typed.

Instructor names, task names and instruction texts come from the network and from scripts; a
name holding an ANSI escape or a bidi override could repaint or reorder the user's terminal.
Every control character (C0 but newline and tab, DEL, C1) and every bidi control is printed as its
`\\uXXXX` escape instead: readable, and inside a JSON string the same value again, so JSON output
stays valid JSON.
"""

from __future__ import annotations

import re
import sys

_UNSAFE = re.compile("[\x00-\x08\x0b-\x1f\x7f-\x9f\u061c\u200e\u200f\u202a-\u202e\u2066-\u2069]")


def printable(text: str) -> str:
    """`text` with every terminal-control or bidi character replaced by its `\\uXXXX` escape."""
    return _UNSAFE.sub(lambda m: f"\\u{ord(m.group()):04x}", text)


def say(*values: object, sep: str = " ", end: str = "\n", file=None) -> None:
    """`print`, made safe for the terminal (see the module's docstring)."""
    (file or sys.stdout).write(printable(sep.join(str(v) for v in values)) + end)
