"""From the library's records to policies and back: what `learn`, `execute` and the daemon share.

A task's policy is hierarchical (seed 4.1.2): subtasks found in its demonstrations (and reused
from other tasks in the library) each get a parametrised diagram, and the task's diagram chooses
among primitive instructions, subtask calls and `done`. Evidence is every executed step of every
complete demonstration (refused and undone steps are not evidence) plus the terminal `done`;
corrections made during autonomous runs are replayed through Algorithm 4.1 after learning, so a
relearn never forgets them. Besides the shared policy, each instructor gets one in which their
own demonstrations weigh heavily (seed 6.4.3).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from executive.decision import HierarchicalPolicy, InfluenceDiagram, Policy, SubtaskMatcher, learn, learn_policy
from executive.decision import policy_from_json
from executive.decision.policy import Frame
from executive.memory import Library


class NothingToLearn(ValueError):
    pass


@dataclass
class LearnReport:
    task: str
    version: int
    demonstrations: int
    corrections: int
    rows: int
    policy: HierarchicalPolicy
    instructors: dict[str, int] = field(default_factory=dict)  # instructor → version of their policy

    @property
    def diagram(self):
        return self.policy.diagrams[self.policy.task]

    def to_json(self) -> dict:
        d = self.diagram
        return {"task": self.task, "version": self.version, "demonstrations": self.demonstrations,
                "corrections": self.corrections, "rows": self.rows, "features": list(d.features),
                "decision_parents": list(d.decision_parents), "options": len(d.options),
                "subtasks": sorted(s.signature for s in self.policy.subtasks.values()),
                "hidden": list(self.policy.hidden), "instructors": self.instructors}


def demonstrations(library: Library, task: str, *, include_failed: bool = False) -> list[dict]:
    """Complete demonstrations as the learner takes them: executed (state, instruction) steps.

    A step run inside a selected subtask (`parent` set) is represented by its call, once.
    Demonstrations that did not reach the goal are left out unless `include_failed`.
    """
    demos = []
    for record in library.demonstrations(task, complete_only=True):
        if record.failed and not include_failed:
            continue
        steps: list[tuple[dict, str]] = []
        inside = False
        for step in record.steps:
            if not step.learnable:
                continue
            if step.parent:
                if not (inside and steps[-1][1] == step.parent):
                    steps.append((dict(step.state_before), step.parent))
                inside = True
                continue
            inside = False
            steps.append((dict(step.state_before), step.instruction))
        if steps:
            demos.append({"steps": steps, "instructor": record.instructor})
    return demos


def corrections(library: Library, task: str) -> list[dict]:
    """The corrections still in force (withdrawn ones are left out), oldest first."""
    return [c.data for c in library.corrections(task) if c.data.get("state") is not None]


def frames_from_json(frames: list[dict] | None) -> list[Frame]:
    return [Frame(f["diagram"], tuple(tuple(b) for b in f.get("binding", ())), f.get("call")) for f in frames or []]


def frames_to_json(stack: list[Frame]) -> list[dict]:
    return [{"diagram": f.diagram, "binding": [list(b) for b in f.binding], "call": f.call} for f in stack]


def _replay(policy: Policy, fixes: list[dict]) -> int:
    applied = 0
    for fix in fixes:
        stack = frames_from_json(fix.get("stack")) or [policy.root()]
        if stack[0].diagram != policy.task:
            continue
        try:
            policy.correct(fix["state"], stack, fix["text"], fix.get("replaces"))
            applied += 1
        except (KeyError, ValueError):
            continue  # a correction naming a subtask that no longer exists
    return applied


def task_policies(library: Library, *, exclude: str | None = None) -> list[Policy]:
    """The shared hierarchical policy of every task in the library (but `exclude`)."""
    out = []
    for name in library.diagram_names(kind="task"):
        if name == exclude:
            continue
        try:
            policy = load_policy(library, name)
        except (NothingToLearn, ValueError):
            continue
        out.append(policy)
    return out


def other_subtasks(library: Library, task: str) -> list[Policy]:
    """Policies of other tasks, whose subtasks a new task may reuse (life-long learning)."""
    from executive.session.fleet import imported_policy  # subtasks pulled from other robots (fleet.py)
    own = [p for p in task_policies(library, exclude=task) if p.subtasks]
    pulled = imported_policy(library, exclude={n for p in own for n in p.subtasks})
    return own + ([pulled] if pulled else [])


def subtask_library(library: Library):
    """Every subtask the library knows, across tasks: (SubtaskMatcher, a policy able to run them).

    What a teaching session offers (seed 5.6) and runs when the instructor selects one. None, None
    when nothing has been learned yet.
    """
    known: dict = {}
    for policy in task_policies(library):
        for sub, pair in policy.library().items():
            known.setdefault(sub, pair)
    from executive.session.fleet import imported_policy  # subtasks pulled from other robots (fleet.py)
    pulled = imported_policy(library, exclude=known)
    for sub, pair in (pulled.library() if pulled else {}).items():
        known.setdefault(sub, pair)
    if not known:
        return None, None
    root: InfluenceDiagram = learn([({}, "done")])
    runner = HierarchicalPolicy("library", {**{n: d for n, (_s, d) in known.items()}, "library": root},
                                {n: s for n, (s, _d) in known.items()})
    return SubtaskMatcher(known), runner


def _keep_names(policy: HierarchicalPolicy, library: Library, task: str) -> None:
    """A relearned subtask with the same steps as one the operator renamed keeps the operator's name."""
    try:
        previous = load_policy(library, task)
    except NothingToLearn:
        return
    keep_names_from(policy, previous)


def keep_names_from(policy: HierarchicalPolicy, previous) -> None:
    """`_keep_names` from a policy read beforehand (the on-line learner's worker has no library)."""
    if not isinstance(previous, HierarchicalPolicy):
        return
    names = {tuple(st.flat): name for name, st in previous.subtasks.items()}
    for name, st in list(policy.subtasks.items()):
        old = names.get(tuple(st.flat))
        if old and old != name and old not in policy.subtasks:
            policy.rename(name, old)


def learn_task(library: Library, task: str, *, instructors: bool | list[str] = True,
               include_failed: bool = False) -> LearnReport:
    """Learn the task's shared policy (and, with `instructors`, every instructor's own, or those
    listed) from everything the library holds, and store each as a new version.

    Work that did not change is not redone: segmentation (the subtasks and their instances) is
    cached in memory by the demonstrations' content and shared by the shared policy and every
    instructor's, so a relearn in the same process after one more demonstration costs one
    segmentation and the diagrams' searches (see docs/decision.md, "Learning speed").
    Demonstrations that did not reach the goal are left out unless `include_failed`.
    """
    demos = demonstrations(library, task, include_failed=include_failed)
    if not demos:
        known = ", ".join(library.tasks()) or "none"
        raise NothingToLearn(f"no complete demonstrations of task '{task}' in the library (tasks with records: {known});"
                             " record some with `executive demonstrate SCENARIO --script FILE`")
    reuse = other_subtasks(library, task) or None
    fixes = corrections(library, task)
    policy = learn_policy(demos, task=task, library_subtasks=reuse)
    _keep_names(policy, library, task)
    applied = _replay(policy, fixes)
    meta = {"format": "hierarchical", "demonstrations": len(demos), "corrections": applied,
            "subtasks": sorted(policy.subtasks), "hidden": list(policy.hidden)}
    version = library.save_diagram(task, policy.to_json(), meta=meta)
    for name, part in policy.parts().items():
        if name in policy.subtasks:
            library.save_diagram(name, part, kind="subtask", meta={"learned_in": task})
    per = {}
    everyone = sorted({d["instructor"] for d in demos if d["instructor"]})
    chosen = everyone if instructors is True else [w for w in everyone if instructors and w in instructors]
    for who in chosen:
        own = learn_policy(demos, task=task, library_subtasks=reuse, instructor=who)
        _keep_names(own, library, task)
        _replay(own, [f for f in fixes if f.get("instructor") == who])
        per[who] = library.save_diagram(task, own.to_json(), instructor=who, meta={**meta, "instructor": who})
    rows = sum(len(d["steps"]) for d in demos)
    return LearnReport(task, version, len(demos), applied, rows, policy, per)


def update_with(library: Library, task: str, record_id: str | None = None) -> LearnReport:
    """The incremental entry point for on-line learning: call it after a demonstration of `task`
    was stored (`record_id`, the finished record) or a correction was recorded (no record).

    Relearns the shared policy and the policy of the instructor who gave that demonstration
    (with a correction: only the shared one), stores both as new versions and returns the
    report; the next `load_policy` (the next run) uses them. The other instructors' policies
    keep their version until the next `learn_task` (`executive learn`): one more demonstration
    is background (weight 1) to them, their own demonstrations weigh 10.

    Cost, measured in bench/decision.py: one segmentation of all demonstrations plus the
    searches of the diagrams whose rows changed; the rest is cached in memory by content, so
    a daemon that keeps running learns faster than a fresh `executive learn` process. Safe to
    run in a background thread (it reads the library and writes new versions only; learning
    itself touches no shared state but the content-keyed caches, which only ever gain entries).
    """
    who: list[str] = []
    if record_id is not None:
        record = library.record(record_id)
        if record.info.task != task:
            raise ValueError(f"record {record_id} is a demonstration of '{record.info.task}', not of '{task}'")
        if record.info.instructor:
            who = [record.info.instructor]
    return learn_task(library, task, instructors=who)


def load_policy(library: Library, task: str, *, version: int | None = None, instructor: str | None = None):
    if version is None and instructor is None:
        # the shared policy: the newest version not tailored to one instructor
        shared = [v["version"] for v in library.diagram_versions(task) if v["instructor"] is None]
        version = max(shared) if shared else None
    found = library.load_diagram(task, version=version, instructor=instructor)
    if found is None:
        who = f" for instructor '{instructor}'" if instructor else ""
        raise NothingToLearn(f"no diagram for task '{task}'{who}; run `executive learn {task}` first")
    return policy_from_json(found[1], task)


def saver(library: Library, task: str, policy, instructor: str | None = None, source: str = "correction"):
    """A callback that stores every on-line update as a new version of the task's policy."""
    def save(_name: str, _diagram) -> None:
        library.save_diagram(task, policy.to_json(), instructor=instructor,
                             meta={"format": policy.kind,
                                   "source": source})
    return save
