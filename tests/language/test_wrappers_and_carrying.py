"""How people wrap an instruction and how they ask for a thing to be carried (found replaying a newcomer's
box-sorting and risotto scripts): "could you pick up the red box", "put it in bin A too", "that's it,
thanks", "pick the blue box" (no 'up'), "take the red box out of bin A", "remove the red box from bin A",
"pick up the red box from the table" were refused as unknown verbs or objects; "move the red box to
bin A" was refused as "the verb 'move to' is not used in this world", which tells a box sorter nothing.
A carrying sentence is still refused (one instruction is one step), but the refusal spells out the
instructions it takes, each of which parses. Kitchen wording: "wait 1 min 30 s", "let it cook for 5
minutes", "give it a stir", a bare "stir" (the pan named last), "add the rice" (where to is asked for),
"put the plate at placemat 1". Generated over every shipped world's names; Hypothesis over the wrappers."""

from __future__ import annotations

import pytest
from hypothesis import given, settings, strategies as st

from executive.language import LanguageError, parse
from executive.scenario import load_scenario, scenario_names

WORLDS = {name: load_scenario(name) for name in scenario_names()}
PREFIXES = ("could you ", "can you ", "would you please ", "please ", "now ", "next, ", "ok ", "okay, now ",
            "hi robot, ", "hello, ", "hey robot, can you ", "hi there, please ",
            "and then ", "i want you to ", "robot, ", "after that ", "then ", "")
SUFFIXES = (" too", " as well", " please", ", thanks", " thank you", " again", " for me", "!", ".", "")


def _canonical(world: str) -> list[str]:
    sc = WORLDS[world]
    out = []
    for o in sc.object_names:
        out.append(f"pick up {o}")
        for f in sc.fixtures:
            if f.accepts:
                out.append(f"put {o} {f.accepts[0]} {f.name}")
    if "move to" in sc.verbs:
        out += [f"move to {f.name}" for f in sc.fixtures if f.kind != "wall"]
    return out


CANONICAL = [(w, t) for w in sorted(WORLDS) for t in _canonical(w)]


@settings(max_examples=300, deadline=None)
@given(case=st.sampled_from(CANONICAL), before=st.sampled_from(PREFIXES), after=st.sampled_from(SUFFIXES),
       shout=st.booleans())
def test_a_polite_or_chatty_wrapper_does_not_change_the_instruction(case, before, after, shout):
    world, text = case
    said = f"{before}{text}{after}"
    said = said[0].upper() + said[1:] if shout else said
    assert parse(said, WORLDS[world].lexicon()).text == text


@pytest.mark.parametrize("world", sorted(WORLDS))
def test_taking_a_thing_from_where_it_is_is_picking_it_up(world):
    sc = WORLDS[world]
    lex = sc.lexicon()
    for o in sc.objects:
        for said in (f"take the {o.name} out of the {o.on}", f"remove the {o.name} from the {o.on}",
                     f"pick up the {o.name} from the {o.on}", f"take out the {o.name}", f"pick the {o.name}",
                     f"get the {o.name} off the {o.on}"):
            assert parse(said, lex).text == f"pick up {o.name}", said


@pytest.mark.parametrize("world", sorted(WORLDS))
def test_carrying_a_thing_is_refused_spelling_out_the_instructions_it_takes(world):
    sc = WORLDS[world]
    lex = sc.lexicon()
    moves = "move to" in sc.verbs
    for o in sc.object_names[:4]:
        for f in [f for f in sc.fixtures if f.accepts][:3]:
            for verb in ("move", "bring", "carry", "take"):
                said = f"{verb} the {o} to the {f.name}"
                with pytest.raises(LanguageError) as err:
                    parse(said, lex)
                steps = err.value.suggestions
                assert steps[-1] == f"put {o} {f.accepts[0]} {f.name}", str(err.value)
                assert f"pick up {o}" in steps and (f"move to {f.name}" in steps) == moves, str(err.value)
                assert "not used in this world" not in str(err.value)
                for step in steps:  # what the refusal tells a person to send is understood
                    assert parse(step, lex).text == step


def test_the_kitchens_wording_of_time_stirring_and_adding():
    lex = WORLDS["risotto"].lexicon()
    assert parse("wait 1 min 30 s", lex).text == "wait 90 s"
    assert parse("wait 2 minutes and 30 seconds", lex).text == "wait 150 s"
    assert parse("wait 1 minute 0 seconds", lex).text == "wait 1 min"
    assert parse("let it cook for 5 minutes", lex).text == "wait 5 min"
    assert parse("simmer for 2 min", lex).text == "wait 2 min"
    assert parse("give it a stir", lex, it="sauce pan").text == "stir sauce pan"
    assert parse("give the pan a good stir", lex).text == "stir sauce pan"
    assert parse("stir", lex, it="sauce pan").text == "stir sauce pan"
    with pytest.raises(LanguageError) as err:
        parse("add the rice", lex)
    assert "add X to Y" in str(err.value) and "unknown verb" not in str(err.value)
    ts = WORLDS["table_setting"].lexicon()
    assert parse("put plate 1 at placemat 1", ts).text == "put plate 1 on placemat 1"
    assert parse("put the cup at the right of plate 1", ts, holding=("cup 1",), focus=(("cup 1",),)).text == "put cup 1 right of plate 1"
    box = WORLDS["box_sorting"].lexicon()
    assert parse('put the red box into bin "A"', box).text == "put red box in bin A"
    assert parse("that's it, thanks", box).text == "done"


@pytest.mark.parametrize("world", sorted(WORLDS))
def test_two_things_put_at_once_and_taking_back_are_refused_saying_what_to_send(world):
    sc = WORLDS[world]
    lex = sc.lexicon()
    a, b = sc.object_names[:2]
    f = next(f for f in sc.fixtures if f.accepts)
    rel = f.accepts[0]
    with pytest.raises(LanguageError) as err:
        parse(f"put the {a} and the {b} {rel} the {f.name}", lex)
    sends = [s for s in str(err.value).split("'")[3::2]]  # the quoted instructions after the echo
    assert [parse(s, lex).text for s in sends] == [f"put {a} {rel} {f.name}", f"put {b} {rel} {f.name}"], str(err.value)
    for said in ("undo that", "Undo.", "undo please", "oops", "scratch that", "take that back"):
        with pytest.raises(LanguageError) as err:
            parse(said, lex)
        assert err.value.suggestions == ["undo"], str(err.value)
    for verb in ("toss", "throw"):
        assert parse(f"{verb} the {a} {rel} the {f.name} gently", lex).text == f"put {a} {rel} {f.name}"


KINDS = [(w, k) for w in ("table_setting", "hanoi", "box_sorting")
         for k in sorted({n.rsplit(" ", 1)[0] if n.rsplit(" ", 1)[-1].isdigit() else n.split(" ")[-1]
                          for n in WORLDS[w].object_names})]


@pytest.mark.parametrize("world, kind", KINDS)
def test_several_things_at_once_are_refused_one_per_instruction(world, kind):
    """'pick up two cups' was taken as one cup (the count word dropped, the plural made singular)."""
    lex = WORLDS[world].lexicon()
    members = lex.kind_of(kind, True)
    if len(members) < 2:
        pytest.skip("one of its kind")
    plural = kind + ("es" if kind.endswith(("x", "s", "sh")) else "s")
    for count in ("two", "both", "all the", "the 2", "three", "both of the"):
        with pytest.raises(LanguageError) as err:
            parse(f"pick up {count} {plural}", lex, focus=((), members, members))
        assert "one per instruction" in str(err.value), str(err.value)
        assert parse(f"pick up {err.value.suggestions[0]}", lex).obj in members
