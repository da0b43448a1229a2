"""A demonstration as the learner takes it: (state, instruction text) steps ending with `done`.

Learning (hierarchy learning, identification) accepts several spellings of a demonstration —
a list of pairs, a dict from the library with `steps`/`instructor`/`weight`, or this class — and
normalises them here once, with a clear error for a malformed step.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

from executive.vocabulary import DONE


@dataclass(frozen=True)
class Demonstration:
    """(state, instruction text) steps, normally ending with (final state, "done")."""

    steps: tuple[tuple[dict, str], ...]
    instructor: str | None = None
    weight: float = 1.0
    task: str | None = None

    @property
    def actions(self) -> list[tuple[dict, str]]:
        """The steps that are actions (everything but `done`)."""
        return [s for s in self.steps if s[1] != DONE]


def as_demonstration(demo: Any) -> Demonstration:
    """Accepts a Demonstration, a list of (state, text), or a dict with `steps` (+ instructor, weight, task)."""
    if isinstance(demo, Demonstration):
        return demo
    if isinstance(demo, Mapping):
        steps = demo["steps"]
        extra = {k: demo[k] for k in ("instructor", "weight", "task") if k in demo}
    else:
        steps, extra = demo, {}
    out = []
    for i, step in enumerate(steps):
        if len(step) != 2:
            raise ValueError(f"a demonstration step is (state, instruction text); step {i} has {len(step)} items")
        state, text = step
        if not isinstance(text, str) or not text.strip():
            raise ValueError(f"step {i}: the instruction must be a non-empty text, got {text!r}")
        out.append((dict(state), text.strip()))
    w = float(extra.get("weight", 1.0))
    if not w > 0:
        raise ValueError(f"a demonstration weight must be positive, got {w!r}")
    return Demonstration(tuple(out), extra.get("instructor"), w, extra.get("task"))


def as_demonstrations(demos: Iterable[Any]) -> list[Demonstration]:
    return [as_demonstration(d) for d in demos]

