"""fleet.search on generated index entries: every word must match a field; name matches rank first."""

from hypothesis import given, settings
from hypothesis import strategies as st

from executive.session.fleet import search

WORDS = st.sampled_from(["fetch", "put", "plate", "bowl", "move", "pick", "stir", "pan", "cup", "set"])


def entry(name, verbs=(), objects=(), keywords=(), steps=()):
    return {"name": name, "kind": "subtask", "version": 1, "verbs": list(verbs), "objects": list(objects),
            "keywords": list(keywords), "steps": list(steps), "robot": None}


entries = st.lists(st.builds(lambda n, v, o, k: entry("_".join(n), v, o, k), st.lists(WORDS, min_size=1, max_size=2),
                             st.lists(WORDS, max_size=2), st.lists(WORDS, max_size=2), st.lists(WORDS, max_size=2)),
                   max_size=8)


@settings(max_examples=200, deadline=None)
@given(entries, st.lists(WORDS, min_size=1, max_size=3))
def test_an_entry_is_found_exactly_when_every_word_is_in_one_of_its_fields(found_in, words):
    hits = {id(e) for e in found_in}
    result = search(found_in, words)
    for e in found_in:
        fields = set(e["name"].split("_")) | set(e["verbs"]) | set(e["objects"]) | set(e["keywords"])
        expected = all(any(f.startswith(w) for f in fields) for w in words)
        assert expected == any(r["name"] == e["name"] and r["verbs"] == e["verbs"] and r["objects"] == e["objects"]
                               and r["keywords"] == e["keywords"] for r in result), (e, words)
    assert len(result) <= len(hits)
    scores = [r["score"] for r in result]
    assert scores == sorted(scores, reverse=True)


def test_a_name_match_ranks_before_a_use():
    found = search([entry("stir_pan", verbs=["stir"], objects=["fetch"]), entry("fetch", verbs=["move to"])], ["fetch"])
    assert [e["name"] for e in found] == ["fetch", "stir_pan"]


def test_prefixes_and_multiword_verbs_match():
    found = search([entry("fetch", verbs=["pick up"], steps=["move to A", "pick up A"])], ["fet", "pick", "up"])
    assert found and found[0]["matched"] == ["fet: name", "pick: verbs, steps", "up: verbs, steps"]
