"""A fleet's shared skills: what a daemon serves of its library, importing a skill, and finding one.

Every daemon serves its library read-only under `l3d/<robot>/library/**` (docs/protocol.md, Fleet):

- `l3d/<robot>/library/index`: every task and subtask with its version, provenance and the words a
  search matches (names, verbs, objects, keywords);
- `l3d/<robot>/library/task/<name>`: a task's shared policy (the hierarchical bundle, subtasks inside);
- `l3d/<robot>/library/subtask/<name>`: one subtask's diagram part (its abstraction and template).

`executive library pull --from ROBOT NAME` stores what it fetched as a new diagram version with
`meta.origin = {"robot", "instructor", "instructors", "version", "name", "kind", "learned_in"}`. A
pulled subtask is stored as a `subtask` diagram, the same part document local learning stores, and
`imported_policy` makes those parts usable: the teaching session offers and runs them
(`learning.subtask_library`) and relearning reuses them (`learning.other_subtasks`) like subtasks a
local task learned. Pulling the same (robot, name, version) again stores nothing.

This module has no Zenoh in it (the daemon's link and the CLI carry the documents); SQLite reads
happen on the caller's thread, which in the daemon is the main thread.
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterable, Mapping
from typing import Any

from executive.decision import HierarchicalPolicy, InfluenceDiagram, learn
from executive.decision.abstraction import tokenize, unify
from executive.decision.subtask import Subtask
from executive.memory import Library

#: the document kinds under l3d/<robot>/library/<kind>/<name>
KINDS = ("task", "subtask")
IMPORTED = "imported"  # the pseudo-task whose diagram root lets a HierarchicalPolicy run imported subtasks


class FleetError(ValueError):
    """A pull or a lookup that cannot be done; the message says why and what would be valid."""


# -- reading a library ---------------------------------------------------------------------------

def _newest(library: Library, name: str, *, shared: bool = True) -> dict | None:
    versions = [v for v in library.diagram_versions(name) if not shared or v["instructor"] is None]
    return versions[-1] if versions else None


def _task_instructors(library: Library, task: str | None) -> list[str]:
    if not task:
        return []
    return sorted({r.instructor for r in library.demonstrations(task, complete_only=True) if r.instructor})


def _origin(library: Library, robot: str, name: str, kind: str, entry: Mapping[str, Any]) -> dict:
    """Where this skill came from: kept as it was when the skill was itself pulled (a skill keeps its
    first teacher however often it is passed on; `via` lists the robots it passed through)."""
    meta = entry.get("meta") or {}
    if isinstance(meta.get("origin"), Mapping):
        origin = dict(meta["origin"])
        origin["via"] = [*origin.get("via", []), robot]
        return origin
    learned_in = meta.get("learned_in", name if kind == "task" else None)
    who = _task_instructors(library, learned_in)
    return {"robot": robot, "name": name, "kind": kind, "version": entry["version"], "learned_in": learned_in,
            "instructor": who[0] if len(who) == 1 else (", ".join(who) or None), "instructors": who}


def _part_subtask(text: str) -> tuple[Subtask, InfluenceDiagram]:
    obj = json.loads(text)
    return Subtask.from_dict(obj["subtask"]), InfluenceDiagram.from_dict(obj["diagram"])


def _objects(library: Library, task: str | None, st: Subtask) -> list[str]:
    """The objects a subtask was used with: its parameters' bindings in the demonstrations it came from."""
    if not task:
        return []
    pattern = [tokenize(t) for t in st.flat]
    found: set[str] = set()
    for record in library.demonstrations(task, complete_only=True):
        texts = [s.instruction for s in record.steps if s.learnable and not s.parent]
        try:
            tokens = [tokenize(t) for t in texts]
        except ValueError:
            continue
        for i in range(len(tokens) - len(pattern) + 1):
            binding = unify(pattern, tokens[i:i + len(pattern)], st.params)
            if binding:
                found.update(binding.values())
    return sorted(found)


def _verbs(texts: Iterable[str]) -> list[str]:
    from executive.vocabulary import VERBS
    out = set()
    for t in texts:
        low = t.lower()
        out.update(v for v in VERBS if low == v or low.startswith(v + " "))
    return sorted(out)


def _keywords(library: Library, task: str | None, meta: Mapping[str, Any] | None = None) -> list[str]:
    """Keywords instructors gave when they finished a demonstration of `task` (`summary.keywords`), and
    those a pulled skill brought along (`meta.keywords`: its demonstrations stayed on the robot it came from)."""
    words: set[str] = {str(k) for k in (meta or {}).get("keywords") or [] if str(k).strip()}
    if not task:
        return sorted(words)
    for info in library.records(task=task, kind="demonstration"):
        kw = (info.summary or {}).get("keywords")
        if isinstance(kw, str):
            kw = re.split(r"[,\s]+", kw)
        if isinstance(kw, list):
            words.update(str(k).strip() for k in kw if str(k).strip())
    return sorted(words)


def _skill_keywords(library: Library, origin: Mapping[str, Any], entry: Mapping[str, Any]) -> list[str]:
    """A skill's keywords: learned here, those of the demonstrations of the task it was learned in;
    pulled, those it was pulled with (its demonstrations are on the robot that learned it)."""
    meta = entry.get("meta") or {}
    return _keywords(library, None if meta.get("origin") else origin.get("learned_in"), meta)


def signature(library: Library) -> tuple:
    """What the index and the documents depend on, read in two small queries (~0.3 ms): the finished
    demonstrations (their keywords, instructors and steps) and every diagram's newest version.
    fleet_serve memoises its answers by it."""
    demos = tuple((i.id, i.complete, i.finished) for i in library.records(kind="demonstration") if i.complete)
    names = tuple((n, v[-1]["version"], len(v)) for n in library.diagram_names() if (v := library.diagram_versions(n)))
    return demos, names


class _Reads:
    """A library seen by one index or document: each task's demonstrations are read once (they are
    most of the cost: an index used to read them once per task and per subtask)."""

    def __init__(self, library: Library) -> None:
        self._library = library
        self._demos: dict[tuple, list] = {}

    def demonstrations(self, task: str, complete_only: bool = False):
        key = (task, complete_only)
        if key not in self._demos:
            self._demos[key] = self._library.demonstrations(task, complete_only=complete_only)
        return self._demos[key]

    def __getattr__(self, name: str):
        return getattr(self._library, name)


def index(library: Library, robot: str, scenario: str | None = None) -> dict:
    """The `library/index` document: every task and subtask this library can give away."""
    from executive.decision import policy_from_json
    library = _Reads(library)  # type: ignore[assignment]
    tasks = []
    for name in library.diagram_names(kind="task"):
        entry = _newest(library, name)  # the shared policy (what a run without instructor uses)
        if entry is None:
            continue
        try:
            policy = policy_from_json(library.load_diagram(name, version=entry["version"])[1], name)
        except (KeyError, ValueError, TypeError):
            continue
        texts = [t for st in policy.subtasks.values() for t in st.flat]
        demo_texts = [s.instruction for r in library.demonstrations(name, complete_only=True) for s in r.steps]
        origin = _origin(library, robot, name, "task", entry)
        tasks.append({"name": name, "kind": "task", "version": entry["version"],
                      "subtasks": sorted(policy.subtasks), "origin": origin,
                      "verbs": _verbs(texts + demo_texts), "keywords": _skill_keywords(library, origin, entry),
                      "objects": sorted({o for st in policy.subtasks.values() for o in _objects(library, name, st)})})
    subtasks = []
    for name in library.diagram_names(kind="subtask"):
        versions = library.diagram_versions(name)
        entry = versions[-1]
        found = library.load_diagram(name, version=entry["version"])
        try:
            st, _diagram = _part_subtask(found[1])
        except (KeyError, ValueError, TypeError):
            continue
        origin = _origin(library, robot, name, "subtask", entry)
        learned_in = origin.get("learned_in")
        subtasks.append({"name": name, "kind": "subtask", "version": entry["version"], "parameters": list(st.params),
                         "steps": list(st.flat), "learned_in": learned_in, "origin": origin,
                         "verbs": _verbs(st.flat), "objects": _objects(library, learned_in, st),
                         "keywords": _skill_keywords(library, origin, entry)})
    return {"ok": True, "robot": robot, "scenario": scenario, "tasks": tasks, "subtasks": subtasks}


def document(library: Library, robot: str, kind: str, name: str) -> dict:
    """The `library/<kind>/<name>` document: what a pull stores."""
    if kind not in KINDS:
        return {"ok": False, "error": f"library/{kind}: unknown kind; valid: library/index, "
                                      + ", ".join(f"library/{k}/<name>" for k in KINDS)}
    library = _Reads(library)  # type: ignore[assignment]
    names = library.diagram_names(kind=kind)
    if name not in names:
        return {"ok": False, "error": f"robot {robot!r} has no {kind} {name!r}; its {kind}s: {', '.join(names) or 'none'}"}
    entry = _newest(library, name) if kind == "task" else library.diagram_versions(name)[-1]
    if entry is None:
        return {"ok": False, "error": f"robot {robot!r} has no shared policy of task {name!r} (only instructors' own)"}
    _version, blob = library.load_diagram(name, version=entry["version"])
    meta = dict(entry.get("meta") or {})
    origin = _origin(library, robot, name, kind, entry)
    meta["keywords"] = _skill_keywords(library, origin, entry)
    return {"ok": True, "kind": kind, "name": name, "version": entry["version"], "blob": blob,
            "meta": meta, "origin": origin}


def answer(library: Library, robot: str, scenario: str | None, path: str) -> dict:
    """The reply to a query on `l3d/<robot>/library/<path>` (path: `index`, `task/NAME`, `subtask/NAME`)."""
    if path == "index":
        return index(library, robot, scenario)
    kind, _, name = path.partition("/")
    if not name:
        return {"ok": False, "error": f"library/{path}: valid keys are library/index, library/task/<name>,"
                                      " library/subtask/<name>"}
    return document(library, robot, kind, name)


# -- importing -----------------------------------------------------------------------------------

def _same_origin(a: Mapping[str, Any] | None, b: Mapping[str, Any]) -> bool:
    return isinstance(a, Mapping) and all(a.get(k) == b.get(k) for k in ("robot", "name", "version", "kind"))


def store(library: Library, doc: Mapping[str, Any]) -> dict:
    """Stores a pulled document; returns `{"name", "kind", "version", "origin", "stored": bool}`.

    Nothing is half-applied: every check runs before the one write. A name the local library already
    uses for a skill of another origin is refused (rename one first), so a pull never replaces what
    this robot learned itself."""
    kind, name, origin = doc["kind"], doc["name"], dict(doc["origin"])
    origin.pop("via", None) if origin.get("via") == [] else None
    if kind == "subtask":
        try:
            _part_subtask(doc["blob"])
        except (KeyError, ValueError, TypeError) as exc:
            raise FleetError(f"the subtask {name!r} sent by {origin.get('robot')!r} is not a subtask part: {exc}") from None
    else:
        try:
            HierarchicalPolicy.from_json(doc["blob"])
        except (KeyError, ValueError, TypeError) as exc:
            raise FleetError(f"the task {name!r} sent by {origin.get('robot')!r} is not a task policy: {exc}") from None
    local = library.diagram_versions(name)
    for v in local:
        if _same_origin((v.get("meta") or {}).get("origin"), origin):
            return {"name": name, "kind": kind, "version": v["version"], "origin": origin, "stored": False}
    if local:
        kinds = {v["kind"] for v in local}
        own = [v for v in local if not (v.get("meta") or {}).get("origin")]
        if kinds != {kind} or own:
            what = "learned here" if own else "pulled from elsewhere"
            raise FleetError(f"this library already has a {'/'.join(sorted(kinds))} named {name!r} ({what}); rename"
                             f" it first (`executive library rename {name} NEW`) to pull robot"
                             f" {origin.get('robot')!r}'s {kind}")
    meta = {**{k: v for k, v in (doc.get("meta") or {}).items() if k != "origin"}, "origin": origin,
            "source": "pull"}
    version = library.save_diagram(name, doc["blob"], kind=kind, meta=meta)
    return {"name": name, "kind": kind, "version": version, "origin": origin, "stored": True}


def imported_policy(library: Library, *, exclude: Iterable[str] = ()) -> HierarchicalPolicy | None:
    """A policy holding every pulled subtask (newest version each) not in `exclude`, or None.

    Its root diagram only says `done`; it exists so that the teaching session can run an imported
    subtask and the learner can reuse it, exactly as they use a task policy's subtasks."""
    skip = set(exclude)
    known: dict[str, tuple[Subtask, InfluenceDiagram]] = {}
    for name in library.diagram_names(kind="subtask"):
        if name in skip:
            continue
        entry = library.diagram_versions(name)[-1]
        if not (entry.get("meta") or {}).get("origin"):
            continue  # learned here: it lives in its task's policy already
        try:
            known[name] = _part_subtask(library.load_diagram(name, version=entry["version"])[1])
        except (KeyError, ValueError, TypeError):
            continue
    if not known:
        return None
    return HierarchicalPolicy(IMPORTED, {**{n: d for n, (_s, d) in known.items()}, IMPORTED: learn([({}, "done")])},
                              {n: s for n, (s, _d) in known.items()})


# -- searching -----------------------------------------------------------------------------------

def _words(text: str) -> set[str]:
    return {w for w in re.split(r"[^a-z0-9]+", text.lower()) if w}


def search(entries: Iterable[Mapping[str, Any]], words: Iterable[str]) -> list[dict]:
    """The index entries every word matches (in a name, keyword, verb, object, step or task), best first.

    A word matches a field when it is one of the field's words or a prefix of one (`fet` finds `fetch`);
    the score counts name matches double, so a skill named for the words comes before one that merely uses them."""
    wanted = [w.lower() for w in words if w.strip()]
    out = []
    for e in entries:
        fields = {"name": _words(e["name"].replace("_", " ")) | {e["name"].lower()},
                  "keywords": set().union(*(_words(k) for k in e.get("keywords", []))),
                  "verbs": set().union(*(_words(v) for v in e.get("verbs", []))),
                  "objects": set().union(*(_words(o) for o in e.get("objects", []))),
                  "steps": set().union(*(_words(s) for s in e.get("steps", []))),
                  "tasks": set().union(*(_words(t) for t in [e.get("learned_in") or "", *e.get("subtasks", [])]))}
        score, why = 0, []
        for w in wanted:
            hit = [f for f, ws in fields.items() if any(x == w or x.startswith(w) for x in ws)]
            if not hit:
                break
            score += 2 if "name" in hit else 1
            why.append(f"{w}: {', '.join(hit)}")
        else:
            out.append({**e, "score": score, "matched": why})
    out.sort(key=lambda e: (-e["score"], e.get("robot") or "", e["kind"], e["name"]))
    return out


def status(daemon) -> dict:
    """The `l3d/<robot>/status` reply: what `executive robots` lists for this robot."""
    task = None
    if daemon.run is not None and not daemon.run.finished:
        task = daemon.run.task
    elif daemon.teach is not None:
        task = daemon.teach.task
    return {"ok": True, "robot": daemon.robot_name, "scenario": daemon.scenario.name, "mode": daemon.mode,
            "task": task, "running": daemon.running_text(), "fleet": daemon.fleet.status()}


def announce_pull(feedback, out: Mapping[str, Any], during: str | None = None) -> dict:
    """A `success` feedback for a pull (`data.pulled`: name, kind, version, origin, stored)."""
    o = out["origin"]
    names = list(o.get("instructors") or ([o["instructor"]] if o.get("instructor") else []))
    who = f" (taught by {', '.join(names[:3])}" + (f" and {len(names) - 3} more)" if len(names) > 4 else
                                                    "".join(f", {n}" for n in names[3:]) + ")") if names else ""
    src = f"{o.get('robot')}'s {o.get('kind')} {o.get('name')} v{o.get('version')}{who}"
    text = (f"pulled {src} into the library as {out['kind']} {out['name']} v{out['version']}" if out["stored"]
            else f"already in the library: {out['kind']} {out['name']} v{out['version']} is {src}")
    pulled = {k: out[k] for k in ("name", "kind", "version", "origin", "stored")}
    feedback("success", None, text + (f" ({during})" if during else ""), {"pulled": pulled})
    return pulled


def daemon_answer(daemon, path: str) -> dict:
    """A fleet query's reply, computed on the daemon's main thread."""
    if path == "status":
        return status(daemon)
    return answer(daemon.library, daemon.robot_name, daemon.scenario.name, path.removeprefix("library/"))
