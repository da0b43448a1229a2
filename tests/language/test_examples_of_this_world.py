"""A refusal's example uses this world's names.

'put it in the grey bin' before anything was named was refused "... say which object: e.g. put cup
on table" in box sorting, a world with no cup (and in Towers of Hanoi, "pick up cup"): the example
was one fixed sentence for every world. Each example a pronoun or an empty slot refusal gives must be
an instruction of that world.
"""

import pytest

from executive.language import LanguageError, parse
from executive.scenario import load_scenario

WORLDS = ("hanoi", "box_sorting", "risotto", "table_setting")


@pytest.mark.parametrize("scenario", WORLDS)
def test_the_example_in_a_refusal_is_an_instruction_of_this_world(scenario):
    sc = load_scenario(scenario)
    lex = sc.lexicon()
    place = sorted(lex.fixtures)[0]
    checked = 0
    for verb, said in (("pick up", "pick up it"), ("pick up", "pick up"), ("put", f"put it on {place}"),
                       ("put", "drop it in the grey bin"), ("move to", "move to it"), ("move to", "move to")):
        if verb not in sc.verbs:
            continue
        with pytest.raises(LanguageError) as err:
            parse(said, lex)
        example = str(err.value).split("e.g. ", 1)[1].strip("'")
        assert parse(example, lex).verb == verb, (said, str(err.value))
        checked += 1
    assert checked >= 3
