"""A newcomer's names for things: "the fridge", "the table" (found at the first try of a held-out
table-setting script: both were refused although each meant exactly one thing in the world).

Generated over every name of every shipped world: the last words of a name are understood exactly when
they name one thing; when they name several, the refusal lists the valid names."""

import pytest

from executive.language import NAME_SYNONYMS, LanguageError, parse
from executive.commands.common import known_scenarios
from executive.scenario import load_scenario

WORLDS = known_scenarios()


def _tails(names):
    """Every proper word-suffix of every name, with the names it ends."""
    out: dict[str, set[str]] = {}
    for name in names:
        words = name.split()
        for i in range(1, len(words)):
            out.setdefault(" ".join(words[i:]), set()).add(name)
    return out


@pytest.mark.parametrize("world", WORLDS)
def test_the_last_words_of_exactly_one_name_mean_that_name(world):
    lex = load_scenario(world).lexicon()
    tails = _tails(lex.names)
    checked = 0
    for tail, owners in sorted(tails.items()):
        if tail in {n.lower() for n in lex.names}:
            continue  # a name of its own ("counter" and "kitchen counter" would both exist): exact wins
        if len(owners) == 1:
            assert lex.canonical(tail, "place") == next(iter(owners))
            checked += 1
        else:
            with pytest.raises(LanguageError) as err:
                lex.canonical(tail, "place")
            assert all(o in str(err.value) for o in owners), str(err.value)  # the valid names are listed
            checked += 1
    assert checked > 0, f"{world}: no multi-word names to check"


@pytest.mark.parametrize("world", WORLDS)
def test_everyday_words_mean_the_worlds_thing_only_where_it_has_it(world):
    lex = load_scenario(world).lexicon()
    names = {n.lower(): n for n in lex.names}
    for word, meant in NAME_SYNONYMS.items():
        if meant in names:
            assert lex.canonical(word.upper(), "place") == names[meant]
        elif word not in names and not any(n.endswith(" " + word) for n in names):
            with pytest.raises(LanguageError):
                lex.canonical(word, "place")


def test_the_newcomers_table_setting_words():
    lex = load_scenario("table_setting").lexicon()
    assert parse("Go to the fridge.", lex).text == "move to refrigerator"
    assert parse("move to table", lex).text == "move to dining table"
    with pytest.raises(LanguageError) as err:  # six cups: which one?
        parse("pick up the cup", lex)
    assert "cup 1" in str(err.value) and "cup 6" in str(err.value)
