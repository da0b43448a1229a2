"""A sentence with no verb and "the other one" (found replaying a newcomer's box-sorting script: "now the
turquoise box" was refused "unknown verb in 'the turquoise box'", and "put it in the other bin" right after
"put the yellow box in bin B" meant bin B again: "other" was dropped as an unknown adjective and the kind
settled by the bin named last, the very one "other" excludes). Generated over every shipped world."""

from __future__ import annotations

import pytest

from executive.language import LanguageError, parse
from executive.scenario import load_scenario, scenario_names

WORLDS = {name: load_scenario(name) for name in scenario_names()}


@pytest.mark.parametrize("world", sorted(WORLDS))
def test_a_name_without_a_verb_is_refused_suggesting_instructions_that_parse(world):
    sc = WORLDS[world]
    lex = sc.lexicon()
    names = sc.object_names + ([f.name for f in sc.fixtures if f.kind != "wall"] if "move to" in sc.verbs else [])
    for name in names:
        for said in (f"the {name}", f"now the {name}", f"{name} please"):
            with pytest.raises(LanguageError) as err:
                parse(said, lex)
            assert name in str(err.value) and "unknown verb" not in str(err.value), str(err.value)
            assert err.value.suggestions, str(err.value)
            for suggestion in err.value.suggestions:
                assert parse(suggestion, lex).text == suggestion


def _pairs(world):
    """Kinds of exactly two things: (kind word, first, second)."""
    lex = WORLDS[world].lexicon()
    out = []
    words = {w for n in lex.names for w in n.split(" ")}
    for w in sorted(words):
        kind = lex.kind_of(w)
        if len(kind) == 2 and w not in {n.lower() for n in lex.names}:
            out.append((w, *kind))
    return out


PAIRS = [(w, *p) for w in sorted(WORLDS) for p in _pairs(w)]


@pytest.mark.parametrize("world, kind, a, b", PAIRS)
def test_the_other_of_two_is_the_one_not_named_last(world, kind, a, b):
    sc = WORLDS[world]
    lex = sc.lexicon()
    verb = "move to" if "move to" in sc.verbs else ("pick up" if a in sc.object_names else None)
    if verb is None:
        verb = "put"
    for last, other in ((a, b), (b, a)):
        fixture = last if last in lex.fixtures else None
        obj = last if last in lex.objects else None
        if verb == "put":
            text = f"put it in the other {kind}"
            got = parse(text, lex, it=last, it_fixture=fixture, it_object=sc.object_names[0]).ref
        else:
            got = parse(f"{verb} the other {kind}", lex, it=last, it_fixture=fixture, it_object=obj).obj
        assert got == other, (last, got)


@pytest.mark.parametrize("world", sorted(WORLDS))
def test_a_mistyped_verb_before_a_name_is_refused_naming_the_verb_it_was_meant_for(world):
    sc = WORLDS[world]
    lex = sc.lexicon()
    name = sc.object_names[0]
    for verb in sc.verbs:
        if verb == "done" or len(verb) < 4:
            continue
        slip = verb[:-2] + verb[-1] + verb[-2]  # the last two letters swapped: "pick pu", "stri"
        try:
            got = parse(f"{slip} {name}", lex)
        except LanguageError as err:  # refused: not as a verbless name, the verb's refusal names the verb
            assert "says nothing to do with it" not in str(err), str(err)
            continue
        assert got.verb == verb and got.obj == name, (slip, got.text)  # read right despite the slip
