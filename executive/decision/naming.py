"""Readable generated names for subtasks (seed 4.1.2: subtasks need human-readable labels).

Instructors see and type these names, so they come from what the subtask does: going to a thing
and picking it up (then possibly moving on) reads as `fetch`; every later step adds its verb:
`fetch_put`, `fetch_pour`, `fetch_chop`. An operator may rename any of them afterwards; the
generated name only has to be readable and unique.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence

from .abstraction import tokenize

NAME_RE = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


def _verb_word(head: tuple) -> str:
    if head[0] == "c":
        return str(head[1])
    return str(head[1]).replace(" to", "").replace(" up", "").replace(" ", "_")


def generate_name(pattern: Sequence[str], taken: Iterable[str] = ()) -> str:
    """A name for the subtask with this (primitive, abstract) pattern, not in `taken`."""
    toks = [tokenize(t) for t in pattern]
    words: list[str] = []
    i = 0
    if (len(toks) >= 2 and toks[0].head[:2] == ("i", "move to") and toks[1].head[:2] == ("i", "pick up")
            and toks[0].args == toks[1].args[:1]):
        words.append("fetch")
        i = 2
        if i < len(toks) and toks[i].head[:2] == ("i", "move to"):
            i += 1
    for t in toks[i:]:
        w = _verb_word(t.head)
        if not words or words[-1] != w:
            words.append(w)
    base = "_".join(words) or "subtask"
    taken = set(taken)
    if base not in taken:
        return base
    relations = [t.head[2] for t in toks if t.head[0] == "i" and t.head[2]]
    if relations:
        alt = base + "_" + "_".join(r.replace(" ", "_") for r in relations)
        if alt not in taken:
            return alt
    k = 2
    while f"{base}_{k}" in taken:
        k += 1
    return f"{base}_{k}"


def check_name(name: str) -> str:
    """A subtask name an instructor can type in call syntax: letters, digits, underscores."""
    if not isinstance(name, str) or not NAME_RE.match(name) or name == "done":
        raise ValueError(f"a subtask name is letters, digits and underscores, not starting with a digit"
                         f" (and not 'done'), e.g. fetch_put; got {name!r}")
    return name
