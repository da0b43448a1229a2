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


def keep_names_from(policy: HierarchicalPolicy, previous) -> None:
    """A relearned subtask with the same steps as one of `previous` (read beforehand: the
    on-line learner's worker has no library) keeps `previous`'s name, e.g. one the operator gave."""
    if not isinstance(previous, HierarchicalPolicy):
        return
    names = {tuple(st.flat): name for name, st in previous.subtasks.items()}
    for name, st in list(policy.subtasks.items()):
        old = names.get(tuple(st.flat))
        if old and old != name and old not in policy.subtasks:
            policy.rename(name, old)


@dataclass
class Update:
    """What relearning a task needs, read from the library on the thread that owns it: plain
    data and fresh policy objects, so the learning itself (`compute_update`) needs no library
    and can run in the daemon's background worker (SQLite stays on the main thread)."""

    task: str
    demos: list[dict]
    fixes: list[dict]  # the corrections in force, oldest first (their stored payloads)
    reuse: list[Policy] | None  # other tasks' policies, whose subtasks may be reused
    previous: object | None  # the task's current shared policy, whose subtask names are kept
    instructors: list[str]  # whose own policy is relearned (each has demonstrations here)
    used: frozenset[str] = frozenset()  # ids of the corrections replayed


@dataclass
class Updated:
    """The policies `compute_update` learned, for `store_update`."""

    update: Update
    policy: HierarchicalPolicy
    applied: int  # corrections replayed into the shared policy
    own: dict[str, HierarchicalPolicy]


def read_update(library: Library, task: str, *, instructors: bool | list[str] = True,
                include_failed: bool = False) -> Update:
    """Everything `compute_update` needs (raises NothingToLearn without usable demonstrations).
    `instructors`: True for every instructor with demonstrations, else those listed that have some."""
    demos = demonstrations(library, task, include_failed=include_failed)
    if not demos:
        known = ", ".join(library.tasks()) or "none"
        raise NothingToLearn(f"no complete demonstrations of task '{task}' in the library (tasks with records: {known});"
                             " record some with `executive demonstrate SCENARIO --script FILE`")
    try:
        previous = load_policy(library, task)
    except NothingToLearn:
        previous = None
    fixes = [c for c in library.corrections(task) if c.data.get("state") is not None]
    everyone = sorted({d["instructor"] for d in demos if d["instructor"]})
    chosen = everyone if instructors is True else [w for w in everyone if instructors and w in instructors]
    return Update(task, demos, [c.data for c in fixes], other_subtasks(library, task) or None, previous, chosen,
                  frozenset(c.id for c in fixes))


def compute_update(u: Update) -> Updated:
    """The learning: no library, no world. The shared policy and each listed instructor's own
    (their demonstrations weigh INSTRUCTOR_WEIGHT), relearned subtasks keeping the names the
    previous policy gave them, the corrections in force replayed (an instructor's own policy
    replays that instructor's). Segmentation and diagram searches are cached in memory by
    content (decision/learn_hierarchy.py), so a process that keeps running (the daemon) pays
    only for what the new demonstration changed."""
    policy = learn_policy(u.demos, task=u.task, library_subtasks=u.reuse)
    keep_names_from(policy, u.previous)
    applied = _replay(policy, u.fixes)
    own = {}
    for who in u.instructors:
        mine = learn_policy(u.demos, task=u.task, library_subtasks=u.reuse, instructor=who)
        keep_names_from(mine, policy)  # the shared policy's names, which kept the previous ones
        _replay(mine, [f for f in u.fixes if f.get("instructor") == who])
        own[who] = mine
    return Updated(u, policy, applied, own)


def store_update(library: Library, done: Updated, meta: dict | None = None) -> LearnReport:
    """Store the learned policies as new versions (the shared one, its subtasks, each instructor's)."""
    u, policy = done.update, done.policy
    meta = {"format": "hierarchical", "demonstrations": len(u.demos), "corrections": done.applied,
            "subtasks": sorted(policy.subtasks), "hidden": list(policy.hidden), **(meta or {})}
    version = library.save_diagram(u.task, policy.to_json(), meta=meta)
    for name, part in policy.parts().items():
        if name in policy.subtasks:
            library.save_diagram(name, part, kind="subtask", meta={"learned_in": u.task})
    per = {who: library.save_diagram(u.task, own.to_json(), instructor=who, meta={**meta, "instructor": who})
           for who, own in done.own.items()}
    rows = sum(len(d["steps"]) for d in u.demos)
    return LearnReport(u.task, version, len(u.demos), done.applied, rows, policy, per)


def learn_task(library: Library, task: str, *, instructors: bool | list[str] = True,
               include_failed: bool = False) -> LearnReport:
    """Learn the task's shared policy (and, with `instructors`, every instructor's own, or those
    listed) from everything the library holds, and store each as a new version.

    Work that did not change is not redone: segmentation (the subtasks and their instances) is
    cached in memory by the demonstrations' content and shared by the shared policy and every
    instructor's, so a relearn in the same process after one more demonstration costs one
    segmentation and the diagrams' searches (see docs/decision.md, "Learning speed").
    Demonstrations that did not reach the goal are left out unless `include_failed`.
    The same three steps as the daemon's on-line learner (session/online.py), in one thread.
    """
    u = read_update(library, task, instructors=instructors, include_failed=include_failed)
    return store_update(library, compute_update(u))


def update_with(library: Library, task: str, record_id: str | None = None, *,
                instructor: str | None = None) -> LearnReport:
    """The incremental entry point for on-line learning: call it after a demonstration of `task`
    was stored (`record_id`, the finished record) or a correction was recorded (no record;
    `instructor`, who corrected).

    Relearns the shared policy and the policy of the instructor who gave that demonstration or
    correction (if they have demonstrations of the task), stores them as new versions and
    returns the report; the next `load_policy` (the next run) uses them. The other instructors'
    policies keep their version until the next `learn_task` (`executive learn`): one more
    demonstration is background (weight 1) to them, their own demonstrations weigh 10.

    Cost, measured in bench/decision.py: one segmentation of all demonstrations plus the
    searches of the diagrams whose rows changed; the rest is cached in memory by content, so
    a process that keeps running learns faster than a fresh `executive learn` process. The
    daemon runs the same three steps (read_update, compute_update, store_update) split
    between its main thread (library) and its background worker (compute_update).
    """
    who = [instructor] if instructor else []
    if record_id is not None:
        record = library.record(record_id)
        if record.info.task != task:
            raise ValueError(f"record {record_id} is a demonstration of '{record.info.task}', not of '{task}'")
        who = [record.info.instructor] if record.info.instructor else []
    return store_update(library, compute_update(read_update(library, task, instructors=who)))


def _no_diagram(library: Library, task: str, version: int | None, instructor: str | None) -> str:
    """Why there is no policy to run, and what there is instead: a mistyped task (`hanoii`) or instructor
    would otherwise only be told to learn a task that was never taught."""
    who = f" for instructor '{instructor}'" if instructor else ""
    text = f"no diagram for task '{task}'{who}; run `executive learn {task}` first"
    versions = library.diagram_versions(task)
    own = sorted({v["instructor"] for v in versions if v["instructor"] is not None})
    if instructor is not None and versions:
        return (f"{text}; instructors with their own diagram of {task}: {', '.join(own) or 'none'}"
                " (or leave the instructor out for the shared one)")
    if version is not None and versions:
        shared = sorted({v["version"] for v in versions if v["instructor"] is None})
        return f"no version {version} of task '{task}'; its versions: {', '.join(map(str, shared))}"
    tasks = library.diagram_names("task")
    return f"{text}; tasks with a diagram: {', '.join(tasks) if tasks else 'none yet'}"


def load_policy(library: Library, task: str, *, version: int | None = None, instructor: str | None = None):
    if version is None and instructor is None:
        # the shared policy: the newest version not tailored to one instructor
        shared = [v["version"] for v in library.diagram_versions(task) if v["instructor"] is None]
        version = max(shared) if shared else None
    found = library.load_diagram(task, version=version, instructor=instructor)
    if found is None:
        raise NothingToLearn(_no_diagram(library, task, version, instructor))
    return policy_from_json(found[1], task)


def saver(library: Library, task: str, policy, instructor: str | None = None, source: str = "correction"):
    """A callback that stores every on-line update as a new version of the task's policy."""
    def save(_name: str, _diagram) -> None:
        library.save_diagram(task, policy.to_json(), instructor=instructor,
                             meta={"format": policy.kind,
                                   "source": source})
    return save
