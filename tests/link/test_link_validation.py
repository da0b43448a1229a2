"""parse_request answers every payload with a request or a RequestError (never another exception),
and what it accepts can be stored, shown and logged (no surrogates, controls, huge numbers)."""

from __future__ import annotations

import json

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from executive.link.keys import COMMANDS
from executive.link.messages import MAX_DEPTH, RequestError, Verdict, parse_request

FIELDS = ["text", "instructor", "action", "task", "name", "args", "initial", "max_steps"]

json_values = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=20),
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=8), inner, max_size=3),
    max_leaves=12)
requests = st.dictionaries(st.sampled_from(FIELDS) | st.text(max_size=6), json_values, max_size=6)


def _strings(value):
    if isinstance(value, str):
        yield value
    elif isinstance(value, dict):
        for k, v in value.items():
            yield from _strings(k)
            yield from _strings(v)
    elif isinstance(value, (list, tuple)):
        for v in value:
            yield from _strings(v)


def _answer(kind, payload):
    try:
        return parse_request(kind, payload)
    except RequestError as exc:
        assert str(exc), "a refusal without a reason"
        return None


@settings(max_examples=300, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(COMMANDS), requests)
def test_structured_payloads_get_a_request_or_a_reason(kind, body):
    req = _answer(kind, json.dumps(body))
    if req is not None:
        for s in _strings(req.model_dump()):
            s.encode("utf-8")  # raises on a lone surrogate
            assert not any(ord(c) < 32 or 0x7F <= ord(c) <= 0x9F for c in s), repr(s)


@settings(max_examples=300, derandomize=True)
@given(st.sampled_from(COMMANDS), st.binary(max_size=300))
def test_raw_bytes_get_a_request_or_a_reason(kind, raw):
    _answer(kind, raw)


@pytest.mark.parametrize("kind", COMMANDS)
@pytest.mark.parametrize("payload,why", [
    (b'{"text": ' + b"[" * 1000 + b"]" * 1000 + b', "instructor": "p01"}', "levels deep"),
    (b'{"x": ' + b"{\"a\": " * 5000 + b"1" + b"}" * 5000 + b"}", "levels deep"),
    (b'{"max_steps": ' + b"9" * 5000 + b', "task": "hanoi"}', "5000 digits"),
    (b'{"text": "a", "instructor": "p01", "n": -' + b"1" * 4301 + b"}", "4301 digits"),
])
def test_depth_and_number_size_are_refused_before_parsing(kind, payload, why):
    with pytest.raises(RequestError, match=why):
        parse_request(kind, payload)


def test_a_flat_request_is_well_under_the_depth_limit():
    nested = {"task": "hanoi", "initial": {"red disk": "left peg"}}
    assert parse_request("execute", json.dumps(nested)).initial == {"red disk": "left peg"}
    assert MAX_DEPTH >= 2


@pytest.mark.parametrize("field,value,why", [
    ("instructor", "\ud800", "lone surrogate (U+D800)"),
    ("instructor", "p01\x1b[2J", "control character (U+001B)"),
    ("text", "move to red disk\u202e", "control character (U+202E)"),
    ("text", "move\nto red disk", "control character (U+000A)"),
    ("instructor", "p/01", "one key chunk"),
    ("instructor", "p*", "one key chunk"),
    ("instructor", "x" * 65, "at most 64"),
    ("text", "x" * 1001, "at most 1000"),
])
def test_unsafe_text_is_refused_naming_the_field(field, value, why):
    body = {"text": "move to red disk", "instructor": "p01", field: value}
    with pytest.raises(RequestError) as err:
        parse_request("instruction", json.dumps(body))
    assert why in str(err.value) and repr(field) in str(err.value)
    assert json.loads(Verdict.reject(str(err.value)).to_bytes())["ok"] is False  # the refusal itself can be sent


def test_surrogates_in_nested_names_are_refused():
    for body in ({"action": "start", "initial": {"red disk\udc00": "left peg"}},
                 {"action": "select", "name": "fetch_put", "args": ["red disk", "\ud83d"]}):
        with pytest.raises(RequestError, match="surrogate"):
            parse_request("demonstration", json.dumps(body))
