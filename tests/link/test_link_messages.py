"""Request validation as a remote user meets it: every refusal names the field, the reason, the fix."""

from __future__ import annotations

import json

import pytest

from executive.link import (MAX_PAYLOAD, DemonstrationRequest, ExecuteRequest, Feedback, InstructionRequest,
                            RequestError, StatePublication, Verdict, parse_request)


def refusal(kind: str, payload) -> str:
    with pytest.raises(RequestError) as info:
        parse_request(kind, payload)
    return str(info.value)


def test_valid_requests_of_every_kind_parse_into_their_models():
    assert parse_request("instruction", b'{"text": "pick up red disk", "instructor": "p01"}') == \
        InstructionRequest(text="pick up red disk", instructor="p01")
    assert parse_request("correction", '{"text": "move to right peg", "instructor": "p02"}').instructor == "p02"
    assert parse_request("interrupt", '{"action": "stop"}').action == "stop"
    demo = parse_request("demonstration", '{"action": "start", "task": "hanoi", "instructor": "p01"}')
    assert isinstance(demo, DemonstrationRequest) and demo.task == "hanoi"
    sel = parse_request("demonstration", '{"action": "select", "name": "fetch", "args": ["mushrooms", "bowl"]}')
    assert sel.args == ["mushrooms", "bowl"]
    run = parse_request("execute", '{"task": "hanoi", "initial": {"red disk": "left peg"}, "max_steps": 40}')
    assert run == ExecuteRequest(task="hanoi", initial={"red disk": "left peg"}, max_steps=40)
    assert parse_request("execute", '{"task": "hanoi", "initial": null}').initial is None


def test_malformed_json_says_where_and_shows_a_valid_payload():
    msg = refusal("instruction", b'{"text": "pick up red disk"')
    assert "malformed JSON" in msg and "line 1 column" in msg and '"instructor"' in msg


def test_missing_field_is_named_with_the_valid_fields():
    msg = refusal("instruction", b'{"text": "pick up red disk"}')
    assert "'instructor' is missing" in msg and "valid fields: text (required), instructor (required)" in msg


def test_unknown_field_is_named_not_ignored():
    msg = refusal("instruction", b'{"text": "pick up red disk", "instuctor": "p01"}')
    assert "unknown field 'instuctor'" in msg and "valid fields" in msg


def test_wrong_type_and_wrong_action_say_what_was_given_and_what_is_valid():
    msg = refusal("instruction", b'{"text": 5, "instructor": "p01"}')
    assert "'text'" in msg and "string" in msg and "int 5" in msg
    msg = refusal("interrupt", b'{"action": "jump"}')
    assert "'jump'" in msg and "'pause', 'resume' or 'stop'" in msg
    msg = refusal("execute", b'{"task": "hanoi", "max_steps": "5"}')
    assert "'max_steps'" in msg and "integer" in msg
    msg = refusal("execute", b'{"task": "hanoi", "initial": {"red disk": 3}}')
    assert "'initial.red disk'" in msg


def test_blank_text_and_select_without_name_are_refused():
    assert "must not be empty" in refusal("instruction", b'{"text": "  ", "instructor": "p01"}')
    assert "'name' is required when action is 'select'" in refusal("demonstration", b'{"action": "select"}')
    assert "only valid with action 'select'" in refusal("demonstration", b'{"action": "undo", "name": "x"}')


def test_oversized_empty_non_object_and_non_utf8_payloads():
    big = json.dumps({"text": "x" * (1024 * 1024), "instructor": "p01"}).encode()
    msg = refusal("instruction", big)
    assert "64 KiB" in msg and str(len(big)) in msg
    under = json.dumps({"text": "x" * (MAX_PAYLOAD - 40), "instructor": "p01"}).encode()
    assert len(under) <= MAX_PAYLOAD and "at most 1000" in refusal("instruction", under)  # decoded, then too long
    longest = json.dumps({"text": "x" * 1000, "instructor": "p01"}).encode()
    assert parse_request("instruction", longest).instructor == "p01"
    assert "empty" in refusal("instruction", b"")
    assert "got a JSON array" in refusal("instruction", b"[1, 2]")
    assert "not UTF-8" in refusal("instruction", b"\xff\xfe{}")
    assert "valid kinds: instruction" in refusal("teleport", b"{}")


def test_verdicts_and_publications_serialise_to_the_protocol_json():
    assert json.loads(Verdict.accept("c7").to_bytes()) == {"ok": True, "id": "c7", "error": None}
    assert json.loads(Verdict.reject("no").to_bytes()) == {"ok": False, "id": None, "error": "no"}
    with pytest.raises(ValueError):
        Verdict(ok=False, id="c1", error=None)
    fb = Feedback(seq=3, kind="help", ref="c1", text="which?", data={"reason": "ambiguous", "options": ["a"]})
    assert json.loads(fb.model_dump_json())["data"]["reason"] == "ambiguous"
    with pytest.raises(ValueError):
        Feedback(seq=1, kind="shrug")
    st = StatePublication(state={"blue disk": "right peg", "stove": True, "broth": 2}, mode="paused")
    assert json.loads(st.model_dump_json()) == {
        "state": {"blue disk": "right peg", "stove": True, "broth": 2}, "mode": "paused", "running": None}
