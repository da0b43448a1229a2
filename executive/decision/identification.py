"""Subtask identification (seed 4.1.2 step 1, Algorithm 4.3) and the Figure 4.3 histogram.

Algorithm 4.3 slides windows of 2 to 4 instructions over every demonstration and counts each
action series together with its feature pattern (which roles repeat: `move to A, pick up A,
move to B, put A on B`). A series counted (over all demonstrations) more than `threshold` × N
times, N the length of one demonstration (the algorithm's D; the mean over the set), is a
candidate. Only *connected* series count: every step after the first is linked to the others
through what it acts on or carries (abstraction.connected), so two unrelated actions that
happen to follow each other are not a skill; and only *whole* ones: a window that acts on
something picked up before it is the tail of earlier work (count_windows). Window lengths count
primitive instructions (a call of a known subtask counts as its length); N counts actions as
instructed (a call is one).

Sliding windows overlap, so every real skill comes with shifted copies (`pick up A, move to B,
put A on B, move to C`) that are counted almost as often. Overlaps are resolved like this:

1. **Primary subtasks, by coverage.** Repeatedly take the candidate whose non-overlapping
   instances cover the most instructions (ties: longer, then by text). Its instances become
   spans. Every other candidate keeps only the instances that do not *cross* a chosen span
   (overlap it partially); an instance that contains a span is fine (a longer subtask built
   over a shorter one) and so is one outside all spans: those are its standalone instances, and
   it must still have more than threshold × N of them to be chosen next. A shifted copy
   crosses every instance of the real skill and drops out; the real skill tiles the
   demonstrations, which is why it covers most.
2. **Shared sub-series.** A candidate whose instances lie inside the spans of two or more
   different primary subtasks is kept as a nested subtask (reuse potential, the seed's step 1),
   provided it is maximal: a longer shared series inside the same primary subtasks wins over
   its own sub-series. So risotto's `move to A, pick up A, move to B` (inside fetch-and-put and
   fetch-and-pour) becomes `fetch`, while Hanoi, with one primary subtask, gets none.
"""

from __future__ import annotations

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from .abstraction import Token, abstract_window, connected, substitute, tokenize
from .demonstration import Demonstration, as_demonstrations


@dataclass(frozen=True)
class Candidate:
    """An action series with its feature pattern, as Algorithm 4.3 counts it."""

    pattern: tuple[str, ...]  # abstract texts over A, B, …
    params: tuple[str, ...]
    count: int  # windows counted (C[al, fp])
    instances: tuple[tuple[int, int], ...] = ()  # (demonstration, start) kept after overlap resolution
    nested_in: tuple[tuple[str, ...], ...] = ()  # primary patterns that contain it (shared sub-series)

    @property
    def length(self) -> int:
        return len(self.pattern)

    @property
    def nested(self) -> bool:
        return bool(self.nested_in)


def _token_lists(demos: Sequence[Demonstration]) -> list[list[Token]]:
    return [[tokenize(text) for _s, text in d.actions] for d in demos]


def held_before(tokens: Sequence[Token], flats: Mapping[str, tuple[Sequence[str], Sequence[str]]] | None = None
                ) -> list[frozenset[str]]:
    """What the robot carries before each step: picked up earlier and not put down since (a call
    of a known subtask acts as its primitive pattern, `flats`: name → (params, flat))."""
    flats = flats or {}
    held: set[str] = set()
    out = []
    for t in tokens:
        out.append(frozenset(held))
        steps = [t]
        if t.is_call and t.head[1] in flats:
            params, flat = flats[t.head[1]]
            binding = dict(zip(params, t.args))
            steps = [tokenize(substitute(x, binding)) for x in flat]
        for st in steps:
            if st.head[:2] == ("i", "pick up"):
                held |= set(st.names[:1])
            elif st.head[:2] == ("i", "put"):
                held -= set(st.names[:1])
    return out


def count_windows(tokens: Sequence[Sequence[Token]], lengths: Iterable[int],
                  sizes: Mapping[str, int] | None = None,
                  flats: Mapping[str, tuple[Sequence[str], Sequence[str]]] | None = None) -> tuple[dict, dict]:
    """C[pattern] and every occurrence (demonstration, start) of each connected, whole pattern.

    A window's length is counted in primitive instructions: a call of a known subtask counts as
    the instructions it stands for (`sizes`), so rewriting with known subtasks never lets a
    window grow beyond what Algorithm 4.3 would have looked at. A window is *whole* when it does
    not act on something picked up before it and still held (`pour A into B, move to C, put A
    on C` after someone else's fetch): such a window is the tail of a piece of work that began
    earlier, a shifted copy of the real skill, never a skill of its own.
    """
    lengths = sorted(set(lengths))
    lo, hi = lengths[0], lengths[-1]
    sizes = sizes or {}
    counts: dict[tuple[str, ...], int] = defaultdict(int)
    where: dict[tuple[str, ...], list[tuple[int, int]]] = defaultdict(list)
    params: dict[tuple[str, ...], tuple[str, ...]] = {}
    for di, toks in enumerate(tokens):
        width = [sizes.get(t.head[1], 1) if t.is_call else 1 for t in toks]
        carried = held_before(toks, flats)
        for start in range(len(toks)):
            total = 0
            before = carried[start]
            for end in range(start, len(toks)):
                total += width[end]
                if total > hi:
                    break
                if before and before & set(toks[end].names):
                    break  # this and every longer window touches work begun before it
                if end == start or total < lo:
                    continue
                window = toks[start:end + 1]
                if not connected(window):
                    continue
                pattern, values = abstract_window(window)
                counts[pattern] += 1
                where[pattern].append((di, start))
                params[pattern] = tuple(chr(ord("A") + i) for i in range(len(values)))
    return dict(counts), {"where": dict(where), "params": params}


def demonstration_length(tokens: Sequence[Sequence[Token]]) -> float:
    """Algorithm 4.3's N: the instructions of one demonstration of the task (the mean over the
    set). Counts are pooled over all demonstrations, the bar is not: a skill the instructors
    use a few times in every demonstration (risotto's three chops) is found however many
    demonstrations there are, which is what Figure 6.12 shows from 31 instructors."""
    demos = [t for t in tokens if t]
    return sum(len(t) for t in demos) / len(demos) if demos else 0.0


def _relation(span: tuple[int, int], inst: tuple[int, int]) -> str:
    """disjoint | inside | contains | crosses, of instance [a, b) against span [s, e)."""
    (s, e), (a, b) = span, inst
    if b <= s or a >= e:
        return "disjoint"
    if s <= a and b <= e:
        return "inside"
    if a <= s and e <= b:
        return "contains"
    return "crosses"


def _non_overlapping(starts: Sequence[tuple[int, int]], length: int) -> list[tuple[int, int]]:
    out, last = [], {}
    for di, st in sorted(starts):
        if st >= last.get(di, -1):
            out.append((di, st))
            last[di] = st + length
    return out


def find_subtasks(demos: Iterable[Any], min_len: int = 2, max_len: int = 4,
                  threshold: float = 0.1) -> list[Candidate]:
    """Algorithm 4.3 with the overlap resolution of the module docstring.

    Returns the primary subtasks (coverage order) then the shared sub-series (shortest first).
    """
    if not 2 <= min_len <= max_len:
        raise ValueError("window lengths need 2 <= min_len <= max_len")
    return find_in_tokens(_token_lists(as_demonstrations(demos)), min_len, max_len, threshold)


def find_in_tokens(tokens: Sequence[Sequence[Token]], min_len: int = 2, max_len: int = 4,
                   threshold: float = 0.1, sizes: Mapping[str, int] | None = None,
                   flats: Mapping[str, tuple[Sequence[str], Sequence[str]]] | None = None) -> list[Candidate]:
    """find_subtasks on sequences already tokenized (and possibly rewritten with known subtasks,
    whose primitive lengths `sizes` and patterns `flats` give). N counts actions as instructed:
    a call is one."""
    counts, info = count_windows(tokens, range(min_len, max_len + 1), sizes, flats)
    where, params = info["where"], info["params"]
    bar = threshold * demonstration_length(tokens)
    pool = {p for p, c in counts.items() if c > bar}
    spans: dict[int, list[tuple[tuple[int, int], tuple[str, ...]]]] = defaultdict(list)
    primary: list[Candidate] = []

    def classify(pattern):
        standalone, inside = [], defaultdict(list)
        l = len(pattern)
        for di, st in where[pattern]:
            rels = [(_relation(sp, (st, st + l)), owner) for sp, owner in spans[di]]
            if any(r == "crosses" for r, _ in rels):
                continue
            owners = [o for r, o in rels if r == "inside"]
            if owners:
                inside[owners[0]].append((di, st))
            else:
                standalone.append((di, st))
        return _non_overlapping(standalone, l), inside

    while pool:
        best = None
        for p in sorted(pool):
            alone, _ = classify(p)
            if len(alone) <= bar:
                continue
            key = (-len(alone) * len(p), -len(p), p)
            if best is None or key < best[0]:
                best = (key, p, alone)
        if best is None:
            break
        _, p, alone = best
        pool.discard(p)
        primary.append(Candidate(p, params[p], counts[p], tuple(alone)))
        for di, st in alone:
            spans[di].append(((st, st + len(p)), p))

    shared: list[Candidate] = []
    for p in pool:
        _, inside = classify(p)
        if len(inside) >= 2:
            shared.append(Candidate(p, params[p], counts[p], tuple(sorted(x for v in inside.values() for x in v)),
                                    tuple(sorted(inside))))
    kept = []
    for c in shared:
        if any(o is not c and o.nested_in == c.nested_in and o.length > c.length and _contains(o.pattern, c.pattern)
               for o in shared):
            continue
        kept.append(c)
    kept.sort(key=lambda c: (c.length, c.pattern))
    return primary + kept


def _contains(long: Sequence[str], short: Sequence[str]) -> bool:
    """Whether `short` is, up to renaming its parameters, a contiguous sub-series of `long`."""
    lt = [tokenize(t) for t in long]
    for i in range(len(long) - len(short) + 1):
        if abstract_window(lt[i:i + len(short)])[0] == tuple(short):
            return True
    return False


@dataclass(frozen=True)
class LengthStats:
    """Figure 4.3 for one action-series length."""

    length: int
    windows: int  # windows of this length (connected or not)
    series: int  # distinct action series with their feature pattern
    recurring: int  # of those, the ones seen at least twice
    instances: int  # windows that are instances of a recurring series
    top: int  # instances of the most frequent series
    top_pattern: tuple[str, ...] = field(default_factory=tuple)

    def to_json(self) -> dict:
        return {"length": self.length, "windows": self.windows, "series": self.series,
                "recurring": self.recurring, "instances": self.instances, "top": self.top,
                "top_pattern": list(self.top_pattern)}


def histogram(demos: Iterable[Any], max_len: int = 8) -> list[LengthStats]:
    """Instances of action series per length 1..max_len (Figure 4.3), for `executive library stats`.

    Here every window counts (connected or not), so the figure shows how repetition falls off
    with length, which is what bounds Algorithm 4.3's window to four.
    """
    ds = as_demonstrations(demos)
    tokens = _token_lists(ds)
    out = []
    for l in range(1, max_len + 1):
        c: dict[tuple[str, ...], int] = defaultdict(int)
        total = 0
        for toks in tokens:
            for st in range(len(toks) - l + 1):
                c[abstract_window(toks[st:st + l])[0]] += 1
                total += 1
        rec = {p: k for p, k in c.items() if k >= 2}
        top = max(c.items(), key=lambda kv: (kv[1], kv[0]), default=((), 0))
        out.append(LengthStats(l, total, len(c), len(rec), sum(rec.values()), top[1], top[0]))
    return out
