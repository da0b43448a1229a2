"""What the robot offers during a demonstration: matching in the product (seed 4.1, Algorithm 4.2; 5.6).

Two rankings run side by side on the live instructions:
- every known subtask's diagram, seen through the bindings under which the last instructions
  are its first steps (decision.SubtaskMatcher, Algorithm 4.2's per-step rule), with partial
  bindings allowed: from the FIRST matching instruction the robot offers the subtask, its unbound
  parameters shown as `?` (`fetch_put(blue disk, ?)`) for the instructor to choose;
- every task's own diagram (decision.Matcher, Algorithm 4.2 proper) at the level it decides on:
  each time the demonstration completes a subtask call (the whole pattern typed, or a selection
  finished) or says `done`, that call is evidence for the tasks whose diagram would choose it in
  the state it started in. The ranking goes out with the suggestions (`data.tasks`), and among
  offers of equal likelihood those the most likely task uses come first.

Fleet-wide (docs/protocol.md, Fleet offers): with the daemon's fleet offers on, both rankings also
hold the other robots' skills, as their daemons serve them on `l3d/<robot>/library/**` (fetched in
the background by fleet_serve.FleetCache, read-only): their subtasks are offered with their `origin`
and `remote: true`, their tasks are ranked as `<task>@<robot>`. A local subtask (learned here or
already pulled) of the same name wins. Accepting a remote offer (demonstration `select`, or its call
typed as an instruction) pulls it into this robot's library first (`FleetRunner.frame_for_call`,
with the same provenance as `executive library pull`), then runs it.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from executive.decision import HierarchicalPolicy, Matcher, SubtaskMatcher, learn, policy_from_json
from executive.decision.abstraction import tokenize, unify
from executive.decision.policy import DONE
from executive.memory import Library
from executive.session.learning import subtask_library, task_policies

log = logging.getLogger("executive.offers")


@dataclass(frozen=True)
class _Options:
    options: tuple[str, ...]


class _TaskLevel:
    """A task policy as Algorithm 4.2's Matcher sees it: the options its own diagram picks in a state."""

    def __init__(self, policy) -> None:
        self.policy = policy

    def decide(self, state: Mapping[str, Any]) -> _Options:
        try:
            choice = self.policy.decide(state, [self.policy.root()])
        except (KeyError, ValueError):  # another robot's task on this world's features: no evidence for itself
            return _Options(())
        if choice.chosen:
            return _Options((choice.text,))
        return _Options(tuple(choice.options))


@dataclass
class Offer:
    """One suggestion as published (`suggestions` feedback, docs/protocol.md)."""

    call: str
    name: str
    parameters: dict[str, str]
    unbound: list[str]
    likelihood: float
    matched: int
    tasks: list[str] = field(default_factory=list)  # the tasks whose policy uses this subtask
    #: where a skill learned on another robot came from (fleet.py's origin); None when learned here
    origin: dict | None = None
    remote: bool = False  # offered from another robot's library: accepting it pulls it into this one

    def to_json(self) -> dict:
        out = {"call": self.call, "name": self.name, "parameters": dict(self.parameters), "unbound": list(self.unbound),
               "likelihood": self.likelihood, "matched": self.matched, "tasks": list(self.tasks)}
        if self.origin is not None:
            out.update(origin=dict(self.origin), remote=self.remote)
        return out


class LiveMatcher:
    """The teaching session's `matcher`: observe(state, instruction), reset(), suggestions(), ranking()."""

    def __init__(self, subtasks: SubtaskMatcher, policies: list, *, remote_tasks: Mapping[str, Any] | None = None,
                 origins: Mapping[str, dict] | None = None, remote: Mapping[str, Any] | None = None) -> None:
        self.subtasks = SubtaskMatcher(dict(zip(subtasks.subtasks, zip(subtasks.subtasks.values(),
                                                                          (subtasks.diagrams[n] for n in subtasks.subtasks)))),
                                       partial=True, eps=subtasks.eps)
        named = {p.task: p for p in policies} | dict(remote_tasks or {})  # remote ones keyed `<task>@<robot>`
        self.users = {name: sorted(k for k, p in named.items() if name in getattr(p, "subtasks", {}))
                      for name in self.subtasks.subtasks}
        self.origins = dict(origins or {})
        #: the remote subtasks not pulled yet (shared with the FleetRunner, which drops one once pulled)
        self.remote = remote if remote is not None else {}
        levels = {k: _TaskLevel(p) for k, p in named.items()}
        self.tasks = Matcher(levels) if levels else None
        self._pending: list[tuple[dict, str]] = []  # (state, instruction) since the last task-level step

    def reset(self) -> None:
        """A selected subtask finished (the call is observed by `observe_call`)."""
        self.subtasks.reset()
        self._pending.clear()

    def observe(self, state: Mapping[str, Any], instruction: str) -> None:
        self.subtasks.observe(state, instruction)
        if self.tasks is None:
            return
        if instruction.strip() == DONE:
            self.tasks.observe(state, DONE)
            self._pending.clear()
            return
        self._pending.append((dict(state), instruction))
        for name, st in self.subtasks.subtasks.items():  # a whole pattern typed: the task level took a step
            k = len(st.flat)
            if len(self._pending) < k:
                continue
            recent = self._pending[-k:]
            binding = unify([tokenize(t) for t in st.flat], [tokenize(t) for _s, t in recent], st.params)
            if binding is not None and set(binding) == set(st.params):
                self.observe_call(recent[0][0], st.call([binding[p] for p in st.params]))
                return

    def observe_call(self, state: Mapping[str, Any], call: str) -> None:
        if self.tasks is not None:
            self.tasks.observe(state, call)
        self._pending.clear()

    def ranking(self) -> list[dict]:
        """The tasks, most likely first (Algorithm 4.2), once the demonstration has shown anything."""
        if self.tasks is None or not self.tasks.observations:
            return []
        return [{"task": t, "likelihood": round(p, 4), **({"robot": t.rsplit("@", 1)[1]} if "@" in t else {})}
                for t, p in self.tasks.ranking()]

    def suggestions(self) -> list[Offer]:
        order = {r["task"]: i for i, r in enumerate(self.ranking())}
        out = []
        for s in self.subtasks.suggestions():
            st = self.subtasks.subtasks[s.name]
            out.append(Offer(s.call, s.name, dict(s.parameters), [p for p in st.params if p not in s.parameters],
                             s.likelihood, s.matched, self.users.get(s.name, []), self.origins.get(s.name),
                             s.name in self.remote))
        best = lambda o: min((order.get(t, len(order)) for t in o.tasks), default=len(order))  # noqa: E731
        out.sort(key=lambda o: (-round(o.likelihood, 9), -o.matched, len(o.unbound), best(o), o.name))
        return out


def suggestions_text(offers: list[dict]) -> str:
    """The `suggestions` feedback's text: `known subtasks match: fetch(plate 1) (from pr2a), ...` — an
    offer from another robot's library says whose it is (terminals and logs show only the text)."""
    return "known subtasks match: " + ", ".join(
        o["call"] + (f" (from {o['origin'].get('robot')})" if o.get("remote") and o.get("origin") else "")
        for o in offers)


class FleetRunner(HierarchicalPolicy):
    """The policy a demonstration runs selected subtasks with: this library's, and the remote ones
    offered from other robots, each pulled into this library the moment the instructor accepts it
    (TeachingSession.select asks `frame_for_call` before anything moves, so a pull that fails refuses
    the selection with why, and nothing runs)."""

    def __init__(self, *args, remote: dict[str, dict], pull: Callable[[dict], None], **kw) -> None:
        super().__init__(*args, **kw)
        self.remote = remote  # name -> the document its robot served (shared with the LiveMatcher)
        self._pull = pull

    def frame_for_call(self, call_text: str, stack=()):
        frame = super().frame_for_call(call_text, stack)  # a malformed call is refused before any pull
        doc = self.remote.get(frame.diagram)
        if doc is not None:
            self._pull(doc)
            self.remote.pop(frame.diagram, None)
        return frame


_PARSED: dict[tuple, Any] = {}  # (robot, task, version) -> another robot's task policy, parsed once


def _remote_task(robot: str, name: str, doc: Mapping[str, Any]):
    key = (robot, name, doc.get("version"))
    if key not in _PARSED:
        try:
            _PARSED[key] = policy_from_json(doc["blob"], name)
        except (KeyError, ValueError, TypeError):
            _PARSED[key] = None
        while len(_PARSED) > 64:
            _PARSED.pop(next(iter(_PARSED)))
    return _PARSED[key]


def _pulled_origins(library: Library) -> dict[str, dict]:
    out = {}
    for name in library.diagram_names(kind="subtask"):
        origin = (library.diagram_versions(name)[-1].get("meta") or {}).get("origin")
        if isinstance(origin, Mapping):
            out[name] = dict(origin)
    return out


def offers_for(library: Library, fleet=None):
    """(LiveMatcher, a policy able to run the subtasks) for a demonstration; (None, None) when neither
    the library nor (with `fleet`, the daemon's fleet_serve.FleetQueryables) the fleet knows a subtask.
    Read on the main thread (SQLite); the fleet's part is the cache's snapshot, no network."""
    from executive.session.fleet import FleetError, _part_subtask, announce_pull, store
    matcher, _runner = subtask_library(library)
    known = {n: (matcher.subtasks[n], matcher.diagrams[n]) for n in matcher.subtasks} if matcher else {}
    origins = _pulled_origins(library)
    remote: dict[str, dict] = {}
    remote_tasks: dict[str, Any] = {}
    for robot, skills in sorted((fleet.remote() if fleet is not None else {}).items()):
        for name, doc in sorted(skills.get("subtasks", {}).items()):
            if name in known or name == "library":  # a local skill of that name wins (or it is pulled already)
                continue
            try:
                known[name] = _part_subtask(doc["blob"])
            except (KeyError, ValueError, TypeError):
                log.warning("robot %s served a subtask %s that is not a subtask part", robot, name)
                continue
            remote[name], origins[name] = doc, dict(doc.get("origin") or {"robot": robot, "name": name})
        for name, doc in sorted(skills.get("tasks", {}).items()):
            policy = _remote_task(robot, name, doc)
            if policy is not None:
                remote_tasks[f"{name}@{robot}"] = policy
    if not known:
        return None, None

    def pull(doc: dict) -> None:
        try:
            out = store(library, doc)
        except FleetError as exc:
            raise KeyError(str(exc)) from None
        announce_pull(fleet.feedback, out, "accepted during the demonstration")

    runner = FleetRunner("library", {**{n: d for n, (_s, d) in known.items()}, "library": learn([({}, "done")])},
                         {n: s for n, (s, _d) in known.items()}, remote=remote, pull=pull)
    live = LiveMatcher(SubtaskMatcher(known), task_policies(library), remote_tasks=remote_tasks, origins=origins,
                       remote=remote)
    return live, runner


def pull_answer(daemon, req: Mapping[str, Any]) -> dict:
    """The page's pull (`library` query, action `pull`), on the daemon's main thread: `req["document"]`
    was fetched from robot `from` by the daemon itself (fleet_serve.with_pull), never sent by the client.
    Stores it with its origin, tells every watcher, and lets a demonstration in progress offer it."""
    robot, name = req.get("from"), req.get("name")
    doc = req.get("document")
    if not isinstance(doc, Mapping) or not doc.get("ok"):
        return {"ok": False, "error": (doc or {}).get("error") if isinstance(doc, Mapping) else
                f"robot {robot!r} did not send {name!r}"}
    from executive.session.fleet import FleetError, announce_pull, store
    try:
        out = store(daemon.library, doc)
    except FleetError as exc:
        return {"ok": False, "error": str(exc)}
    pulled = announce_pull(daemon.feedback, out)
    if daemon.teach is not None and out["stored"]:  # the demonstration in progress offers it from now on
        daemon.teach.matcher, daemon.teach.library_policy = offers_for(daemon.library, daemon.fleet)
    return {"ok": True, "pulled": pulled}
