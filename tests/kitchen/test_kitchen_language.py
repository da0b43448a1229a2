"""Issue 5: the kitchen instructions parse and print back exactly; errors name the closest valid words."""

import pytest

from executive.language import LanguageError, parse

ROUND_TRIP = {
    "risotto": ["pour chicken broth into sauce pan 1/2 cup", "pour olive oil into sauce pan 2 tbsp",
                "pour sauce pan into bowl all", "stir sauce pan", "chop mushrooms", "wait 5 min", "wait 30 s",
                "turn on stove", "turn off stove", "put knife on table", "pick up spoon with right gripper"],
    "table_setting": ["pick up cup 1 with left gripper", "put bowl 1 left of plate 1",
                      "put silverware roll 2 right of bowl 2", "put plate 3 on placemat 3", "put plate 1 down",
                      "open refrigerator", "close refrigerator", "move to placemat 6"],
}


@pytest.mark.parametrize("scenario_name", list(ROUND_TRIP))
def test_round_trip(scenario_name, risotto, table_setting):
    lex = {"risotto": risotto, "table_setting": table_setting}[scenario_name].lexicon()
    for text in ROUND_TRIP[scenario_name]:
        ins = parse(text, lex)
        assert ins.text == text and parse(ins.text, lex) == ins
    assert parse("Pour  Olive Oil into Sauce Pan 2 Tbsp", lex if scenario_name == "risotto" else None).text == \
        "pour olive oil into sauce pan 2 tbsp"


@pytest.mark.parametrize("text, needles", [
    ("pour olive oil into sauce pan 2 gallons", ["invalid amount '2 gallons'", "N tbsp", "N/M cup", "all"]),
    ("chop mushroms", ["'mushrooms'"]),
    ("stri sauce pan", ["'stir'"]),
    ("pick up stove", ["fixture", "sauce pan"]),
    ("wait a while", ["N min", "N s"]),
    ("open refrigerator", ["not used in this world", "turn off"]),
])
def test_errors_name_what_is_valid(risotto, text, needles):
    with pytest.raises(LanguageError) as err:
        parse(text, risotto.lexicon())
    for needle in needles:
        assert needle in str(err.value), str(err.value)
