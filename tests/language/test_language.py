"""The instruction language: exact round trips and errors that name the closest valid words."""

import pytest

from executive.language import LanguageError, parse, parse_amount
from executive.scenario import load_scenario

HANOI = load_scenario("hanoi").lexicon()
BOXES = load_scenario("box_sorting").lexicon()

CANONICAL = [
    "move to red disk", "pick up red disk", "put red disk on right peg", "done",
    "pick up blue disk with left gripper",
]


@pytest.mark.parametrize("text", CANONICAL)
def test_round_trip_exact(text):
    assert parse(text, HANOI).text == text


def test_round_trip_box_sorting_keeps_scenario_spelling():
    assert parse("put yellow box in bin B", BOXES).text == "put yellow box in bin B"
    assert parse("PUT Yellow Box IN Bin b", BOXES).text == "put yellow box in bin B"


def test_generic_forms_round_trip_without_lexicon():
    for text in ["put bowl 2 left of plate 2", "pour olive oil into sauce pan 2 tbsp", "pour chicken broth into sauce pan 1/2 cup",
                 "wait 5 min", "turn on stove", "open refrigerator", "put cup down", "stir sauce pan", "chop mushrooms",
                 "pour rice into sauce pan all", "wait 30 s"]:
        assert parse(text).text == text


def test_synonyms_print_canonical():
    assert parse("go to left peg", HANOI).text == "move to left peg"
    assert parse("grab blue disk", HANOI).text == "pick up blue disk"


def test_unknown_object_lists_valid_and_closest():
    with pytest.raises(LanguageError) as err:
        parse("move to unicorn", HANOI)
    msg = str(err.value)
    assert "unicorn" in msg and "red disk" in msg and "right peg" in msg
    with pytest.raises(LanguageError) as err:
        parse("pick up blu disk", HANOI)
    assert err.value.suggestions[0] == "blue disk"


def test_unknown_verb_names_closest():
    with pytest.raises(LanguageError) as err:
        parse("pik up red disk", HANOI)
    assert "pick up" in err.value.suggestions


def test_verb_not_in_world_is_refused():
    with pytest.raises(LanguageError) as err:
        parse("move to red box", BOXES)
    assert "not used in this world" in str(err.value)


def test_fixture_cannot_be_picked_up():
    with pytest.raises(LanguageError) as err:
        parse("pick up left peg", HANOI)
    assert "fixture" in str(err.value) and "blue disk" in str(err.value)


def test_bad_amount_lists_valid_amounts():
    with pytest.raises(LanguageError) as err:
        parse_amount("2 gallons")
    assert "tbsp" in str(err.value) and "1/2 cup" in str(err.value)


def test_empty_and_trailing_words():
    with pytest.raises(LanguageError):
        parse("   ", HANOI)
    with pytest.raises(LanguageError):
        parse("done now", HANOI)


def test_subtask_call_arguments_are_names_or_amounts():
    from executive.language import parse_option
    lex = load_scenario("hanoi").lexicon()
    assert parse_option("fetch_put(Blue Disk, right peg)", lex).text == "fetch_put(blue disk, right peg)"
    assert parse_option("fetch_pour(blue disk, right peg, 1/2 cup)", lex).text == "fetch_pour(blue disk, right peg, 1/2 cup)"
    with pytest.raises(LanguageError) as err:
        parse_option("fetch_put(unicorn, right peg)", lex)
    assert "unicorn" in str(err.value) and "blue disk" in str(err.value)
