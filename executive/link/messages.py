"""The JSON messages of the Zenoh interface, and the one place requests are validated.

A remote instructor only ever sees our error text, so every rejection says which field, why, and
what would be valid; `parse_request` turns every way a payload can be wrong (too big, not UTF-8,
not JSON, not an object, missing/unknown/mistyped fields) into one `RequestError` with such a text.
Requests forbid unknown fields so that a typo (`"instuctor"`) is refused rather than ignored.
"""

from __future__ import annotations

import json
import re
from typing import Annotated, Any, Literal, Union

from pydantic import AfterValidator, BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from executive.link.keys import COMMANDS, check_instructor

#: the largest request payload accepted; anything bigger is refused before it is decoded
MAX_PAYLOAD = 64 * 1024
MAX_PAYLOAD_TEXT = "64 KiB"

#: how deep a request may nest arrays/objects (a request is at most 2 deep; Python's json recurses)
MAX_DEPTH = 16
#: the longest run of digits in a number (Python refuses > 4,300 digits to int(), and nothing needs more than 20)
MAX_DIGITS = 20
#: longest instruction / correction text, and longest other name (task, subtask, object, fixture)
MAX_TEXT = 1000
MAX_NAME = 200
MAX_ITEMS = 64  # entries of `initial`, items of `args`

#: bidirectional overrides and isolates: invisible, and they reorder what a terminal or page shows
#: (C0, DEL and C1 controls = Unicode category Cc; surrogates = Cs)
_UNSAFE = re.compile("[\x00-\x1f\x7f-\x9f\ud800-\udfff\u202a-\u202e\u2066-\u2069]")


def check_text(value: str, limit: int = MAX_NAME) -> str:
    """Refuse text that cannot be stored, shown or logged faithfully (why: a lone surrogate cannot be
    encoded as UTF-8, so it got half-way into the library before failing; control characters and
    bidi overrides rewrite terminals and pages)."""
    if len(value) > limit:
        raise ValueError(f"is {len(value)} characters long; at most {limit}")
    bad = _UNSAFE.search(value)
    if bad:
        ch, i = bad.group(), bad.start()
        what = "a lone surrogate" if "\ud800" <= ch <= "\udfff" else "a control character"
        raise ValueError(f"contains {what} (U+{ord(ch):04X}) at position {i}; send plain text"
                         " (printable Unicode, no control characters, no escape sequences)")
    return value


#: keywords an instructor may give at Finished (the seed's task classification by metadata, 7.5.1)
MAX_KEYWORDS = 16
MAX_KEYWORD = 40
KEYWORDS_RULE = (f"keywords are a list of at most {MAX_KEYWORDS} short texts, each 1-{MAX_KEYWORD} characters of"
                 " printable text (no control characters), e.g. [\"cooking\", \"italian\"]")


def check_keywords(values: object) -> list[str]:
    """The keywords as stored: stripped, duplicates (ignoring case) dropped, order kept. ValueError
    naming the offending keyword and the rule otherwise (why so strict: they are stored, served to the
    whole fleet on l3d/<robot>/library/** and printed by `library search`)."""
    if not isinstance(values, (list, tuple)):
        raise ValueError(f"should be a list of texts, got {type(values).__name__}; {KEYWORDS_RULE}")
    if len(values) > MAX_KEYWORDS:
        raise ValueError(f"has {len(values)} keywords; {KEYWORDS_RULE}")
    out: list[str] = []
    for i, raw in enumerate(values):
        if not isinstance(raw, str):
            raise ValueError(f"keyword {i + 1} is a {type(raw).__name__}, not a text; {KEYWORDS_RULE}")
        word = raw.strip()
        if not word:
            raise ValueError(f"keyword {i + 1} is empty or blank; {KEYWORDS_RULE}")
        try:
            check_text(word, MAX_KEYWORD)
        except ValueError as exc:
            raise ValueError(f"keyword {i + 1} ({word[:MAX_KEYWORD]!r}) {exc}; {KEYWORDS_RULE}") from None
        if word.lower() not in {w.lower() for w in out}:
            out.append(word)
    return out


def _instructor(value: str) -> str:
    check_text(value, 10 * MAX_NAME)
    return check_instructor(value)


Text = Annotated[str, AfterValidator(lambda v: check_text(v, MAX_TEXT))]
Name = Annotated[str, AfterValidator(check_text)]
Instructor = Annotated[str, AfterValidator(_instructor)]

Value = Union[str, bool, int]
FeedbackKind = Literal["ack", "progress", "success", "error", "help", "done", "suggestions", "learned"]
Mode = Literal["teach", "autonomous", "paused", "idle"]

FEEDBACK_KINDS: tuple[str, ...] = ("ack", "progress", "success", "error", "help", "done", "suggestions", "learned")
MODES: tuple[str, ...] = ("teach", "autonomous", "paused", "idle")


class RequestError(ValueError):
    """A request the daemon refuses; `str(err)` is the text sent back in the verdict."""


class _Request(BaseModel):
    # subclasses add json_schema_extra={"example": ...}: shown in errors as a payload that would work
    model_config = ConfigDict(extra="forbid", strict=True, frozen=True)


def _non_blank(value: str | None) -> str | None:
    if value is not None and not value.strip():
        raise ValueError("must not be empty or blank")
    return value


class _Said(_Request):
    """Something an instructor said: a non-blank text and who said it."""

    text: Text
    instructor: Instructor

    @field_validator("text", "instructor")
    @classmethod
    def _filled(cls, v: str) -> str:
        return _non_blank(v)


class InstructionRequest(_Said):
    """One instruction of a demonstration (or a command to an idle robot)."""

    model_config = ConfigDict(json_schema_extra={"example": {"text": "pick up red disk", "instructor": "p01"}})


class CorrectionRequest(_Said):
    """An answer to a help request, or a replacement for the step just taken (Algorithm 4.1)."""

    model_config = ConfigDict(json_schema_extra={"example": {"text": "move to right peg", "instructor": "p01"}})


class InterruptRequest(_Request):
    model_config = ConfigDict(json_schema_extra={"example": {"action": "pause"}})
    action: Literal["pause", "resume", "stop"]
    instructor: Instructor | None = None  # additive: who interrupted, for the execution record


class DemonstrationRequest(_Request):
    """Demonstration control: the seed's start / undo / finished buttons, abort, and select.

    `select` picks a named option (e.g. one of the `suggestions` the daemon published) with
    arguments, so it needs `name`; the other actions take no name or args.
    """

    model_config = ConfigDict(
        json_schema_extra={"example": {"action": "start", "task": "hanoi", "instructor": "p01"}})
    action: Literal["start", "undo", "finish", "abort", "select"]
    task: Name | None = None
    instructor: Instructor | None = None
    name: Text | None = None
    args: Annotated[list[Name], Field(max_length=MAX_ITEMS)] | None = None
    #: with `start`: the world the demonstration begins in (object → fixture), as a script line's `initial`
    initial: Annotated[dict[Name, Name], Field(max_length=MAX_ITEMS)] | None = None
    #: with `finish`: words that classify the task (stored with the demonstration, searched fleet-wide)
    keywords: Annotated[list[str], AfterValidator(check_keywords)] | None = None

    @field_validator("task", "instructor", "name")
    @classmethod
    def _filled(cls, v: str | None) -> str | None:
        return _non_blank(v)

    @model_validator(mode="after")
    def _select_fields(self) -> "DemonstrationRequest":
        if self.action == "select" and self.name is None:
            raise ValueError("field 'name' is required when action is 'select'")
        if self.action != "select" and (self.name is not None or self.args is not None):
            raise ValueError(f"fields 'name' and 'args' are only valid with action 'select', not {self.action!r}")
        if self.action != "start" and self.initial is not None:
            raise ValueError(f"field 'initial' is only valid with action 'start', not {self.action!r}")
        if self.action != "finish" and self.keywords is not None:
            raise ValueError(f"field 'keywords' is only valid with action 'finish', not {self.action!r}")
        return self


class ExecuteRequest(_Request):
    """Start an autonomous run; `initial` maps movable objects to fixtures as `execute --initial` does."""

    model_config = ConfigDict(json_schema_extra={"example": {"task": "hanoi", "initial": None}})
    task: Name
    initial: Annotated[dict[Name, Name], Field(max_length=MAX_ITEMS)] | None = None
    instructor: Instructor | None = None
    max_steps: int | None = Field(default=None, ge=1, le=100_000)

    @field_validator("task", "instructor")
    @classmethod
    def _filled(cls, v: str | None) -> str | None:
        return _non_blank(v)


REQUEST_MODELS: dict[str, type[_Request]] = {
    "instruction": InstructionRequest,
    "correction": CorrectionRequest,
    "interrupt": InterruptRequest,
    "demonstration": DemonstrationRequest,
    "execute": ExecuteRequest,
}
assert tuple(REQUEST_MODELS) == COMMANDS

Request = Union[InstructionRequest, CorrectionRequest, InterruptRequest, DemonstrationRequest, ExecuteRequest]


class Verdict(BaseModel):
    """The single, immediate reply to a command: accepted with an id, or refused with the reason."""

    model_config = ConfigDict(extra="forbid", strict=True, frozen=True)
    ok: bool
    id: str | None = None
    error: str | None = None

    @model_validator(mode="after")
    def _consistent(self) -> "Verdict":
        if self.ok and (self.id is None or self.error is not None):
            raise ValueError("an accepted verdict has an id and no error")
        if not self.ok and (not self.error or self.id is not None):
            raise ValueError("a refused verdict has an error text and no id")
        return self

    @classmethod
    def accept(cls, id: str) -> "Verdict":
        if type(id) is str and id:  # the one shape of an accepted verdict: skip re-validating it (~15 us
            return cls.model_construct(ok=True, id=id, error=None)  # on every command's critical path)
        return cls(ok=True, id=id, error=None)

    @classmethod
    def reject(cls, error: str) -> "Verdict":
        return cls(ok=False, id=None, error=error)

    def to_bytes(self) -> bytes:
        # json.dumps: ~5x cheaper than model_dump_json, and this runs in the reply path of every query
        return json.dumps({"ok": self.ok, "id": self.id, "error": self.error}).encode()


class Feedback(BaseModel):
    """The seed's cues (ack, progress, success, error, help, done, suggestions), totally ordered by seq."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    seq: int = Field(ge=1)
    kind: FeedbackKind
    ref: str | None = None
    text: str = ""
    data: dict[str, Any] = Field(default_factory=dict)


class StatePublication(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)
    state: dict[str, Value] = Field(default_factory=dict)
    mode: Mode
    running: str | None = None


def _fields_text(model: type[BaseModel]) -> str:
    parts = []
    for name, info in model.model_fields.items():
        parts.append(f"{name} (required)" if info.is_required() else name)
    return ", ".join(parts)


def _describe(err: dict[str, Any], model: type[BaseModel]) -> str:
    loc = ".".join(str(p) for p in err.get("loc", ()))
    kind = err.get("type", "")
    if kind == "missing":
        return f"field {loc!r} is missing (required)"
    if kind == "extra_forbidden":
        return f"unknown field {loc!r}"
    msg = str(err.get("msg", "invalid"))
    msg = msg.removeprefix("Value error, ")
    if msg.startswith("Input should"):
        msg = "should" + msg[len("Input should"):]
    got = err.get("input")
    got_text = repr(got) if len(repr(got)) <= 60 else repr(got)[:57] + "..."
    if not loc:  # a whole-model rule (e.g. select needs a name)
        return msg
    return f"field {loc!r} {msg}, got {type(got).__name__} {got_text}"


def parse_request(kind: str, payload: bytes | bytearray | memoryview | str) -> Request:
    """Validate a command payload; every failure is a RequestError whose text a user can act on."""
    model = REQUEST_MODELS.get(kind)
    if model is None:
        raise RequestError(f"unknown command kind {kind!r}; valid kinds: {', '.join(COMMANDS)}")
    raw = payload.encode() if isinstance(payload, str) else bytes(payload)
    if len(raw) > MAX_PAYLOAD:
        raise RequestError(
            f"{kind} request of {len(raw)} bytes is over the {MAX_PAYLOAD_TEXT} limit ({MAX_PAYLOAD} bytes)")
    try:  # fast path (~3 µs, in pydantic-core); the slow path below only exists to explain failures
        return model.model_validate_json(raw)
    except ValidationError:
        pass
    example = json.dumps(model.model_config["json_schema_extra"]["example"])
    if not raw.strip():
        raise RequestError(f"empty {kind} request; send a JSON object such as {example}")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise RequestError(f"{kind} request is not UTF-8 text (byte {exc.start}); payloads are UTF-8 JSON") from None
    _check_shape(kind, text)
    try:
        obj = json.loads(text)
    except json.JSONDecodeError as exc:
        raise RequestError(
            f"malformed JSON in {kind} request at line {exc.lineno} column {exc.colno}: {exc.msg};"
            f" send a JSON object such as {example}") from None
    except (ValueError, RecursionError) as exc:  # what _check_shape did not foresee still gets its answer
        raise RequestError(f"{kind} request cannot be decoded: {str(exc)[:200]}; send a JSON object such as"
                           f" {example}") from None
    if not isinstance(obj, dict):
        raise RequestError(
            f"{kind} request must be a JSON object, got a JSON {_json_type(obj)}; send e.g. {example}")
    try:
        return model.model_validate(obj)
    except ValidationError as exc:
        problems = "; ".join(_describe(e, model) for e in exc.errors())
        raise RequestError(f"invalid {kind} request: {problems}; valid fields: {_fields_text(model)}") from None


_STRING = re.compile(r'"(?:[^"\\]|\\.)*"', re.S)
_NOT_BRACKET = re.compile(r"[^\[\]{}]+")
_DIGITS = re.compile(r"\d{%d,}" % (MAX_DIGITS + 1))


def _check_shape(kind: str, text: str) -> None:
    """Depth and number size, checked before json.loads, which recurses per level (deep nesting ran
    out of stack) and turns every digit run into an int (5,000 digits raised ValueError): both used to
    escape as exceptions that left the query without a verdict. Runs only for requests the fast
    path refused, on at most MAX_PAYLOAD bytes."""
    outside = _STRING.sub('""', text)
    depth = deepest = 0
    for ch in _NOT_BRACKET.sub("", outside):
        depth += 1 if ch in "[{" else -1
        if depth > deepest:
            deepest = depth
            if deepest > MAX_DEPTH:
                raise RequestError(f"{kind} request nests arrays/objects more than {MAX_DEPTH} levels deep;"
                                   " requests are flat objects (see the protocol)")
    long = _DIGITS.search(outside)
    if long:
        raise RequestError(f"{kind} request has a number of {len(long.group())} digits; numbers have at most"
                           f" {MAX_DIGITS} digits")


def _json_type(obj: Any) -> str:
    if isinstance(obj, list):
        return "array"
    if isinstance(obj, str):
        return "string"
    if isinstance(obj, bool):
        return "boolean"
    if obj is None:
        return "null"
    return "number"
