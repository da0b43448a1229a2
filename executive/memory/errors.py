"""Error messages that name the valid choices, so a typo at the CLI or over Zenoh is fixable at once."""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Sequence


def choose(what: str, value: object, valid: Sequence[str]) -> ValueError:
    return ValueError(f"unknown {what} {value!r}; valid: {', '.join(map(repr, valid))}")


def unknown(what: str, value: object, known: Iterable[str], *, shown: int = 8) -> ValueError:
    """For open-ended name spaces (record ids, diagrams): the closest names, then the newest ones."""
    known = list(known)
    if not known:
        return ValueError(f"unknown {what} {value!r}; the library holds none yet")
    close = difflib.get_close_matches(str(value), known, n=shown, cutoff=0.5)
    rest = [k for k in reversed(known) if k not in close][: max(0, shown - len(close))]
    listed = ", ".join(close + rest)
    more = f" (and {len(known) - len(close) - len(rest)} more)" if len(known) > len(close) + len(rest) else ""
    return ValueError(f"unknown {what} {value!r}; valid: {listed}{more}")
