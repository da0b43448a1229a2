"""Suggestions during a demonstration (seed 5.6): known subtasks whose start matches the last instructions."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from executive.vocabulary import DONE

from .abstraction import Token, substitute, tokenize, unify
from .diagram import Decision
from .subtask import Subtask


@dataclass(frozen=True)
class Suggestion:
    """A known subtask whose start matches the last instructions (seed 5.6)."""

    call: str  # `fetch_put(blue disk, right peg)`; unbound parameters print as `?`
    name: str
    parameters: dict[str, str]
    likelihood: float
    matched: int  # how many of the last instructions match its start

    def to_json(self) -> dict:
        return {"call": self.call, "name": self.name, "parameters": dict(self.parameters),
                "likelihood": self.likelihood, "matched": self.matched}


class _Bound:
    """A subtask diagram seen through a binding, so Algorithm 4.2's Matcher can score it on
    concrete states and instructions."""

    def __init__(self, subtask: Subtask, diagram, binding: Mapping[str, str]) -> None:
        self.subtask, self.diagram, self.binding = subtask, diagram, dict(binding)

    def decide(self, state: Mapping[str, Any]):
        d = self.diagram.decide(self.subtask.view(state, self.binding))
        opts = [substitute(o, self.binding) for o in d.options]
        return Decision(d.kind, opts[0] if d.kind == "choice" else None, opts, {})


class SubtaskMatcher:
    """Watches a demonstration and offers known subtasks whose start matches its last instructions.

    Each suggestion is a subtask and a binding under which the last k instructions (k < the
    subtask's length) are the first k steps of its primitive pattern. Its likelihood is
    Algorithm 4.2's (the Matcher of matching.py, over the subtask's diagram seen through the
    binding; the same per-step rule as matching.Matcher) on those k steps, normalised over the
    suggestions; longer matches come first
    when likelihoods tie. Only fully bound calls are offered unless `partial=True`, because the
    robot can only complete a subtask whose parameters it knows.
    """

    def __init__(self, source, *, eps: float = 0.05, partial: bool = False, min_match: int = 1) -> None:
        subtasks = getattr(source, "subtasks", None)
        diagrams = getattr(source, "diagrams", None)
        if subtasks is None:
            pairs = dict(source)
            subtasks = {n: s for n, (s, _d) in pairs.items()}
            diagrams = {n: d for n, (_s, d) in pairs.items()}
        self.subtasks: dict[str, Subtask] = dict(subtasks)
        self.diagrams = dict(diagrams)
        self.eps, self.partial, self.min_match = eps, partial, min_match
        self.history: list[tuple[dict, Token]] = []

    def reset(self) -> None:
        self.history.clear()

    def observe(self, state: Mapping[str, Any], instruction: str) -> None:
        if instruction.strip() == DONE:
            self.history.clear()
            return
        self.history.append((dict(state), tokenize(instruction)))
        longest = max((len(s.flat) for s in self.subtasks.values()), default=1)
        del self.history[:-longest]

    def suggestions(self) -> list[Suggestion]:
        found = []
        for name in sorted(self.subtasks):
            st = self.subtasks[name]
            flat = [tokenize(t) for t in st.flat]
            for k in range(min(len(self.history), len(flat) - 1), self.min_match - 1, -1):
                recent = self.history[-k:]
                binding = unify(flat[:k], [t for _s, t in recent], st.params)
                if binding is None:
                    continue
                if not self.partial and set(binding) != set(st.params):
                    break
                found.append((st, binding, recent))
                break
        if not found:
            return []
        scores = {}
        for i, (st, b, recent) in enumerate(found):
            bound = _Bound(st, self.diagrams[st.name], b)
            log = 0.0
            for state, tok in recent:  # Algorithm 4.2's rule, as in matching.Matcher
                opts = bound.decide(state).options
                log += math.log((1.0 - self.eps) / len(opts) if tok.text in opts else self.eps)
            scores[i] = log
        top = max(scores.values())
        raw = {i: math.exp(v - top) for i, v in scores.items()}
        z = sum(raw.values())
        out = []
        for i, (st, b, recent) in enumerate(found):
            args = [b.get(p, "?") for p in st.params]
            out.append(Suggestion(st.call(args), st.name, {p: b[p] for p in st.params if p in b},
                                  raw[i] / z, len(recent)))
        out.sort(key=lambda s: (-s.likelihood, -s.matched, s.name))
        return out
