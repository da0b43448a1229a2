"""Instruction scripts: JSON Lines, one demonstration per line (PROTOCOL.md).

Read the way people write them: blank lines and `#` comment lines are skipped, and one demonstration may
span several lines (PROTOCOL.md itself prints its example over two: an object that is still open at the
end of a line goes on with the next). A line that cannot be used is an error naming the file, the line
and, for each field, what was wrong and what would be valid; the fields follow the protocol's own rules
(the instructor is one key chunk, names are plain text, types are strict: `"yes"` is not a boolean).
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator


class ScriptError(ValueError):
    """A script line that cannot be used; the message names the file, the line and the reason."""


#: what each field holds, as an error message shows it
FIELD_FORMS = {
    "task": 'the task\'s name, e.g. "hanoi" (leave it out for the scenario\'s name)',
    "instructor": 'who taught it, one name without / * $ # ? (e.g. "p07")',
    "initial": 'an object from movable object to the fixture it starts on, e.g. {"blue disk": "middle peg"}',
    "instructions": 'a list of instruction texts, e.g. ["move to blue disk", "pick up blue disk", "undo"]',
    "goal": 'one of the scenario\'s goals, e.g. "sheet 2" in box_sorting',
    "finish": "true (the default: Finished pressed at the end) or false (left unfinished)",
    "keywords": 'a list of short words that classify the task, e.g. ["sorting", "colours"]',
}


class ScriptLine(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True)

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

    @field_validator("instructor")
    @classmethod
    def _instructor(cls, v: str) -> str:
        """The protocol's rule: the instructor is stored, keyed (`diag-hanoi@p07-v1`) and used as a Zenoh key
        chunk by `execute --instructor`, so a script may not record a name the daemon would refuse."""
        from executive.link.keys import check_instructor
        from executive.link.messages import check_text
        return check_text(check_instructor(v), 64)

    @field_validator("task", "goal")
    @classmethod
    def _name(cls, v: str | None) -> str | None:
        from executive.link.messages import check_text
        if v is not None and not v.strip():
            raise ValueError("must not be empty or blank")
        return v if v is None else check_text(v)

    @field_validator("initial")
    @classmethod
    def _initial(cls, v: dict[str, str] | None) -> dict[str, str] | None:
        from executive.link.messages import check_text
        for key, value in (v or {}).items():
            check_text(key)
            check_text(value)
        return v

    @field_validator("instructions")
    @classmethod
    def _instructions(cls, v: list[str]) -> list[str]:
        from executive.link.messages import MAX_TEXT, check_text
        for i, text in enumerate(v):
            if not text.strip():
                raise ValueError(f"instruction {i + 1} is empty or blank; leave it out, or write the instruction")
            try:
                check_text(text, MAX_TEXT)
            except ValueError as exc:
                raise ValueError(f"instruction {i + 1} ({text[:40]!r}) {exc}") from None
        return v


def _json_hint(text: str, exc: json.JSONDecodeError) -> str:
    """What the usual mistakes look like, said in words (Python's decoder names only the character)."""
    before = text[:exc.pos].rstrip()
    if exc.msg.startswith("Expecting property name") and text[exc.pos:exc.pos + 1] == "'":
        return "; JSON needs double quotes (\"task\", not 'task')"
    if exc.msg.startswith("Expecting property name") and before.endswith(","):
        return "; a comma before '}' (JSON has no trailing commas)"
    if exc.msg.startswith("Expecting value") and before.endswith(","):
        return "; a comma before ']' or '}' (JSON has no trailing commas)"
    if exc.msg.startswith("Expecting property name") and text[exc.pos:exc.pos + 1] not in ('"', ""):
        return "; names and texts are in double quotes"
    return ""


def parse_line(text: str, where: str) -> ScriptLine:
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        line = f"line {exc.lineno} " if exc.lineno > 1 else ""
        raise ScriptError(f"{where}: invalid JSON: {exc.msg} at {line}column {exc.colno}{_json_hint(text, exc)};"
                          ' a script line is one JSON object, e.g. {"task": "hanoi", "instructor": "p07",'
                          ' "instructions": ["move to blue disk", "pick up blue disk"]}') from exc
    if not isinstance(data, dict):
        raise ScriptError(f"{where}: a script line must be a JSON object with fields "
                          f"{', '.join(ScriptLine.model_fields)}; got {type(data).__name__}")
    try:
        return ScriptLine.model_validate(data)
    except ValidationError as exc:
        msgs = []
        for err in exc.errors():
            loc = ".".join(str(x) for x in err["loc"]) or "(line)"
            field = str(err["loc"][0]) if err["loc"] else ""
            if err["type"] == "extra_forbidden":
                close = [f for f in ScriptLine.model_fields if f.lower() == field.lower()]
                hint = f" (did you mean '{close[0]}'?)" if close else ""
                msgs.append(f"unknown field '{loc}'{hint} (valid fields: {', '.join(ScriptLine.model_fields)})")
            else:
                got = f", got {type(err['input']).__name__} {err['input']!r}"[:80] if "input" in err \
                    and err["type"] != "value_error" else ""
                form = f" ({field}: {FIELD_FORMS[field]})" if field in FIELD_FORMS else ""
                msgs.append(f"{loc}: {err['msg'].removeprefix('Value error, ')}{got}{form}")
        raise ScriptError(f"{where}: " + "; ".join(msgs)) from exc


def _chunks(text: str) -> Iterator[tuple[int, str]]:
    """(first line number, text) of each demonstration: a line, or several when the object it opens is
    still open at the line's end (the decoder stopped at the end of what it was given)."""
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i]
        if not line.strip() or line.lstrip().startswith("#"):
            i += 1
            continue
        start, chunk = i + 1, line
        while line.lstrip().startswith("{") and _unfinished(chunk) and i + 1 < len(lines):
            i += 1
            if lines[i].strip() and not lines[i].lstrip().startswith("#"):
                chunk += "\n" + lines[i]
        yield start, chunk
        i += 1


def _unfinished(chunk: str) -> bool:
    try:
        json.loads(chunk)
    except json.JSONDecodeError as exc:
        return exc.pos >= len(chunk.rstrip())  # ran out of text, not a wrong character
    return False


def read_script(path: str | Path) -> Iterator[tuple[int, ScriptLine | ScriptError]]:
    """Yields (line number, parsed line or the error for it); blank lines and # comments are skipped.

    Errors are yielded, not raised, so the caller can record every line before a bad one.
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise ScriptError(f"{path}: cannot read the script: {exc.strerror}") from exc
    except UnicodeDecodeError as exc:
        raise ScriptError(f"{path}: the script is not UTF-8 text (byte {exc.start}); save it as UTF-8") from exc
    for number, chunk in _chunks(text):
        try:
            yield number, parse_line(chunk, f"{path}:{number}")
        except ScriptError as exc:
            yield number, exc
