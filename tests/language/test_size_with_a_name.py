"""A size word before a full name ('the small blue disk'): found teaching hanoi as a newcomer, where
it was refused as an unknown object 'small blue disk'. The size word is checked against the name:
it agrees (blue is the smallest disk) and the name is read; it contradicts ('the big blue disk') and
the refusal says which one is the big one; it says nothing checkable (sizes tie) and the name is read.
Generated over every world's movable objects and every size word."""

from __future__ import annotations

import pytest

from executive.language import SIZE_WORDS, LanguageError, parse
from executive.scenario import load_scenario, scenario_names


def _cases():
    for world in scenario_names():
        lex = load_scenario(world).lexicon()
        verb = "pick up" if "pick up" in lex.verbs else None
        if verb is None:
            continue
        for name in sorted(lex.objects):
            kind = name.split()[-1]
            if len(lex.kind_of(kind, movable=True)) < 2 or name.lower() == kind:
                continue
            for word in SIZE_WORDS:
                yield world, name, kind, word


CASES = list(_cases())


def test_the_sweep_sees_worlds_where_sizes_decide():
    lex = load_scenario("hanoi").lexicon()
    assert lex.by_size("small disk") == "blue disk" and lex.by_size("big disk") == "red disk"
    assert any(w == "hanoi" for w, *_ in CASES)


@pytest.mark.parametrize(("world", "name", "kind", "word"), CASES)
def test_a_size_word_before_a_name_is_checked_against_it(world, name, kind, word):
    lex = load_scenario(world).lexicon()
    picked = lex.by_size(f"{word} {kind}")
    text = f"pick up the {word} {name}"
    if picked is None or picked == name:  # nothing to check, or it agrees: the name is read
        assert parse(text, lex).obj == name, text
    else:
        with pytest.raises(LanguageError) as err:
            parse(text, lex)
        assert picked in str(err.value) and name in str(err.value), str(err.value)


def test_hanoi_newcomer_words():
    lex = load_scenario("hanoi").lexicon()
    assert parse("move to the small blue disk", lex).text == "move to blue disk"
    assert parse("pick up the largest red disk", lex).text == "pick up red disk"
    with pytest.raises(LanguageError, match="the big disk is red disk"):
        parse("pick up the big blue disk", lex)
