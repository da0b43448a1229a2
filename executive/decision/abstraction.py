"""Abstraction (seed 4.1.1, 4.1.2 step 2): options and features relative to a subtask's parameters.

A subtask learned from `move to cup, pick up cup, move to table` must also fetch a bowl. So its
options are written over parameters (`move to A`, `pick up A`, `move to B`, `done`) and its
features are relative to them: the parameter's own feature (`A` → `right gripper`, `B`,
`other`), and the context features (robot, grippers) with every value that names a bound object
replaced by its parameter and every other object name by `other` (`robot` → `at A` / `at other`
/ `home`). Values that name no object (`empty`, `home`, `raw`, 3, True) stay literal. At run time
a value never seen in learning is an object of the new world, hence `other`: that is what lets a
fetch learned in the kitchen run in the dining room.

Instructions are compared by their *head* (verb, relation, amount, gripper, which slots are
filled; or a call's name and arity) and their *arguments* (object, reference; a call's args).
A pour's amount is an argument too (head amount `AMOUNT_ARG`): the seed's fetch-and-pour is
one skill whatever it pours (`fetch_pour(olive oil, sauce pan, 2 tbsp)`, Figure 6.12), so the
amount becomes a parameter (`pour A into B C`). An amount names no object: it links no steps,
has no feature of its own and is never a state value to relativise.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from executive.language import LanguageError, parse, parse_option
from executive.vocabulary import CALL_RE, DONE, Instruction, SubtaskCall

#: parameter names, in order of first appearance in a pattern
LETTERS = tuple("ABCDEFGHIJKLMNOPQRSTUVWXYZ")
OTHER = "other"
NOT_A_FEATURE = "n/a"  # a parameter bound to something with no feature of its own (a peg)
#: head amount of an instruction whose amount is its last argument (pours)
AMOUNT_ARG = "#amount"
AMOUNT_VERBS = ("pour",)
_AMOUNT_TEXT = re.compile(r"^(?:all|\d+(?:\.\d+)?(?:/\d+)? (?:tbsp|cup)s?)$")
_ABSTRACT_AMOUNT = re.compile(r"^(pour .+ into .+) ([A-Z])$")


def is_amount(value: Any) -> bool:
    """Whether a value is an amount (`2 tbsp`, `1/2 cup`, `all`), never an object's name."""
    return isinstance(value, str) and bool(_AMOUNT_TEXT.match(value))

Head = tuple  # ("i", verb, relation, amount, gripper, has_obj, has_ref) | ("c", name, arity)


@dataclass(frozen=True)
class Token:
    """One instruction or call split into what it does (head) and what it does it to (args)."""

    head: Head
    args: tuple[str, ...]

    @property
    def is_call(self) -> bool:
        return self.head[0] == "c"

    @property
    def text(self) -> str:
        return render(self.head, self.args)

    @property
    def names(self) -> tuple[str, ...]:
        """The arguments that name things (a pour's amount does not)."""
        return self.args[:-1] if self.head[0] == "i" and self.head[3] == AMOUNT_ARG else self.args


def _restore_case(text: str, lowered: str | None, start: int = 0) -> tuple[str | None, int]:
    """parse() lowercases; the library's names keep their case (`bin A`), so take them back from the
    text: the first whole-word occurrence at or after `start` (never inside the verb: `chop C`).
    Returns the name and where the search for the next name starts."""
    if lowered is None:
        return None, start
    squeezed = re.sub(r"\s+", " ", text.strip())
    m = re.compile(r"(?<![^ ])" + re.escape(lowered) + r"(?![^ ])").search(squeezed.lower(), start)
    if m is None:
        return lowered, start
    return squeezed[m.start():m.end()], m.end()


def tokenize(text: str) -> Token:
    """A token for an instruction or call text; raises ValueError naming what is wrong."""
    m = CALL_RE.match(text)
    if m:
        call = parse_option(text)
        assert isinstance(call, SubtaskCall)
        return Token(("c", call.name, len(call.args)), tuple(call.args))
    m = _ABSTRACT_AMOUNT.match(re.sub(r"\s+", " ", text.strip()))
    if m is not None:
        # an abstract pour whose amount is a parameter: `pour A into B C`; tried before parse, which reads
        # a pour without an amount as pouring all, into a thing named 'B C'
        return _with_amount(tokenize(m.group(1) + " all"), m.group(2))
    try:
        ins = parse(text)
    except LanguageError as exc:
        raise ValueError(f"not an instruction or subtask call: {text!r} ({exc})") from None
    obj, end = _restore_case(text, ins.obj)
    ref, _ = _restore_case(text, ins.ref, end)
    head = ("i", ins.verb, ins.relation, ins.amount, ins.gripper, obj is not None, ref is not None)
    tok = Token(head, tuple(a for a in (obj, ref) if a is not None))
    if ins.verb in AMOUNT_VERBS and ins.amount is not None:
        return _with_amount(tok, ins.amount)
    return tok


def _with_amount(tok: Token, amount: str) -> Token:
    h = tok.head
    base = tok.args[:-1] if h[3] == AMOUNT_ARG else tok.args
    return Token((h[0], h[1], h[2], AMOUNT_ARG, *h[4:]), (*base, amount))


def render(head: Head, args: Sequence[str]) -> str:
    if head[0] == "c":
        return SubtaskCall(head[1], tuple(args)).text
    _, verb, relation, amount, gripper, has_obj, has_ref = head
    it = iter(args)
    obj = next(it) if has_obj else None
    ref = next(it) if has_ref else None
    if amount == AMOUNT_ARG:
        amount = next(it)
    return Instruction(verb, obj, relation, ref, amount, gripper).text


def abstract_window(tokens: Sequence[Token]) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """(pattern, values): arguments renamed A, B, … by first appearance; equal names share a letter
    (Algorithm 4.3's feature pattern: which roles repeat)."""
    names: dict[str, str] = {}
    pattern = []
    for t in tokens:
        args = []
        for a in t.args:
            if a not in names:
                names[a] = LETTERS[len(names)]
            args.append(names[a])
        pattern.append(render(t.head, args))
    return tuple(pattern), tuple(names)


def connected(tokens: Sequence[Token]) -> bool:
    """The steps form one piece of work: every step is linked to the others through the names it
    acts on, where a step taken while carrying something (after `pick up A`, before `put A …`)
    also acts on what it carries — so `move to A, pick up A, move to B` (the seed's fetch) is one
    piece of work, while two unrelated actions that happen to follow each other are not."""
    if not tokens or not any(t.names for t in tokens):
        return False
    held: set[str] = set()
    links: list[set[str]] = []
    for t in tokens:
        links.append(set(t.names) | held)
        if t.head[:2] == ("i", "pick up"):
            held |= set(t.args[:1])
        elif t.head[:2] == ("i", "put"):
            held -= set(t.args[:1])
    reached = {0}
    names = set(links[0])
    grew = True
    while grew:
        grew = False
        for i, l in enumerate(links):
            if i not in reached and l & names:
                reached.add(i)
                names |= l
                grew = True
    return len(reached) == len(tokens)


def unify(pattern: Sequence[Token], window: Sequence[Token], params: Sequence[str]) -> dict[str, str] | None:
    """The binding (parameter → name) under which `window` is `pattern`, or None. Injective:
    two parameters never bind the same name (A ≠ B is part of the pattern)."""
    if len(pattern) != len(window):
        return None
    binding: dict[str, str] = {}
    used: dict[str, str] = {}
    pset = set(params)
    for p, w in zip(pattern, window):
        if p.head != w.head:
            return None
        for pa, wa in zip(p.args, w.args):
            if pa not in pset:  # a constant of the pattern
                if pa != wa:
                    return None
                continue
            if binding.setdefault(pa, wa) != wa or used.setdefault(wa, pa) != pa:
                return None
    return binding


def substitute(text: str, binding: Mapping[str, str]) -> str:
    """An abstract option made concrete: `put A on B` with A=blue disk, B=right peg."""
    if text == DONE or not binding:
        return text
    t = tokenize(text)
    return render(t.head, [binding.get(a, a) for a in t.args])


def abstract_text(text: str, binding: Mapping[str, str]) -> str:
    """A concrete option written over the frame's parameters (for corrections inside a subtask)."""
    if text == DONE or not binding:
        return text
    inverse = {v: k for k, v in binding.items()}
    t = tokenize(text)
    return render(t.head, [inverse.get(a, a) for a in t.args])


@dataclass(frozen=True)
class Abstraction:
    """How a subtask sees a state: its parameters' features and the context, relative to a binding."""

    params: tuple[str, ...]
    param_features: tuple[str, ...]  # parameters that were a state feature in some instance
    context: tuple[str, ...]  # non-object features the subtask reads (robot, grippers, ...)
    literals: frozenset = field(default_factory=frozenset)  # values that name no object
    prefixes: tuple[str, ...] = ()  # "at" in "at blue disk"
    #: (P, Q): the state feature named "<P's name> <Q's name>" (`sauce pan olive oil`: how much of
    #: A is in B) is seen as the feature "B A", so a pour knows it has poured whatever it pours
    compounds: tuple[tuple[str, str], ...] = ()

    def value(self, v: Any, inverse: Mapping[str, str]) -> Any:
        if not isinstance(v, str):
            return v
        if v in inverse:
            return inverse[v]
        for p in self.prefixes:
            if v.startswith(p + " "):
                rest = v[len(p) + 1:]
                return f"{p} {inverse.get(rest, OTHER)}" if rest not in self.literals else v
        if v in self.literals:
            return v
        return OTHER

    def relative(self, state: Mapping[str, Any], binding: Mapping[str, str]) -> dict[str, Any]:
        inverse = {v: k for k, v in binding.items() if not is_amount(v)}
        out: dict[str, Any] = {}
        for p in self.param_features:
            name = binding.get(p)
            if name is None:
                continue  # unbound (a suggestion still being matched): missing, not a value
            v = state.get(name)
            out[p] = NOT_A_FEATURE if v is None else self.value(v, inverse)
        for f in self.context:
            v = state.get(f)
            if v is not None:
                out[f] = self.value(v, inverse)
        for p, q in self.compounds:
            if p in binding and q in binding:
                v = state.get(f"{binding[p]} {binding[q]}")
                out[f"{p} {q}"] = NOT_A_FEATURE if v is None else self.value(v, inverse)
        return out

    def to_dict(self) -> dict:
        out = {"params": list(self.params), "param_features": list(self.param_features),
               "context": list(self.context), "literals": sorted(self.literals, key=lambda v: (type(v).__name__, v)),
               "prefixes": list(self.prefixes)}
        if self.compounds:
            out["compounds"] = [list(c) for c in self.compounds]
        return out

    @classmethod
    def from_dict(cls, obj: Mapping) -> "Abstraction":
        return cls(tuple(obj["params"]), tuple(obj["param_features"]), tuple(obj["context"]),
                   frozenset(obj["literals"]), tuple(obj["prefixes"]),
                   tuple(tuple(c) for c in obj.get("compounds", ())))


def build_abstraction(params: Sequence[str], instances: Iterable[tuple[Sequence[Mapping], Mapping[str, str]]],
                      entities: set[str]) -> Abstraction:
    """From the instances (states seen, binding): which parameters are features, which context
    features exist, which values are literal and which prefixes wrap object names."""
    pf: set[str] = set()
    context: set[str] = set()
    literals: set = set()
    prefixes: set[str] = set()
    compounds: set[tuple[str, str]] = set()
    for states, binding in instances:
        named = [(p, n) for p, n in binding.items() if not is_amount(n)]
        for s in states:
            for p, name in binding.items():
                if name in s:
                    pf.add(p)
            for p, x in named:
                for q, y in named:
                    if p != q and f"{x} {y}" in s:
                        compounds.add((p, q))
            for f, v in s.items():
                if f in entities or v is None:
                    continue
                context.add(f)
            for v in s.values():
                if not isinstance(v, str) or v in entities:
                    continue
                head, _, rest = v.partition(" ")
                if rest and rest in entities:
                    prefixes.add(head)
                else:
                    literals.add(v)
    order = {p: i for i, p in enumerate(params)}
    return Abstraction(tuple(params), tuple(sorted(pf, key=order.__getitem__)), tuple(sorted(context)),
                       frozenset(literals), tuple(sorted(prefixes)), tuple(sorted(compounds)))
