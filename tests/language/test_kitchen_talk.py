"""What a first-time cook said at the start of a live risotto session against the daemon (found there, each
refused or misread): "First, go to the stove and turn it on" (refused as an unknown verb; with "first,"
dropped it was split as 'go to turn it on'), "go get the olive oil" (unknown verb), "pour in 2 tbsp" at the
pan with the oil in hand, "pour half a cup in", "tip the mushrooms into the pot", "empty the pan into the
bowl". Swept over every source and amount wording of the risotto."""

from __future__ import annotations

import pytest

from executive.language import LanguageError, parse
from executive.scenario import load_scenario

RISOTTO = load_scenario("risotto")
LEX = RISOTTO.lexicon()
SOURCES = [o.name for o in RISOTTO.objects if o.contents]
AMOUNTS = {"2 tbsp": ("2 tbsp", "two tablespoons", "2 tablespoons"), "1/2 cup": ("half a cup", "1/2 cup", "0.5 cup"),
           "1 cup": ("a cup", "one cup", "1 cup")}


@pytest.mark.parametrize("source", SOURCES)
def test_pouring_an_amount_of_what_is_held_into_the_pan_at_hand(source):
    for amount, spoken in AMOUNTS.items():
        for said in spoken:
            for text in (f"pour in {said}", f"pour {said}", f"pour {said} in", f"pour {said} in there"):
                got = parse(text, LEX, it="sauce pan", holding=(source,))
                assert got.text == f"pour {source} into sauce pan {amount}", text


@pytest.mark.parametrize("verb", ["tip", "empty", "dump"])
def test_tipping_is_pouring_all(verb):
    assert parse(f"{verb} the mushrooms into the pot", LEX).text == "pour mushrooms into sauce pan all"
    assert parse(f"{verb} the pan into the bowl", LEX).text == "pour sauce pan into bowl all"


@pytest.mark.parametrize("thing", [o.name for o in RISOTTO.objects])
def test_go_get_is_a_move_and_a_pick_up_spelled_out(thing):
    for said in (f"go get the {thing}", f"go and grab the {thing}", f"go and get {thing}", f"go pick up the {thing}"):
        with pytest.raises(LanguageError) as err:
            parse(said, LEX)
        assert err.value.suggestions == [f"move to {thing}", f"pick up {thing}"], str(err.value)
    assert parse(f"go get the {thing}", load_scenario("box_sorting").lexicon()).verb == "pick up" \
        if thing == "red box" else True


def test_a_leading_first_and_a_second_instruction_in_phrasal_order():
    assert parse("First, go to the stove", LEX).text == "move to stove"
    with pytest.raises(LanguageError) as err:
        parse("First, go to the stove and turn it on", LEX)
    assert "'turn it on'" in str(err.value) and "go to turn" not in str(err.value)
    box = load_scenario("box_sorting").lexicon()
    assert parse("go get the red box", box).text == "pick up red box"
