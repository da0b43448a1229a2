"""py_trees leaves: one per basis behaviour, plus the verb check and the instruction source.

Leaves act and never decide. The instruction to run and the outcome of the last one live on the
blackboard (namespace `/executive`), so the tree's shape says what happens and the runner only
ticks it.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import py_trees
from py_trees.common import Access, Status

from executive.hw.world import World
from executive.skills.run import SkillRun
from executive.vocabulary import Instruction

#: each tree gets its own namespace under this one, so several worlds in one process never share keys
NAMESPACE = "/executive"


@dataclass
class Outcome:
    """What happened to one instruction: the leaf writes it, the recorder reads it."""

    instruction: Instruction
    status: str  # success | failed | refused
    reason: str | None = None
    retries: int = 0
    #: after a success: what the skill's effects predicted and perception did not show
    surprises: tuple[str, ...] = ()


def _client(name: str, keys: dict[str, Access], namespace: str) -> py_trees.blackboard.Client:
    bb = py_trees.blackboard.Client(name=name, namespace=namespace)
    for key, access in keys.items():
        bb.register_key(key=key, access=access)
    return bb


class InstructionSource(py_trees.behaviour.Behaviour):
    """Hands the next queued instruction to the tree.

    update(): SUCCESS with `instruction` written when one is queued; RUNNING while the queue is
    empty (the tree idles, ticking, until a command arrives).
    """

    def __init__(self, name: str = "Next instruction", *, namespace: str = NAMESPACE) -> None:
        super().__init__(name)
        self.queue: deque[Instruction] = deque()
        self.bb = _client(name, {"instruction": Access.WRITE}, namespace)

    def push(self, instruction: Instruction) -> None:
        self.queue.append(instruction)

    def update(self) -> Status:
        if not self.queue:
            self.feedback_message = "waiting for an instruction"
            return Status.RUNNING
        self.bb.instruction = self.queue.popleft()
        self.feedback_message = self.bb.instruction.text
        return Status.SUCCESS


class IsVerb(py_trees.behaviour.Behaviour):
    """SUCCESS when the current instruction's verb is `verb` (routes it to its skill leaf)."""

    def __init__(self, verb: str, *, namespace: str = NAMESPACE) -> None:
        super().__init__(f"{verb}?")
        self.verb = verb
        self.bb = _client(self.name, {"instruction": Access.READ}, namespace)

    def update(self) -> Status:
        return Status.SUCCESS if self.bb.instruction.verb == self.verb else Status.FAILURE


class SkillLeaf(py_trees.behaviour.Behaviour):
    """Runs the current instruction's skill a few motion slices per tick; never blocks.

    initialise(): called on the first tick of a run — checks preconditions and plans the motion.
    update(): advances the motion; RUNNING until the skill's status is final, then SUCCESS/FAILURE.
    terminate(new_status): INVALID means the leaf was pre-empted (pause/stop) — halt the motion.
    """

    def __init__(self, verb: str, world: World, *, slices_per_tick: int = 1, namespace: str = NAMESPACE) -> None:
        super().__init__(verb)
        self.verb = verb
        self.world = world
        self.slices_per_tick = slices_per_tick
        self.run: SkillRun | None = None
        self.bb = _client(verb, {"instruction": Access.READ, "outcome": Access.WRITE}, namespace)

    def initialise(self) -> None:
        self.run = SkillRun(self.world, self.bb.instruction)
        self.run.start()

    def update(self) -> Status:
        assert self.run is not None
        for _ in range(self.slices_per_tick):
            if self.run.step() != "running":
                break
        if self.run.status == "running":
            self.feedback_message = f"{self.run.instruction.text}: {self.run.motion.description}"  # type: ignore[union-attr]
            return Status.RUNNING
        self.bb.outcome = Outcome(self.run.instruction, self.run.status, self.run.reason, self.run.retries,
                                  tuple(self.run.surprises))
        self.feedback_message = self.run.reason or self.run.status
        return Status.SUCCESS if self.run.status == "success" else Status.FAILURE

    def terminate(self, new_status: Status) -> None:
        if new_status == Status.INVALID and self.run is not None and not self.run.final:
            self.run.halt()
            self.bb.outcome = Outcome(self.run.instruction, "failed", "halted", self.run.retries)
