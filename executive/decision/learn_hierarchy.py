"""Learning a hierarchical policy (seed 3.2.3, 4.1.2 steps 1-3) from demonstrations.

Learning (`learn_policy`):

1. Identify subtasks (subtasks.find_subtasks, Algorithm 4.3) and take the library's known
   subtasks whose primitive pattern occurs in these demonstrations (or that they call).
   An identified pattern equal to a known one *is* the known one (reuse keeps its name and
   its diagram).
2. Rewrite bottom-up: subtasks in order of length, shortest first. Each one's template is its
   primitive pattern rewritten with the shorter ones (fetch_put = `fetch(A, B)`, `put A on B`
   when fetch is known), then every demonstration is rewritten left to right, each instance
   becoming one call with its binding (`fetch_put(blue disk, right peg)`).
3. Learn one diagram per new subtask from its instances, over features relative to its
   parameters (abstraction.py), with options over the parameters and `done` at the instance's
   end; then the task's diagram from the rewritten demonstrations (primitives, calls, `done`).

Which features a caller sees: a subtask *owns* a context feature when its instances change it
and always leave it with the same relative value (the robot ends `at B`, the gripper ends
`empty`): the subtask determines it, so it says nothing to the caller that the call did not,
and a caller deciding on it would call states unknown merely because the robot stands
elsewhere (Hanoi from the robot's home pose). A caller does not see the features owned by the
subtasks it calls, unless seeing one resolves conflicting demonstrations (a group of states,
equal on the visible features, whose demonstrated choices disagree more than with it): then
it is kept. For Hanoi the top level decides on the three disks' pegs, as in section 6.1.4.

Per instructor (section 6.4.3): with `instructor=X`, X's demonstrations weigh
`instructor_weight` and the others 1, as background.
"""

from __future__ import annotations

from __future__ import annotations

from collections import OrderedDict, defaultdict
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from executive.vocabulary import CALL_RE, DONE, canonical_json

from .abstraction import Token, build_abstraction, substitute, tokenize, unify
from .demonstration import Demonstration, as_demonstrations
from .diagram import InfluenceDiagram
from .hierarchy import WHOLE, HierarchicalPolicy, whole_value
from .identification import find_in_tokens
from .data import encode
from .scores import FamilyScorer, refine_groups
from .structure import Reproduction, decision_parents
from .learn import learn
from .naming import generate_name
from .policy import Policy
from .subtask import Subtask

INSTRUCTOR_WEIGHT = 10.0
TOP_MAX_PARENTS = 8


class _Item:
    __slots__ = ("state", "token")

    def __init__(self, state: dict, token: Token) -> None:
        self.state, self.token = state, token


def _known(library_subtasks) -> dict[str, tuple[Subtask, InfluenceDiagram]]:
    """The library subtasks given as a policy, a {name: (Subtask, diagram)} mapping, or a list of either."""
    if library_subtasks is None:
        return {}
    sources = [library_subtasks] if isinstance(library_subtasks, (Mapping, Policy)) else list(library_subtasks)
    out: dict[str, tuple[Subtask, InfluenceDiagram]] = {}
    for src in sources:
        out.update(dict(src) if isinstance(src, Mapping) else src.library())
    return out


def _occurs(flat: Sequence[str], params: Sequence[str], tokens: Sequence[Sequence[Token]]) -> bool:
    pat = [tokenize(t) for t in flat]
    for toks in tokens:
        for i in range(len(toks) - len(pat) + 1):
            if unify(pat, toks[i:i + len(pat)], params) is not None:
                return True
    return False


def _expand(pattern: Sequence[str], subtasks: Mapping[str, Subtask]) -> tuple[str, ...]:
    """A pattern with calls written out in primitive instructions (over the same parameters)."""
    out: list[str] = []
    for text in pattern:
        t = tokenize(text)
        if t.is_call and t.head[1] in subtasks:
            st = subtasks[t.head[1]]
            out += [substitute(x, dict(zip(st.params, t.args))) for x in st.flat]
        else:
            out.append(text)
    return tuple(out)


def _rewrite(items: list[_Item], template: Sequence[Token], st: Subtask, on_instance=None) -> list[_Item]:
    """Left to right, every window matching the template becomes one call of `st`."""
    out, i, L = [], 0, len(template)
    while i < len(items):
        binding = unify(template, [it.token for it in items[i:i + L]], st.params) if i + L <= len(items) else None
        if binding is None or set(binding) != set(st.params):
            out.append(items[i])
            i += 1
            continue
        args = tuple(binding[p] for p in st.params)
        if on_instance is not None:
            on_instance(items[i:i + L], i + L, binding)
        out.append(_Item(items[i].state, Token(("c", st.name, len(args)), args)))
        i += L
    return out


class _Conflicts:
    """Demonstrated weight a view without `hidden` cannot reproduce: in each group of equal
    views, everything but the most demonstrated option (a majority rule's errors; a tie counts
    too). The rows are encoded once; each hidden set is then one grouping of code columns."""

    def __init__(self, rows: Sequence[tuple[dict, str, float]]) -> None:
        self.enc = encode(rows)
        self.pos = {f: i for i, f in enumerate(self.enc.features)}

    def __call__(self, hidden: set[str]) -> float:
        X, w = self.enc.X, self.enc.w
        cols = [i for f, i in self.pos.items() if f not in hidden]
        k = len(self.enc.options)
        inv, ng = np.zeros(len(X), dtype=np.int64), 1
        for i in cols:  # missing cells (-1) are a value of their own here
            inv, ng = refine_groups(inv, ng, X[:, i] + 1, int(self.enc.sizes[i]) + 1, max(4 * len(X), 64))
        grouped = np.bincount(inv * k + X[:, -1], weights=w, minlength=ng * k).reshape(ng, k)
        return float((grouped.sum(axis=1) - grouped.max(axis=1)).sum())


def _choose_hidden(rows: Sequence[tuple[dict, str, float]], owned: set[str] | frozenset[str]) -> tuple[str, ...]:
    """The owned features a level does not see: all of them, but those whose sight lowers the
    demonstrated decisions the level cannot reproduce (see the module docstring)."""
    if not owned:
        return ()
    conflicts = _Conflicts(rows)
    hidden = set(owned)
    current = conflicts(hidden)
    for f in sorted(owned):
        trial = hidden - {f}
        c = conflicts(trial)
        if c < current - 1e-9:
            hidden, current = trial, c
    return tuple(sorted(hidden))


def _owned(abstraction, instances) -> tuple[str, ...]:
    """Context features the instances change and always leave with one relative value."""
    views = [[abstraction.relative(s, binding) for s in states] for states, binding in instances]
    out = []
    for f in abstraction.context:
        changed, ends = False, set()
        for rel in views:
            vals = [r.get(f) for r in rel]
            changed = changed or len(set(map(repr, vals))) > 1
            ends.add(repr(vals[-1]))
        if changed and len(ends) == 1:
            out.append(f)
    return tuple(out)


@dataclass
class _Found:
    """A new subtask as segmentation found it: everything but its hidden features and diagram."""

    subtask: Subtask  # hidden = () until fitted
    callee_owned: frozenset[str]
    #: per instance: (demonstration index, [(view, option)] including the final `done`)
    rows: list[tuple[int, list[tuple[dict, str]]]]


@dataclass
class _Segmentation:
    """What learning a policy computes without the weights: the subtasks (reused and new, in
    the order they were found), their instances seen through their abstractions, and the task
    level's rewritten demonstrations. The same for the shared policy and every instructor's."""

    use: dict[str, tuple[Subtask, InfluenceDiagram]]
    found: list[_Found]
    top: list[list[tuple[dict, str]]]  # per demonstration: (state, option) incl. the final done
    owned_top: frozenset[str]
    #: feature graphs learned with the demonstrations' own weights, by (diagram, features), and the
    #: task's situation features, by ("situation", hidden, features)
    graphs: dict[tuple, dict[str, tuple[str, ...]]] = field(default_factory=dict)


_SEGMENTS: OrderedDict[tuple, _Segmentation] = OrderedDict()
_SEGMENT_CACHE_SIZE = 8


def clear_cache() -> None:
    """Forget every cached segmentation (benchmarks measure learning from scratch with it)."""
    _SEGMENTS.clear()


def _content_key(ds: Sequence[Demonstration], task: str, known: Mapping[str, tuple[Subtask, InfluenceDiagram]],
                 params: tuple) -> tuple:
    """Everything segmentation reads, as one hashable value: the demonstrations' steps (not
    their weights or instructors), the known subtasks and the identification parameters. Held
    as tuples (hashed and compared in C), so a cache hit costs one pass over the data."""
    demos = tuple(tuple((tuple(sorted(st.items())), t) for st, t in d.steps) for d in ds)
    lib = tuple((name, canonical_json(known[name][0].to_dict()), known[name][1].to_json()) for name in sorted(known))
    return (task, params, demos, lib)


def _segment(ds: list[Demonstration], task: str, known: Mapping[str, tuple[Subtask, InfluenceDiagram]],
             min_len: int, max_len: int, threshold: float, identify: bool) -> _Segmentation:
    """Steps 1-2 of the module docstring, and each subtask's instances as rows (unweighted)."""
    key = _content_key(ds, task, known, (min_len, max_len, threshold, identify))
    hit = _SEGMENTS.get(key)
    if hit is not None:
        _SEGMENTS.move_to_end(key)
        return hit
    seqs = [[_Item(s, tokenize(t)) for s, t in d.actions] for d in ds]
    finals = [d.steps[-1][0] if d.steps and d.steps[-1][1] == DONE else None for d in ds]
    tokens = [[it.token for it in seq] for seq in seqs]
    entities = {a for toks in tokens for t in toks for a in t.names}

    # which subtasks: known ones that occur or are called, plus the identified ones
    called = {t.head[1] for toks in tokens for t in toks if t.is_call}
    unknown_calls = called - set(known)
    if unknown_calls:
        raise ValueError(f"the demonstrations call unknown subtasks {sorted(unknown_calls)};"
                         f" known: {sorted(known) or 'none'}")
    use: dict[str, tuple[Subtask, InfluenceDiagram]] = {}

    def need(name: str) -> None:
        if name in use:
            return
        st, d = known[name]
        use[name] = (st, d)
        for t in st.template:
            if CALL_RE.match(t):
                need(tokenize(t).head[1])

    for name in sorted(known):
        st, _d = known[name]
        if name in called or _occurs(st.flat, st.params, tokens):
            need(name)
    # known subtasks first, shortest first: reuse is decided before anything new is looked for
    taken = set(known) | {task}
    done_subtasks: list[Subtask] = []
    subtasks: dict[str, Subtask] = {}
    for name in sorted(use, key=lambda n: (len(use[n][0].flat), n)):
        st, _d = use[name]
        subtasks[name] = st
        seqs = [_rewrite(seq, [tokenize(t) for t in st.template], st) for seq in seqs]
        done_subtasks.append(st)
    by_flat = {st.flat: n for n, (st, _d) in known.items()}
    new_patterns: list[tuple[tuple[str, ...], tuple[str, ...]]] = []
    if identify:
        found = find_in_tokens([[it.token for it in seq] for seq in seqs], min_len, max_len, threshold,
                               {n: len(st.flat) for n, st in subtasks.items()},
                               {n: (st.params, st.flat) for n, st in subtasks.items()})
        for c in sorted(found, key=lambda c: (c.length, c.pattern)):
            flat = _expand(c.pattern, subtasks)
            if flat in by_flat and by_flat[flat] in use:
                continue
            new_patterns.append((c.pattern, c.params))

    news: list[_Found] = []
    for pattern, params in new_patterns:
        flat = _expand(pattern, subtasks)
        # its template: the flat pattern rewritten with the shorter subtasks
        tmpl_items = [_Item({}, tokenize(t)) for t in pattern]
        for shorter in done_subtasks:
            if len(shorter.flat) < len(flat) and shorter.name not in use:
                tmpl_items = _rewrite(tmpl_items, [tokenize(t) for t in shorter.template], shorter)
        template = tuple(it.token.text for it in tmpl_items)
        name = generate_name(flat, taken)
        taken.add(name)
        placeholder = Subtask(name, tuple(params), template, tuple(flat), build_abstraction(params, [], set()))
        instances: list[tuple[list[_Item], dict, dict, int]] = []
        for di, seq in enumerate(seqs):
            def on_instance(window, end, binding, di=di, seq=seq):
                end_state = seq[end].state if end < len(seq) else finals[di]
                instances.append((window, end_state, binding, di))
            seqs[di] = _rewrite(seq, [tokenize(t) for t in template], placeholder, on_instance)
        if not instances:
            continue
        inst_states = [([it.state for it in w] + ([e] if e is not None else []), b) for w, e, b, _d in instances]
        abstraction = build_abstraction(params, inst_states, entities)
        owned = _owned(abstraction, inst_states)
        callees = {tokenize(t).head[1] for t in template if CALL_RE.match(t)}
        callee_owned = frozenset(f for c in callees for f in subtasks[c].owned)
        st = Subtask(name, tuple(params), template, tuple(flat), abstraction, owned)
        rows = []
        for window, end_state, binding, di in instances:
            one = [(st.view(it.state, binding), opt) for it, opt in zip(window, template)]
            if end_state is not None:
                one.append((st.view(end_state, binding), DONE))
            rows.append((di, one))
        news.append(_Found(st, callee_owned, rows))
        subtasks[name] = st
        done_subtasks.append(st)

    top = []
    for seq, final in zip(seqs, finals):
        one = [(dict(it.state), it.token.text) for it in seq]
        if final is not None:
            one.append((dict(final), DONE))
        top.append(one)
    top_called = {t.head[1] for seq in seqs for it in seq for t in [it.token] if t.is_call}
    owned_top = frozenset(f for c in top_called for f in subtasks[c].owned)
    seg = _Segmentation(use, news, top, owned_top)
    _SEGMENTS[key] = seg
    while len(_SEGMENTS) > _SEGMENT_CACHE_SIZE:
        _SEGMENTS.popitem(last=False)
    return seg


def learn_policy(demos: Iterable[Any], *, task: str, library_subtasks=None, instructor: str | None = None,
                 instructor_weight: float = INSTRUCTOR_WEIGHT, min_len: int = 2, max_len: int = 4,
                 threshold: float = 0.1, max_parents: int | None = None, identify: bool = True) -> HierarchicalPolicy:
    """Learn the task's hierarchy of diagrams from demonstrations (see the module docstring).

    demos: lists of (state, text) ending with (final state, "done"), or Demonstration / dicts with
    `steps`, `instructor`, `weight`. A demonstration may already contain subtask calls (a
    suggestion the instructor selected): they must name a library subtask.
    max_parents: the learner's bound; None = 4 for subtasks and up to TOP_MAX_PARENTS for the task,
    whose choice may depend on every object the task moves (table setting's six placements).

    Segmentation (subtasks, instances, rewritten demonstrations) does not depend on the weights,
    so it is cached by the demonstrations' content: the shared policy and every instructor's
    are segmented once, and so is a relearn with nothing new. Diagrams are cached by their rows
    (decision.learn's cache), so a subtask whose instances did not change is not relearned.
    """
    ds: list[Demonstration] = as_demonstrations(demos)
    if not ds:
        raise ValueError(f"no demonstrations of task '{task}' to learn from")
    own = [d.weight for d in ds]
    weights = [w * (instructor_weight if instructor is not None and d.instructor == instructor else 1.0)
               for w, d in zip(own, ds)]
    known = _known(library_subtasks)
    seg = _segment(ds, task, known, min_len, max_len, threshold, identify)

    def fit(name: str, per_demo: Sequence[tuple[int, Sequence[tuple[dict, str]]]], hidden: Sequence[str],
            parents: int, extra=None) -> InfluenceDiagram:
        """One diagram; with an instructor, the feature graph is the one the demonstrations' own
        weights give (cached in the segmentation), and only the decision is reweighted."""
        def rows_with(ws):
            out = [({k: v for k, v in s.items() if k not in hidden and v is not None}, o, ws[di])
                   for di, one in per_demo for s, o in one]
            return [({**s, **extra(s)}, o, w) for s, o, w in out] if extra else out
        rows = rows_with(weights)
        feats = sorted({k for s, _o, _w in rows for k in s})
        if extra:
            feats = sorted(set(feats) - {WHOLE})
            feats = [WHOLE, *feats]
        key = (name, tuple(feats))
        graph = seg.graphs.get(key)
        if graph is None and instructor is not None:
            base = learn(rows_with(own), features=feats, max_parents=parents)
            graph = seg.graphs[key] = {f: base.parents(f) for f in base.features}
        d = learn(rows, features=feats, max_parents=parents, chance_parents=graph)
        if graph is None and weights == own:
            seg.graphs[key] = {f: d.parents(f) for f in d.features}
        return d

    subtasks: dict[str, Subtask] = {n: st for n, (st, _d) in seg.use.items()}
    diagrams: dict[str, InfluenceDiagram] = {n: d for n, (_st, d) in seg.use.items()}
    for f in seg.found:
        rows = [(v, o, weights[di]) for di, one in f.rows for v, o in one]
        hidden = _choose_hidden(rows, f.callee_owned)
        st = replace(f.subtask, hidden=hidden)
        diagrams[st.name] = fit(st.name, f.rows, hidden, 4 if max_parents is None else max_parents)
        subtasks[st.name] = st

    # the task's own diagram, over the rewritten demonstrations
    top_rows = [(s, o, weights[di]) for di, one in enumerate(seg.top) for s, o in one]
    hidden_top = _choose_hidden(top_rows, seg.owned_top)
    per_top = list(enumerate(seg.top))
    feats = sorted({f for s, _o, _w in top_rows for f, v in s.items() if f not in hidden_top and v is not None})
    top_parents = min(max(len(feats), 1), TOP_MAX_PARENTS) if max_parents is None else max_parents
    whole: tuple[str, ...] = ()
    key = ("situation", tuple(hidden_top), tuple(feats))
    known_need = ("needs situation", tuple(hidden_top), tuple(feats))
    needs = known_need in seg.graphs  # the shared policy (own weights) found the bounded diagram wanting
    if not needs:
        diagrams[task] = fit(task, per_top, hidden_top, top_parents)
        rows = [({f: v for f, v in s.items() if f not in hidden_top and v is not None}, o, w) for s, o, w in top_rows]
        needs = _unreproduced(diagrams[task], rows) > 0
        if needs and weights == own:
            seg.graphs[known_need] = {}
    if needs:
        # a long sequential task (risotto): no few features tell every demonstrated situation
        # apart, so the task also sees the whole state as one feature (see whole_value).
        # Which features tell the situations apart is the demonstrations', not an instructor's:
        # chosen once with their own weights and shared by every instructor's policy (which
        # then skips the bounded diagram the shared policy already found wanting)
        if key not in seg.graphs:
            own_rows = [(s, o, own[di]) for di, one in per_top for s, o in one]
            own_rows = [({f: v for f, v in s.items() if f not in hidden_top and v is not None}, o, w)
                        for s, o, w in own_rows]
            seg.graphs[key] = {"": _situation(own_rows, feats)}
        whole = seg.graphs[key][""]
        diagrams[task] = fit(task, per_top, hidden_top, top_parents, extra=lambda s: {WHOLE: whole_value(s, whole)})
    used = _reachable(task, diagrams, subtasks)
    return HierarchicalPolicy(task, {n: d for n, d in diagrams.items() if n in used},
                              {n: s for n, s in subtasks.items() if n in used}, hidden_top, instructor, whole)


def _situation(rows: Sequence[tuple[dict, str, float]], feats: Sequence[str]) -> tuple[str, ...]:
    """The features the task's `whole state` feature combines: the fewest that tell every
    demonstrated situation apart, chosen greedily (each round the feature that breaks the least
    demonstrated weight, ties by BIC) until the demonstrations are reproduced or no feature
    helps (then every varying feature, if together they reproduce more). Features that only vary alongside others (where the robot stands, which hand holds
    what) are left out, so a new demonstration that differs only in them is still a known
    situation; with every varying feature, it would be unknown."""
    enc = encode(rows, feats)
    nf = len(enc.features)
    repro = Reproduction(enc.X, enc.w, enc.sizes)
    scorer = FamilyScorer(enc.X, enc.w, enc.sizes)
    chosen = decision_parents(scorer, range(nf), nf, max_parents=nf, reproduce=True, repro=repro, greedy=True)
    varying = tuple(i for i in range(nf) if int(enc.sizes[i]) > 1)
    if repro.inconsistency(chosen) > repro.inconsistency(varying) + 1e-9:
        # greedy stopped where no single feature helps but two together would: take them all
        chosen = varying
    return tuple(enc.features[i] for i in chosen)


def _unreproduced(d: InfluenceDiagram, rows: Sequence[tuple[dict, str, float]]) -> float:
    """Demonstrated weight at views where the diagram's tied-best options differ from the
    demonstrations' (the learner's reproduction constraint, checked on the result)."""
    groups: dict[tuple, tuple[dict, dict[str, float]]] = {}
    for s, o, w in rows:
        key = tuple(sorted((f, repr(v)) for f, v in s.items()))
        groups.setdefault(key, (s, defaultdict(float)))[1][o] += w
    bad = 0.0
    for s, opts in groups.values():
        top = max(opts.values())
        best = {o for o, w in opts.items() if w >= top - 1e-9}
        dec = d.decide(s)
        if set(dec.options) != best:
            bad += sum(opts.values())
    return bad


def _reachable(task: str, diagrams: Mapping[str, InfluenceDiagram], subtasks: Mapping[str, Subtask]) -> set[str]:
    """The task and every subtask its diagrams can call (a subtask whose every instance was
    absorbed by a longer one is dropped, it is never called)."""
    out, todo = {task}, [task]
    while todo:
        n = todo.pop()
        for o in diagrams[n].options:
            if CALL_RE.match(o):
                c = tokenize(o).head[1]
                if c in subtasks and c not in out:
                    out.add(c)
                    todo.append(c)
    return out
