"""Whatever a person types, the language answers with an instruction or a LanguageError (never a crash,
which the daemon would report as an internal error), and what it understood is canonical: its text reads
back as the same instruction. Hypothesis over sentences made of every world's names, the verb and relation
synonyms, number words, pronouns, articles and punctuation."""

from __future__ import annotations

from hypothesis import given, settings, strategies as st

from executive.language import (NUMBER_WORDS, RELATION_SYNONYMS, SIDELESS, VERB_SYNONYMS, LanguageError, parse)
from executive.scenario import load_scenario, scenario_names

WORLDS = {name: load_scenario(name) for name in scenario_names()}
GLUE = ["the", "a", "it", "them", "please", "and", "then", "back", "down", "up", "with", "left", "right", "hand",
        "of", "#", "no.", "number", "1/2", "0", "2tbs", "cups", "all", "everything", "for", "5", "minutes", "first",
        "another", ",", ".", "!", "?", "add", "to", "into", "door", "bottle", "plates", "kitchen", "dining room"]


@st.composite
def sentences(draw):
    scenario = WORLDS[draw(st.sampled_from(sorted(WORLDS)))]
    lex = scenario.lexicon()
    vocabulary = sorted(lex.names) + sorted(VERB_SYNONYMS) + list(lex.verbs) + sorted(RELATION_SYNONYMS) + \
        list(SIDELESS) + sorted(NUMBER_WORDS) + GLUE
    words = draw(st.lists(st.sampled_from(vocabulary), min_size=1, max_size=8))
    objects = sorted(lex.objects)
    held = tuple(draw(st.lists(st.sampled_from(objects), max_size=2, unique=True)))
    named = draw(st.sampled_from([None] + objects))
    return lex, " ".join(words), held, named, tuple(draw(st.lists(st.sampled_from(objects), max_size=3, unique=True)))


@settings(max_examples=400, deadline=None)
@given(sentences())
def test_any_sentence_is_an_instruction_or_a_language_error_and_what_is_understood_is_canonical(case):
    lex, text, held, named, reach = case
    try:
        got = parse(text, lex, it=named, it_object=named, holding=held, focus=(held, (named,) if named else (), reach))
    except LanguageError as exc:
        assert str(exc)  # says what was wrong
        return
    assert parse(got.text, lex) == got, (text, got.text)
