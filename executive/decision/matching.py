"""Algorithm 4.2: rank known diagrams by how well they predict a live demonstration.

Each observed (state, instruction) multiplies a diagram's likelihood by 1 - eps when its MEU
decision is that instruction (shared among the options of a tie), and by eps otherwise
(another decision, or an unknown state: a diagram that cannot say is no evidence for itself).
Likelihoods are reported normalised over the library, so they read as posterior probabilities
under a uniform prior; log space keeps long demonstrations from underflowing.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from .diagram import InfluenceDiagram


class Matcher:
    def __init__(self, diagrams: Mapping[str, InfluenceDiagram], *, eps: float = 0.05) -> None:
        if not diagrams:
            raise ValueError("a matcher needs at least one diagram")
        if not 0 < eps < 0.5:
            raise ValueError("eps must be in (0, 0.5)")
        self._diagrams = dict(diagrams)
        self._eps = eps
        self._log = {name: 0.0 for name in self._diagrams}
        self.observations = 0

    def observe(self, state: Mapping[str, Any], option: str) -> None:
        for name, d in self._diagrams.items():
            dec = d.decide(state)
            if option in dec.options:
                p = (1.0 - self._eps) / len(dec.options)
            else:
                p = self._eps
            self._log[name] += math.log(p)
        self.observations += 1

    def reset(self) -> None:
        self._log = {name: 0.0 for name in self._diagrams}
        self.observations = 0

    def ranking(self) -> list[tuple[str, float]]:
        """(name, normalised likelihood), most likely first; ties by name for determinism."""
        top = max(self._log.values())
        raw = {n: math.exp(v - top) for n, v in self._log.items()}
        z = sum(raw.values())
        return sorted(((n, r / z) for n, r in raw.items()), key=lambda x: (-x[1], x[0]))
