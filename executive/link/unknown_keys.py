"""What a query on one of the robot's keys that nobody serves is told (the daemon's catch-all).

A newcomer driving the protocol with a Zenoh client types `l3d/pr2/instrution`, or queries
`l3d/pr2/feedback` (a publication): without an answer their get ends empty (at once, or after its
timeout), and nothing says why. The daemon therefore also serves `l3d/<robot>/**`, not complete,
and answers a concrete key that no other queryable of the robot serves with `{"ok": false,
"error": ...}` naming the closest keys and how each kind of key is used. A served key, or a key
expression with a wildcard (other queryables answer those), gets no reply from it.

Zenoh calls every matching queryable, complete or not, so the check for "served" runs on every
command: an exact-key set lookup first (the plain command and query keys), the key expressions
(`instruction/*`, `library/*/**`) only after it misses.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable

import zenoh

from executive.link.keys import COMMANDS, PUBLICATIONS, Keys


class KeyGuide:
    """The keys a robot's session serves, and what to say about a key that is none of them."""

    def __init__(self, keys: Keys, queries: Iterable[str]) -> None:
        self.keys = keys
        self.queries = tuple(queries)
        self._exact: set[str] = {keys.command(k) for k in COMMANDS} | {f"{keys.prefix}/{q}" for q in self.queries}
        self._patterns: list[zenoh.KeyExpr] = [zenoh.KeyExpr(keys.instructor_commands(k)) for k in COMMANDS]
        self._extra: list[str] = []  # served by others on the same session (the fleet's status, library/**)

    def also_served(self, *key_exprs: str) -> None:
        """Keys other queryables of the daemon's session answer (the catch-all must stay silent on them)."""
        for expr in key_exprs:
            if any(c in expr for c in "*$"):
                self._patterns.append(zenoh.KeyExpr(expr))
            else:
                self._exact.add(expr)
            self._extra.append(expr.removeprefix(self.keys.prefix + "/"))

    def served(self, key: str) -> bool:
        if key in self._exact:
            return True
        return any(p.includes(key) for p in self._patterns)

    def explain(self, key: str) -> str:
        """Why `key` gets no answer and what would: the closest served keys, and how to use the others."""
        p = self.keys.prefix
        rest = key.removeprefix(p).lstrip("/")
        first = rest.split("/", 1)[0]
        usage = (f"commands (a query with a JSON body, answered with a verdict): {p}/<"
                 f"{'|'.join(COMMANDS)}>, or {p}/<command>/<instructor>; data queries: "
                 + ", ".join(f"{p}/{q}" for q in (*self.queries, *self._extra))
                 + f"; published (subscribe to them, do not query): {', '.join(f'{p}/{k}' for k in PUBLICATIONS)};"
                 f" liveliness token: {p}/alive (docs/protocol.md)")
        if first in PUBLICATIONS and rest == first:
            return f"{key} is published, not answered: subscribe to it (declare_subscriber); " + usage
        if rest == "alive":
            return (f"{key} is a liveliness token, not answered by a query: use liveliness().get({key!r}) or a"
                    f" liveliness subscriber; " + usage)
        if first in COMMANDS:
            return (f"{key}: a command goes to {p}/{first} or to {p}/{first}/<instructor> (one key chunk, the"
                    f" instructor's name), not deeper; " + usage)
        if not rest:
            return f"{key} is the robot's prefix, not a key; " + usage
        names = [*COMMANDS, *self.queries, *(e for e in self._extra if "*" not in e), *PUBLICATIONS, "alive"]
        close = difflib.get_close_matches(rest, names, n=2, cutoff=0.6) or \
            difflib.get_close_matches(first, names, n=2, cutoff=0.6)
        hint = f"; did you mean {' or '.join(f'{p}/{c}' for c in close)}?" if close else ""
        return f"unknown key {key}: robot {self.keys.robot!r} serves no such key{hint} " + usage
