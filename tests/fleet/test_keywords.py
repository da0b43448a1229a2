"""Keywords at Finished (issue 16 item 3): validated, stored with the demonstration, served on
`library/**`, matched by `library search` — over a real daemon process and through the CLI."""

import json
import sys
from pathlib import Path

import pytest
from hypothesis import given, settings, strategies as st

from executive.link.messages import MAX_KEYWORD, MAX_KEYWORDS, RequestError, check_keywords, parse_request
from executive.memory import Library
from fleet_helpers import executive, json_lines

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "daemon"))
from daemon_helpers import DaemonProcess  # noqa: E402

HANOI = ["move to blue disk", "pick up blue disk", "move to right peg", "put blue disk on right peg"]


@settings(max_examples=200, deadline=None)
@given(st.lists(st.text(max_size=MAX_KEYWORD + 5), max_size=MAX_KEYWORDS + 3))
def test_a_keyword_list_is_taken_exactly_when_every_keyword_is_short_printable_text(words):
    valid = (len(words) <= MAX_KEYWORDS and all(w.strip() and len(w.strip()) <= MAX_KEYWORD for w in words)
             and not any(ord(c) < 32 or 127 <= ord(c) <= 159 or 0xD800 <= ord(c) <= 0xDFFF
                         or 0x202A <= ord(c) <= 0x202E or 0x2066 <= ord(c) <= 0x2069 for w in words for c in w.strip()))
    try:
        out = check_keywords(words)
    except ValueError as exc:
        assert not valid, (words, exc)
        assert "keywords are a list of at most 16 short texts" in str(exc)  # the rule, every time
        return
    assert valid, words
    first: dict[str, str] = {}
    for w in words:  # stripped, the first spelling of each word (ignoring case) kept, in order
        first.setdefault(w.strip().lower(), w.strip())
    assert out == list(first.values())


def test_keywords_only_with_finish_and_errors_name_the_rule():
    with pytest.raises(RequestError, match="'keywords' is only valid with action 'finish', not 'start'"):
        parse_request("demonstration", json.dumps({"action": "start", "keywords": ["x"]}))
    with pytest.raises(RequestError, match=r"keyword 2 \('a\\x1bb'\) contains a control character \(U\+001B\)"):
        parse_request("demonstration", json.dumps({"action": "finish", "keywords": ["ok", "a\x1bb"]}))


@pytest.mark.daemon
def test_finish_with_keywords_over_zenoh_is_searchable_and_a_bad_list_finishes_nothing(tmp_path):
    daemon = DaemonProcess(tmp_path / "lib", "hanoi")
    try:
        c = daemon.client()
        assert c.demonstration("start", "hanoi", "p01")["ok"]
        for text in HANOI:
            v = c.instruction(text, "p01")
            assert v["ok"], v
            assert c.wait_feedback(lambda m: m["ref"] == v["id"] and m["kind"] in ("success", "error"), 60)["kind"] == \
                "success"
        bad = c.demonstration("finish", instructor="p01", keywords=["towers", "x" * 41])
        assert not bad["ok"] and "keyword 2" in bad["error"] and "at most 40" in bad["error"], bad
        assert c.wait_state(lambda s: s["mode"] == "teach", 5)  # still in progress: nothing finished
        good = c.demonstration("finish", instructor="p01", keywords=[" Towers ", "puzzle", "towers"])
        assert good["ok"], good
        done = c.wait_feedback(lambda m: m["ref"] == good["id"] and m["kind"] == "success", 30)
        assert done["data"]["keywords"] == ["Towers", "puzzle"]
    finally:
        daemon.close()
    with Library(tmp_path / "lib") as library:
        (record,) = library.demonstrations("hanoi")
        assert record.info.complete and record.info.summary["keywords"] == ["Towers", "puzzle"]
    learned = executive("learn", "hanoi", "--include-failed", library=tmp_path / "lib")  # (one disk: goal not reached)
    assert learned.returncode == 0, learned.stderr
    found = json_lines(executive("library", "search", "tow", "--json", library=tmp_path / "lib").stdout)
    by_name = {r["name"]: r for r in found}
    assert by_name["hanoi"]["kind"] == "task" and by_name["hanoi"]["keywords"] == ["Towers", "puzzle"], found
    assert all(r["matched"] == ["tow: keywords"] for r in found)  # found by the keyword alone (a prefix)
    assert json_lines(executive("library", "search", "puzzles", "--json", library=tmp_path / "lib").stdout) == []


def test_demonstrate_scripts_take_keywords_and_refuse_bad_ones_naming_the_line(tmp_path):
    good = tmp_path / "good.jsonl"
    good.write_text(json.dumps({"task": "hanoi", "instructor": "p02", "instructions": HANOI,
                                "keywords": ["stacking"]}) + "\n")
    out = executive("demonstrate", "hanoi", "--script", good, library=tmp_path / "lib")
    assert out.returncode == 0, out.stderr
    with Library(tmp_path / "lib") as library:
        assert library.demonstrations("hanoi")[0].info.summary["keywords"] == ["stacking"]
    bad = tmp_path / "bad.jsonl"
    bad.write_text(json.dumps({"task": "hanoi", "instructions": HANOI, "keywords": ["ok", "tab\there"]}) + "\n")
    out = executive("demonstrate", "hanoi", "--script", bad, library=tmp_path / "other")
    assert out.returncode == 2
    assert "bad.jsonl:1" in out.stderr and "keyword 2" in out.stderr and "control character" in out.stderr, out.stderr
