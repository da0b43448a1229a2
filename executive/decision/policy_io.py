"""The JSON documents of a hierarchical policy: the whole bundle, and one part per diagram.

Bundle: `{"format": "executive.hierarchical-policy", "version": 1, "task", "instructor", "hidden",
"subtasks": [...], "diagrams": {name: influence-diagram document}}`. Parts: one document per
diagram, `{"format": "executive.policy-part", ...}`, so the library can version each diagram on
its own. Written with vocabulary.canonical_json (byte-stable). These functions take and give
the policy's constructor arguments, so this module needs no policy class (hierarchy.py uses it).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from executive.vocabulary import canonical_json

from .diagram import InfluenceDiagram
from .io import loads
from .subtask import Subtask

FORMAT = "executive.hierarchical-policy"
PART_FORMAT = "executive.policy-part"
VERSION = 1


def bundle(task: str, instructor: str | None, hidden: Sequence[str], whole: Sequence[str],
           subtasks: Mapping[str, Subtask], diagrams: Mapping[str, InfluenceDiagram]) -> dict:
    out = {"format": FORMAT, "version": VERSION, "task": task, "instructor": instructor,
           "hidden": list(hidden),
           "subtasks": [subtasks[n].to_dict() for n in sorted(subtasks)],
           "diagrams": {n: d.to_dict() for n, d in diagrams.items()}}
    if whole:
        out["whole"] = list(whole)
    return out


def unbundle(obj: Mapping[str, Any]) -> dict[str, Any]:
    """The constructor arguments of the policy a bundle document holds."""
    if obj.get("format") != FORMAT:
        raise ValueError(f"not a hierarchical policy (format {obj.get('format')!r}, expected {FORMAT!r})")
    if obj.get("version") != VERSION:
        raise ValueError(f"hierarchical policy version {obj.get('version')!r} is not supported (this reads {VERSION})")
    return {"task": obj["task"],
            "diagrams": {n: InfluenceDiagram.from_dict(d) for n, d in obj["diagrams"].items()},
            "subtasks": {s["name"]: Subtask.from_dict(s) for s in obj["subtasks"]},
            "hidden": obj["hidden"], "instructor": obj.get("instructor"), "whole": obj.get("whole", ())}


def parts(task: str, instructor: str | None, hidden: Sequence[str], whole: Sequence[str],
          subtasks: Mapping[str, Subtask], diagrams: Mapping[str, InfluenceDiagram]) -> dict[str, str]:
    out = {}
    for n, d in diagrams.items():
        meta: dict[str, Any] = ({"kind": "task", "hidden": list(hidden), "instructor": instructor} if n == task
                                else {"kind": "subtask", "subtask": subtasks[n].to_dict()})
        if n == task and whole:
            meta["whole"] = list(whole)
        out[n] = canonical_json({"format": PART_FORMAT, "version": VERSION, "name": n, "diagram": d.to_dict(),
                                 **meta})
    return out


def unparts(texts: Mapping[str, str]) -> dict[str, Any]:
    """The constructor arguments of the policy whose parts these are."""
    task, hidden, instructor, whole = None, (), None, ()
    diagrams, subtasks = {}, {}
    for text in texts.values():
        obj = loads(text, "policy part")
        if obj.get("format") != PART_FORMAT or obj.get("version") != VERSION:
            raise ValueError(f"not a policy part (format {obj.get('format')!r} version {obj.get('version')!r})")
        diagrams[obj["name"]] = InfluenceDiagram.from_dict(obj["diagram"])
        if obj["kind"] == "task":
            if task is not None:
                raise ValueError(f"two task diagrams: {task} and {obj['name']}")
            task, hidden, instructor, whole = obj["name"], obj["hidden"], obj.get("instructor"), obj.get("whole", ())
        else:
            subtasks[obj["name"]] = Subtask.from_dict(obj["subtask"])
    if task is None:
        raise ValueError("the parts hold no task diagram")
    return {"task": task, "diagrams": diagrams, "subtasks": subtasks, "hidden": hidden,
            "instructor": instructor, "whole": whole}
