"""From the library's records to diagrams and back: what `learn`, `execute` and the daemon share.

Rows are (state before, option) pairs: every executed step of every complete demonstration
(refused and undone steps are not evidence), the terminal `done`, and every correction made
during autonomous runs (Algorithm 4.1's new data, kept so a relearn does not forget it).
"""

from __future__ import annotations

from dataclasses import dataclass

from executive.decision import InfluenceDiagram, learn
from executive.decision.policy import FlatPolicy
from executive.memory import Library

#: a correction counts as much as this many demonstrated rows at its state
CORRECTION_WEIGHT = 1.0


class NothingToLearn(ValueError):
    pass


@dataclass
class LearnReport:
    task: str
    version: int
    demonstrations: int
    corrections: int
    rows: int
    diagram: InfluenceDiagram

    def to_json(self) -> dict:
        d = self.diagram
        return {"task": self.task, "version": self.version, "demonstrations": self.demonstrations,
                "corrections": self.corrections, "rows": self.rows, "features": list(d.features),
                "decision_parents": list(d.decision_parents), "options": len(d.options)}


def demonstration_rows(library: Library, task: str) -> tuple[list[tuple[dict, str]], int]:
    rows: list[tuple[dict, str]] = []
    demos = library.demonstrations(task, complete_only=True)
    for record in demos:
        for step in record.steps:
            if step.learnable:
                rows.append((dict(step.state_before), step.instruction))
    return rows, len(demos)


def correction_rows(library: Library, task: str) -> list[tuple[dict, str, float]]:
    rows = []
    for record in library.executions(task):
        for event in record.events:
            if event["kind"] == "correction" and event["data"].get("state") is not None:
                rows.append((dict(event["data"]["state"]), event["data"]["text"], CORRECTION_WEIGHT))
    return rows


def learn_task(library: Library, task: str) -> LearnReport:
    rows, n_demos = demonstration_rows(library, task)
    if not rows:
        known = ", ".join(library.tasks()) or "none"
        raise NothingToLearn(f"no complete demonstrations of task '{task}' in the library (tasks with records: {known});"
                             " record some with `executive demonstrate SCENARIO --script FILE`")
    corrections = correction_rows(library, task)
    weighted = [(s, o, 1.0) for s, o in rows] + corrections
    diagram = learn(weighted)
    version = library.save_diagram(task, diagram.to_json(), meta={
        "format": "flat", "demonstrations": n_demos, "corrections": len(corrections), "rows": len(weighted)})
    return LearnReport(task, version, n_demos, len(corrections), len(weighted), diagram)


def load_policy(library: Library, task: str, *, version: int | None = None):
    found = library.load_diagram(task, version=version)
    if found is None:
        raise NothingToLearn(f"no diagram for task '{task}'; run `executive learn {task}` first")
    _version, blob = found
    return FlatPolicy(task, InfluenceDiagram.from_json(blob))


def saver(library: Library, source: str = "correction"):
    """A callback that stores every on-line update as a new diagram version."""
    def save(name: str, diagram) -> None:
        library.save_diagram(name, diagram.to_json(), meta={"format": "flat", "source": source})
    return save
