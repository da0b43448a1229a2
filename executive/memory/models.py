"""What the library hands back: a record's summary line and the full record.

Pydantic models rather than rows, so that callers get typed fields, validation and JSON for free
and never depend on the SQLite column layout.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from executive.vocabulary import Step, Value

RecordKind = Literal["demonstration", "execution", "diagram", "correction"]


class RecordInfo(BaseModel):
    """One line of `executive library`: enough to choose a record without loading its steps."""

    model_config = ConfigDict(frozen=True)

    id: str
    kind: RecordKind
    task: str
    instructor: str | None = None
    steps: int = 0
    complete: bool = False
    scenario: str | None = None
    created: float = 0.0
    finished: float | None = None
    summary: dict[str, Any] = Field(default_factory=dict)
    undo: int = 0
    bad: int = 0  # stored steps refused as bad commands (the seed's measure); included in `steps`

    def protocol_json(self) -> dict[str, Any]:
        """The subset PROTOCOL.md promises for `library --json`, plus per-kind extensions
        (docs/protocol.md): a demonstration's `failed`, a correction's `text`/`withdrawn`/`execution`,
        a diagram's `version`/`versions`/`diagram_kind`."""
        out: dict[str, Any] = {
            "id": self.id,
            "kind": self.kind,
            "task": self.task,
            "instructor": self.instructor,
            "steps": self.steps,
            "complete": self.complete,
        }
        if self.kind == "demonstration":
            out["failed"] = self.failed
        elif self.kind == "correction":
            out.update({k: self.summary.get(k) for k in ("text", "replaces", "execution", "withdrawn")})
        elif self.kind == "diagram":
            # the diagram's newest version and how many it has (equal: each diagram counts 1, 2, 3 …)
            out.update({"version": self.summary.get("version"), "versions": self.summary.get("versions"),
                        "diagram_kind": self.summary.get("diagram_kind")})
        return out

    @property
    def failed(self) -> bool:
        """A finished demonstration whose world did not reach the goal: kept, never learned from
        unless asked (`executive learn --include-failed`)."""
        return self.kind == "demonstration" and self.complete and self.summary.get("goal_reached") is False


class Record(BaseModel):
    """A record with everything needed to replay or learn from it.

    `steps` is the list of stored Steps (the listing's `info.steps` is its length). The listing
    fields are also readable directly (`record.id`, `record.complete`, ...) so that callers do not
    have to care which of the two they hold.
    """

    model_config = ConfigDict(frozen=True)

    info: RecordInfo
    initial_state: dict[str, Value] = Field(default_factory=dict)
    steps: list[Step] = Field(default_factory=list)
    events: list[dict[str, Any]] = Field(default_factory=list)
    meta: dict[str, Any] = Field(default_factory=dict)

    @property
    def id(self) -> str:
        return self.info.id

    @property
    def kind(self) -> RecordKind:
        return self.info.kind

    @property
    def task(self) -> str:
        return self.info.task

    @property
    def instructor(self) -> str | None:
        return self.info.instructor

    @property
    def scenario(self) -> str | None:
        return self.info.scenario

    @property
    def complete(self) -> bool:
        return self.info.complete

    @property
    def created(self) -> float:
        return self.info.created

    @property
    def finished(self) -> float | None:
        return self.info.finished

    @property
    def summary(self) -> dict[str, Any]:
        return self.info.summary

    @property
    def undo(self) -> int:
        return self.info.undo

    @property
    def bad(self) -> int:
        return self.info.bad

    @property
    def failed(self) -> bool:
        return self.info.failed

    @property
    def learnable_steps(self) -> list[Step]:
        """The steps a learner may use: executed ones, never refusals (the seed's bad commands)."""
        return [s for s in self.steps if s.learnable]
