"""The Decide node: at each decision point, ask the policy for the next leaf or subtask.

It decides and never acts (the Dispatch branch acts). It keeps the subtask call stack: a subtask
call pushes a frame whose diagram decides until its own `done` returns control to the caller.
When the policy answers ambiguous or unknown state, the node publishes a help request and stays
RUNNING — the tree keeps ticking, nothing moves — until an instructor's answer arrives.
"""

from __future__ import annotations

from collections.abc import Callable

import py_trees
from py_trees.common import Access, Status

from executive.bt.leaves import NAMESPACE
from executive.language import Lexicon, parse, parse_option
from executive.decision.policy import Action, Choice, Frame, Policy, resolve
from executive.vocabulary import DONE, ChosenBy, Instruction, SubtaskCall


class Decide(py_trees.behaviour.Behaviour):
    """update(): SUCCESS with `instruction` (+ `chosen_by`, `parent`) written; RUNNING while waiting for help."""

    def __init__(self, policy: Policy, lexicon: Lexicon, *, namespace: str = NAMESPACE,
                 on_help: Callable[[Choice, list[Frame]], None] | None = None) -> None:
        super().__init__("Decide")
        self.policy = policy
        self.lexicon = lexicon
        self.on_help = on_help
        self.stack: list[Frame] = [policy.root()]
        self.help: Choice | None = None
        self.answer: tuple[str, str] | None = None  # (text, chosen_by)
        self.bb = py_trees.blackboard.Client(name="Decide", namespace=namespace)
        for key in ("instruction", "chosen_by", "parent", "finished", "decision"):
            self.bb.register_key(key=key, access=Access.WRITE)
        self.bb.register_key(key="state", access=Access.READ)
        self.bb.finished = False

    def give_answer(self, text: str, chosen_by: str = "instructor") -> None:
        """The next step, decided outside the diagram: an instructor's answer or correction, or
        the re-run of a halted step after resume (which keeps who chose it)."""
        self.answer = (text, chosen_by)

    def _write(self, instruction: Instruction, chosen_by: str, decision: Choice | None) -> Status:
        self.bb.instruction = instruction
        self.bb.chosen_by = chosen_by
        self.bb.parent = self.stack[-1].call if len(self.stack) > 1 else None
        self.bb.decision = decision
        self.feedback_message = f"{chosen_by}: {instruction.text}"
        return Status.SUCCESS

    def update(self) -> Status:
        if self.answer is not None:
            text, chosen_by = self.answer
            self.answer, self.help = None, None
            option = parse_option(text, self.lexicon)
            if not isinstance(option, SubtaskCall):
                return self._write(option, chosen_by, None)
            # a subtask call as the answer: its own diagram decides from here
            self.stack.append(self.policy.frame_for_call(option.text, self.stack))
        if self.help is not None:
            self.feedback_message = f"waiting for help ({self.help.kind})"
            return Status.RUNNING
        choice = resolve(self.policy, self.bb.state, self.stack)
        if not choice.chosen:
            self.help = choice
            if self.on_help is not None:
                self.on_help(choice, list(self.stack))
            self.feedback_message = f"help: {choice.kind}"
            return Status.RUNNING
        if choice.action == Action.FINISH:
            self.bb.finished = True
            return self._write(Instruction(DONE), ChosenBy.DIAGRAM, choice)
        chosen_by = ChosenBy.DIAGRAM if len(self.stack) == 1 else ChosenBy.SUBTASK
        return self._write(parse(choice.text, self.lexicon), chosen_by, choice)
