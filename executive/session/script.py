"""Instruction scripts: JSON Lines, one demonstration per line (PROTOCOL.md)."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator


class ScriptError(ValueError):
    """A script line that cannot be used; the message names the file, the line and the reason."""


class ScriptLine(BaseModel):
    model_config = ConfigDict(extra="forbid")

    task: str | None = None
    instructor: str = "anonymous"
    initial: dict[str, str] | None = None
    instructions: list[str] = Field(default_factory=list)
    #: which of the scenario's goals this demonstration aims at (box sorting: "sheet 1" / "sheet 2")
    goal: str | None = None
    #: False: the instructor never pressed Finished (the record stays incomplete)
    finish: bool = True
    #: what the instructor typed into Finished's keywords field (link.messages.check_keywords' rule)
    keywords: list[str] | None = None

    @field_validator("keywords")
    @classmethod
    def _keywords(cls, v: list[str] | None) -> list[str] | None:
        from executive.link.messages import check_keywords
        return None if v is None else check_keywords(v)


def parse_line(text: str, where: str) -> ScriptLine:
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ScriptError(f"{where}: invalid JSON: {exc.msg} at column {exc.colno}") from exc
    if not isinstance(data, dict):
        raise ScriptError(f"{where}: a script line must be a JSON object with fields "
                          f"{', '.join(ScriptLine.model_fields)}; got {type(data).__name__}")
    try:
        return ScriptLine.model_validate(data)
    except ValidationError as exc:
        msgs = []
        for err in exc.errors():
            loc = ".".join(str(x) for x in err["loc"]) or "(line)"
            if err["type"] == "extra_forbidden":
                msgs.append(f"unknown field '{loc}' (valid fields: {', '.join(ScriptLine.model_fields)})")
            else:
                msgs.append(f"{loc}: {err['msg']}")
        raise ScriptError(f"{where}: " + "; ".join(msgs)) from exc


def read_script(path: str | Path) -> Iterator[tuple[int, ScriptLine | ScriptError]]:
    """Yields (line number, parsed line or the error for it); blank lines and # comments are skipped.

    Errors are yielded, not raised, so the caller can record every line before a bad one.
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise ScriptError(f"{path}: cannot read the script: {exc.strerror}") from exc
    for number, line in enumerate(text.splitlines(), start=1):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        try:
            yield number, parse_line(line, f"{path}:{number}")
        except ScriptError as exc:
            yield number, exc
