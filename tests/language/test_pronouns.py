"""'it' stands for what the instructor named last (a newcomer's "pick it up", "put it back on the shelf",
"turn it on"), and `put X back on Y` is `put X on Y`. Generated over every world's names; a session
records the named instruction, so a demonstration taught with pronouns equals one taught with names."""

from __future__ import annotations

import pytest
from hypothesis import given, settings, strategies as st

from executive.hw.world import World
from executive.language import LanguageError, parse
from executive.scenario import load_scenario, scenario_names
from executive.session.teaching import TeachingSession

WORLDS = {name: load_scenario(name) for name in scenario_names()}


@st.composite
def world_names(draw):
    scenario = WORLDS[draw(st.sampled_from(sorted(WORLDS)))]
    obj = draw(st.sampled_from(scenario.object_names))
    fixture = draw(st.sampled_from(scenario.fixture_names))
    return scenario, obj, fixture


@settings(max_examples=200, deadline=None)
@given(world_names(), st.sampled_from(["it", "It", "them", "this one"]))
def test_a_pronoun_is_the_name_named_last(names, pronoun):
    scenario, obj, fixture = names
    lex = scenario.lexicon()
    ctx = {"it": fixture, "it_object": obj, "it_fixture": fixture}
    assert parse(f"pick {pronoun} up", lex, **ctx) == parse(f"pick up {obj}", lex)
    if "move to" in scenario.verbs:
        assert parse(f"move to {pronoun}", lex, **ctx) == parse(f"move to {fixture}", lex)
    if "put" in scenario.verbs:
        assert parse(f"put {pronoun} on {fixture}", lex, **ctx) == parse(f"put {obj} on {fixture}", lex)
        assert parse(f"put {pronoun} back on {fixture}", lex, **ctx) == parse(f"put {obj} on {fixture}", lex)
        assert parse(f"put the {obj} back on the {fixture}.", lex) == parse(f"put {obj} on {fixture}", lex)
        assert parse(f"put back {obj} in {fixture}", lex) == parse(f"put {obj} in {fixture}", lex)
    if "turn on" in scenario.verbs:  # the fixture named last, even right after naming an object
        assert parse(f"turn {pronoun} on", lex, it=obj, it_object=obj, it_fixture=fixture) == \
            parse(f"turn on {fixture}", lex)


@pytest.mark.parametrize("text", ["pick it up", "move to it", "put it on the table", "turn it on"])
def test_a_pronoun_before_anything_was_named_asks_for_the_name(text):
    with pytest.raises(LanguageError, match="say which"):
        parse(text, WORLDS["risotto"].lexicon())


def test_with_nothing_named_a_pronoun_for_an_object_is_the_one_object_held():
    lex = WORLDS["risotto"].lexicon()
    assert parse("put it on the stove", lex, holding=("sauce pan",)).text == "put sauce pan on stove"
    with pytest.raises(LanguageError, match="say which"):
        parse("put it on the stove", lex, holding=("sauce pan", "knife"))


def test_a_demonstration_taught_with_pronouns_records_the_names():
    named = ["move to blue disk", "pick up blue disk", "move to right peg", "put blue disk on right peg"]
    spoken = ["Go to the blue disk.", "pick it up", "move to the right peg", "put it on it"]
    records = []
    for script in (named, spoken):
        with World(load_scenario("hanoi")) as world:
            s = TeachingSession(world, None, task="hanoi", instructor="t", scenario="hanoi")
            s.start()
            results = [s.command(t) for t in script]
            assert [r.status for r in results] == ["success"] * 4, [(r.text, r.reason) for r in results]
            records.append([r.text for r in results])
    assert records[0] == records[1] == named
