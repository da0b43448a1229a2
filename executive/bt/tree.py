"""The executive's behaviour tree and the runner that ticks it.

    Executive (Sequence, no memory: the guard is re-checked every tick)
    ├── Not paused?             (interrupt guard: fails while paused → the running leaf is halted)
    └── Step (Sequence, memory)
        ├── Next instruction    (InstructionSource: the instructor's queue) — or Decide (autonomous)
        └── Dispatch (Selector)
        ├── move to (Sequence) ── move to? ── move to   (IsVerb guard, SkillLeaf)
        ├── pick up (Sequence) ── pick up? ── pick up
        └── …one branch per basis behaviour the scenario allows

One pass of Step runs one instruction. The runner ticks until the root leaves RUNNING and
returns the Outcome the leaf wrote; `halt()` pre-empts the running leaf (its terminate runs).
"""

from __future__ import annotations

import itertools

import py_trees
from py_trees.common import Status

from executive.bt.leaves import NAMESPACE, InstructionSource, IsVerb, Outcome, SkillLeaf
from executive.hw.world import World
from executive.skills.catalog import SKILLS, load_for
from executive.vocabulary import Instruction

_ids = itertools.count()


class NotPaused(py_trees.behaviour.Behaviour):
    """The interrupt guard: FAILURE while `paused` is set on the blackboard."""

    def __init__(self, namespace: str) -> None:
        super().__init__("Not paused?")
        self.bb = py_trees.blackboard.Client(name=self.name, namespace=namespace)
        self.bb.register_key(key="paused", access=py_trees.common.Access.WRITE)
        self.bb.paused = False

    def update(self) -> Status:
        return Status.FAILURE if self.bb.paused else Status.SUCCESS


def new_namespace() -> str:
    return f"{NAMESPACE}/tree{next(_ids)}"


def build_tree(world: World, *, slices_per_tick: int = 1, source: py_trees.behaviour.Behaviour | None = None,
               namespace: str | None = None) -> tuple[py_trees.behaviour.Behaviour, py_trees.behaviour.Behaviour, str]:
    namespace = namespace or new_namespace()
    source = source or InstructionSource(namespace=namespace)
    branches = []
    for verb in (skill.verb for skill in load_for(world.scenario)):  # a verb without a skill: ScenarioError
        branch = py_trees.composites.Sequence(verb, memory=True, children=[
            IsVerb(verb, namespace=namespace),
            SkillLeaf(verb, world, slices_per_tick=slices_per_tick, namespace=namespace)])
        branches.append(branch)
    dispatch = py_trees.composites.Selector("Dispatch", memory=False, children=branches)
    step = py_trees.composites.Sequence("Step", memory=True, children=[source, dispatch])
    root = py_trees.composites.Sequence("Executive", memory=False, children=[NotPaused(namespace), step])
    return root, source, namespace


class Runner:
    """Owns one tree over one world; runs instructions through it tick by tick."""

    def __init__(self, world: World, *, slices_per_tick: int = 4, source=None, namespace: str | None = None) -> None:
        self.world = world
        self.root, self.source, self.namespace = build_tree(world, slices_per_tick=slices_per_tick, source=source,
                                                            namespace=namespace)
        self.step_node = self.root.children[1]
        self.tree = py_trees.trees.BehaviourTree(self.root)
        self.bb = py_trees.blackboard.Client(name="runner", namespace=self.namespace)
        for key in ("outcome", "paused", "state"):
            self.bb.register_key(key=key, access=py_trees.common.Access.WRITE)
        self.bb.outcome = None
        self.ticks = 0

    @property
    def paused(self) -> bool:
        return bool(self.bb.paused)

    def pause(self) -> None:
        """Set the guard; the next tick halts the running leaf (terminate(INVALID))."""
        self.bb.paused = True

    def resume(self) -> None:
        self.bb.paused = False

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

    def close(self) -> None:
        """Unregister every blackboard client of this tree and clear its keys. py_trees keeps clients
        and key values in class-level dicts, so a tree that is simply dropped stays reachable from
        there with everything its keys hold (≈190 KB per autonomous run, measured): call this when
        the tree is done."""
        clients = [self.bb] + [node.bb for node in self.root.iterate()
                               if isinstance(getattr(node, "bb", None), py_trees.blackboard.Client)]
        for client in clients:
            try:
                client.unregister(clear=True)
            except KeyError:  # already unregistered
                pass

    def busy(self) -> bool:
        """A leaf is running (not merely waiting for an instruction or an answer)."""
        return self.step_node.status == Status.RUNNING and self.source.status != Status.RUNNING

    def outcome(self) -> Outcome | None:
        return self.bb.outcome

    def execute(self, instruction: Instruction, *, max_ticks: int = 100_000) -> Outcome:
        """Submit and tick to completion (scripts and tests; the daemon ticks on its own clock)."""
        reason = self.unsupported(instruction)
        if reason:
            return Outcome(instruction, "refused", reason)
        self.submit(instruction)
        status = Status.INVALID
        for _ in range(max_ticks):
            status = self.tick()
            if self.step_node.status != Status.RUNNING:
                break
        out = self.outcome()
        if out is None:
            return Outcome(instruction, "failed", f"the tree ended {status.value} without an outcome")
        return out

    def step_done(self) -> bool:
        return self.step_node.status in (Status.SUCCESS, Status.FAILURE)

    def halt(self) -> None:
        """Pre-empt whatever is running now (terminate(INVALID) reaches the leaf)."""
        self.root.stop(Status.INVALID)

    def show(self) -> str:
        return py_trees.display.unicode_tree(self.root, show_status=False)
