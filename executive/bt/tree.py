"""The executive's behaviour tree and the runner that ticks it.

    Execute instruction (Sequence, memory)
    ├── Next instruction        (InstructionSource: the instructor's queue)
    └── Dispatch (Selector)
        ├── move to (Sequence) ── move to? ── move to   (IsVerb guard, SkillLeaf)
        ├── pick up (Sequence) ── pick up? ── pick up
        └── …one branch per basis behaviour the scenario allows

One pass of the root runs one instruction. The runner ticks until the root leaves RUNNING and
returns the Outcome the leaf wrote; `halt()` pre-empts the running leaf (its terminate runs).
"""

from __future__ import annotations

import itertools

import py_trees
from py_trees.common import Status

from executive.bt.leaves import NAMESPACE, InstructionSource, IsVerb, Outcome, SkillLeaf
from executive.hw.world import World
from executive.skills.catalog import SKILLS
from executive.vocabulary import Instruction

_ids = itertools.count()


def build_tree(world: World, *, slices_per_tick: int = 1) -> tuple[py_trees.behaviour.Behaviour, InstructionSource, str]:
    namespace = f"{NAMESPACE}/tree{next(_ids)}"
    source = InstructionSource(namespace=namespace)
    branches = []
    for verb in world.scenario.verbs:
        if verb not in SKILLS:
            continue
        branch = py_trees.composites.Sequence(verb, memory=True, children=[
            IsVerb(verb, namespace=namespace),
            SkillLeaf(verb, world, slices_per_tick=slices_per_tick, namespace=namespace)])
        branches.append(branch)
    dispatch = py_trees.composites.Selector("Dispatch", memory=False, children=branches)
    root = py_trees.composites.Sequence("Execute instruction", memory=True, children=[source, dispatch])
    return root, source, namespace


class Runner:
    """Owns one tree over one world; runs instructions through it tick by tick."""

    def __init__(self, world: World, *, slices_per_tick: int = 4) -> None:
        self.world = world
        self.root, self.source, self.namespace = build_tree(world, slices_per_tick=slices_per_tick)
        self.tree = py_trees.trees.BehaviourTree(self.root)
        self.bb = py_trees.blackboard.Client(name="runner", namespace=self.namespace)
        self.bb.register_key(key="outcome", access=py_trees.common.Access.WRITE)
        self.ticks = 0

    def unsupported(self, instruction: Instruction) -> str | None:
        if instruction.verb not in self.world.scenario.verbs:
            return f"the verb '{instruction.verb}' is not used in this world; valid: {', '.join(self.world.scenario.verbs)}"
        if instruction.verb not in SKILLS:
            return f"no basis behaviour implements '{instruction.verb}' yet"
        return None

    def submit(self, instruction: Instruction) -> None:
        self.bb.outcome = None
        self.source.push(instruction)

    def tick(self) -> Status:
        self.tree.tick()
        self.ticks += 1
        return self.root.status

    def busy(self) -> bool:
        return self.root.status == Status.RUNNING and self.source.status != Status.RUNNING

    def outcome(self) -> Outcome | None:
        return self.bb.outcome

    def execute(self, instruction: Instruction, *, max_ticks: int = 100_000) -> Outcome:
        """Submit and tick to completion (scripts and tests; the daemon ticks on its own clock)."""
        reason = self.unsupported(instruction)
        if reason:
            return Outcome(instruction, "refused", reason)
        self.submit(instruction)
        for _ in range(max_ticks):
            status = self.tick()
            if status != Status.RUNNING:
                break
        out = self.outcome()
        if out is None:
            return Outcome(instruction, "failed", f"the tree ended {status.value} without an outcome")
        return out

    def halt(self) -> None:
        """Pre-empt whatever is running (terminate(INVALID) reaches the leaf)."""
        self.root.stop(Status.INVALID)

    def show(self) -> str:
        return py_trees.display.unicode_tree(self.root, show_status=False)
