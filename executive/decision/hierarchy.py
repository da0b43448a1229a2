"""The hierarchical policy the Decide node asks (seed 3.2.3, 4.1.2 step 3): a task diagram plus
one parametrised diagram per subtask, and a call stack of frames between them.

`decide()` asks the diagram of the top frame, seen through the frame's binding, and writes its
answer back in concrete names; `correct()` is Algorithm 4.1 on the diagram that decided, with the
texts written over that frame's parameters so the correction holds for every binding; `rename()`
is the operator's renaming of a subtask everywhere. Learning lives in learn_hierarchy.py, the
JSON documents in policy_io.py.

Which features the task's diagram sees: all but `hidden` (features owned by the subtasks it
calls, see learn_hierarchy.py) and, when learning needed it, a `whole state` feature (below).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace
from typing import Any

from executive.vocabulary import CALL_RE, DONE, canonical_json

from . import policy_io
from .abstraction import abstract_text, render, substitute, tokenize
from .diagram import InfluenceDiagram
from .naming import check_name
from .policy import CHOICE, Action, Choice, Frame, resolve
from .subtask import Subtask


class HierarchicalPolicy:
    """A task diagram plus subtask diagrams; implements the Policy protocol (policy.py)."""

    kind = "hierarchical"

    def __init__(self, task: str, diagrams: Mapping[str, InfluenceDiagram], subtasks: Mapping[str, Subtask],
                 hidden: Sequence[str] = (), instructor: str | None = None, whole: Sequence[str] = ()) -> None:
        if task in subtasks:
            raise ValueError(f"the task '{task}' and a subtask share a name")
        missing = [n for n in [task, *subtasks] if n not in diagrams]
        if missing:
            raise ValueError(f"no diagram for {missing}")
        self.task = task
        self.diagrams: dict[str, InfluenceDiagram] = dict(diagrams)
        self.subtasks: dict[str, Subtask] = dict(subtasks)
        self.hidden = tuple(hidden)
        self.instructor = instructor
        self.whole = tuple(whole)  # features the task's `whole state` feature combines (learn_policy)

    # -- the interface the Decide node calls --------------------------------------------------
    def root(self) -> Frame:
        return Frame(self.task)

    def view(self, name: str, state: Mapping[str, Any], binding: Mapping[str, str] | None = None) -> dict:
        """What the diagram `name` sees of a concrete state under a binding."""
        if name == self.task:
            out = {f: v for f, v in state.items() if f not in self.hidden and v is not None}
            if self.whole:
                out[WHOLE] = whole_value(state, self.whole)
            return out
        return self.subtasks[name].view(state, binding or {})

    def decide(self, state: Mapping[str, Any], stack: Sequence[Frame]) -> Choice:
        frame = stack[-1]
        binding = frame.bound
        d = self.diagrams[frame.diagram].decide(self.view(frame.diagram, state, binding))
        utilities = {substitute(o, binding): u for o, u in d.utilities.items()}
        if d.kind != CHOICE:
            return Choice(d.kind, options=tuple(substitute(o, binding) for o in d.options),
                          diagram=frame.diagram, utilities=utilities)
        text = substitute(d.option, binding)
        if d.option == DONE:
            action = Action.FINISH if len(stack) == 1 else Action.RETURN
        elif CALL_RE.match(text):
            action = Action.CALL
        else:
            action = Action.INSTRUCTION
        return Choice(CHOICE, action, text, (text,), frame.diagram, utilities)

    def choices(self, stack: Sequence[Frame]) -> list[str]:
        """Every option the deciding diagram knows, bound to the frame (what a help request offers)."""
        frame = stack[-1]
        return [substitute(o, frame.bound) for o in self.diagrams[frame.diagram].options]

    def parse_call(self, call_text: str) -> tuple[Subtask, tuple[str, ...]]:
        m = CALL_RE.match(call_text)
        if not m:
            raise KeyError(f"'{call_text}' is not a subtask call (name(arg, ...))")
        tok = tokenize(call_text)
        st = self.subtasks.get(tok.head[1])
        if st is None:
            known = ", ".join(s.signature for s in self.subtasks.values()) or "none"
            raise KeyError(f"'{tok.head[1]}' is not a known subtask; known: {known}")
        if len(tok.args) != len(st.params):
            raise KeyError(f"{st.signature} takes {len(st.params)} arguments, '{call_text}' gives {len(tok.args)}")
        return st, tok.args

    def frame_for_call(self, call_text: str, stack: Sequence[Frame] = ()) -> Frame:
        st, args = self.parse_call(call_text)
        return Frame(st.name, tuple(zip(st.params, args)), st.call(args))

    def correct(self, state: Mapping[str, Any], stack: Sequence[Frame], new_text: str,
                wrong_text: str | None = None) -> list[str]:
        """Algorithm 4.1 on the diagram of the frame that decided; returns the changed diagram's name.

        Inside a subtask the texts are rewritten over its parameters, so the correction holds for
        every binding. Any option is accepted at any level (a primitive where the options were
        calls becomes a new option there); a call must name a known subtask with its arity.
        """
        given = list(stack)
        stack = self._deciding_stack(state, given, wrong_text)
        if len(stack) > len(given) and not _fits(new_text, stack[-1].bound):
            # the subtask was entered at this very decision and the correction is not a step of
            # it (it acts on something the call was not given): the call itself was wrong
            wrong_text = stack[len(given)].call
            stack = given
        frame = stack[-1]
        binding = frame.bound
        new_text = new_text.strip()
        if CALL_RE.match(new_text):
            self.parse_call(new_text)
        elif new_text != DONE:
            tokenize(new_text)
        d = self.diagrams[frame.diagram]
        new = abstract_text(new_text, binding)
        wrong = abstract_text(wrong_text, binding) if wrong_text else None
        if wrong not in d.options:
            wrong = None
        self.diagrams[frame.diagram] = d.update(self.view(frame.diagram, state, binding), new, wrong_option=wrong)
        return [frame.diagram]

    def _deciding_stack(self, state: Mapping[str, Any], stack: Sequence[Frame], wrong_text: str | None) -> list[Frame]:
        """The stack whose top frame chose `wrong_text` at `state`: a caller that recorded the stack
        before the Decide node pushed the subtask's frame still gets the subtask corrected."""
        stack = list(stack)
        if not wrong_text:
            return stack
        wrong = wrong_text.strip()
        walk = list(stack)
        c = resolve(self, state, walk, stop=lambda c: c.text == wrong)
        return walk if c.chosen and c.text == wrong else stack

    # -- operator actions ---------------------------------------------------------------------
    def rename(self, old: str, new: str) -> None:
        """Rename a subtask everywhere (its diagram, every call of it); its decisions stay."""
        if old not in self.subtasks:
            raise KeyError(f"no subtask '{old}'; known: {', '.join(sorted(self.subtasks)) or 'none'}")
        check_name(new)
        if new == old:
            return
        if new in self.subtasks or new == self.task:
            raise ValueError(f"the name '{new}' is taken")

        def ren(text: str) -> str:
            if not CALL_RE.match(text):
                return text
            t = tokenize(text)
            return render(("c", new, t.head[2]), t.args) if t.head[1] == old else text

        self.diagrams = {(new if n == old else n): d.with_options(ren) for n, d in self.diagrams.items()}
        self.subtasks = {(new if n == old else n): replace(s, name=new if n == old else s.name,
                                                            template=tuple(ren(t) for t in s.template))
                         for n, s in self.subtasks.items()}

    def library(self) -> dict[str, tuple[Subtask, InfluenceDiagram]]:
        """The subtasks with their diagrams, as `learn_policy(library_subtasks=...)` takes them."""
        return {n: (s, self.diagrams[n]) for n, s in self.subtasks.items()}

    # -- serialisation (the documents are policy_io's) -------------------------------------
    def to_dict(self) -> dict:
        return policy_io.bundle(self.task, self.instructor, self.hidden, self.whole, self.subtasks, self.diagrams)

    def to_json(self) -> str:
        return canonical_json(self.to_dict())

    @classmethod
    def from_dict(cls, obj: Mapping) -> "HierarchicalPolicy":
        return cls(**policy_io.unbundle(obj))

    @classmethod
    def from_json(cls, text: str) -> "HierarchicalPolicy":
        return cls(**policy_io.unbundle(policy_io.loads(text, "hierarchical policy")))

    def parts(self) -> dict[str, str]:
        """One JSON document per diagram (the diagram plus what the policy needs to use it), so the
        library can version each diagram on its own; `from_parts` puts them back together."""
        return policy_io.parts(self.task, self.instructor, self.hidden, self.whole, self.subtasks, self.diagrams)

    @classmethod
    def from_parts(cls, parts: Mapping[str, str]) -> "HierarchicalPolicy":
        return cls(**policy_io.unparts(parts))

    def __repr__(self) -> str:
        subs = ", ".join(s.signature for s in self.subtasks.values())
        return f"HierarchicalPolicy({self.task!r}, subtasks=[{subs}])"


def _fits(text: str, binding: Mapping[str, str]) -> bool:
    """Whether a concrete option can be written over a frame's parameters (acts only on bound names)."""
    text = text.strip()
    if text == DONE:
        return True
    bound = set(binding.values())
    return all(n in bound for n in tokenize(text).names)


WHOLE = "whole state"


def whole_value(state: Mapping[str, Any], features: Sequence[str]) -> str:
    """The task-level `whole state` feature: the values of the features that vary in the
    demonstrations, as one text. Added only when the task's diagram, bounded to a few decision
    parents, cannot reproduce its demonstrations: a recipe of sixty decisions is told apart by
    what is in the pan, what is chopped, where things are and whether the rice was stirred all
    together, and no small subset of those features does it (risotto: 8 parents leave 40% of the
    demonstrated decisions unreproduced). With it, a state seen in a demonstration gets that
    demonstration's choice, a state never seen is unknown (a help request), and a correction
    changes the decision in exactly the corrected situation, so a corrected run repeats."""
    return "; ".join(f"{f}={state.get(f)}" for f in features)
