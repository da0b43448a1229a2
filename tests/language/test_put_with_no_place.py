"""'drop it in' / 'put the cup on' (the place left unsaid) and 'set the table' (the whole task).

'drop it in' was refused as "unknown reference 'down'" (the drop rule made it 'put it in down'),
'put it in' with "'put' needs a relation" though it has one, and 'set the table' with "'put' needs a
relation: put X on Y ..." as if the table were the thing to put. Each is now refused saying what
is missing, with an example that is itself an instruction of that world. Sweep over the worlds,
the verbs for put, the relation words and the ways the thing is named.
"""

import itertools

import pytest

from executive.language import RELATION_SYNONYMS, LanguageError, parse
from executive.scenario import load_scenario

WORLDS = ("hanoi", "box_sorting", "risotto", "table_setting")
VERBS = ("put", "drop", "place", "set", "lay")
RELATIONS = ("in", "into", "inside", "on", "onto", "on top of")


@pytest.mark.parametrize("scenario", WORLDS)
def test_a_put_with_its_place_left_unsaid_says_to_name_the_place(scenario):
    lex = load_scenario(scenario).lexicon()
    thing = sorted(lex.objects)[0]
    checked = 0
    for verb, rel, said in itertools.product(VERBS, RELATIONS, ("it", f"the {thing}")):
        text = f"{verb} {said} {rel}"
        with pytest.raises(LanguageError) as err:
            parse(text, lex, it_object=thing, holding=(thing,))
        message = str(err.value)
        assert f"'{rel}' but not {rel} what" in message and "unknown reference" not in message, (text, message)
        example = message.split("e.g. '", 1)[1].split("'", 1)[0]  # the example is an instruction of this world
        read = parse(example, lex)
        assert (read.verb, read.obj) == ("put", thing) and read.ref in lex.names, (text, example)
        if RELATION_SYNONYMS[rel] == "in" and lex.insides:
            assert read.relation == "in" and read.ref in lex.insides, (text, example)
        checked += 1
    assert checked == len(VERBS) * len(RELATIONS) * 2


@pytest.mark.parametrize("scenario", WORLDS)
@pytest.mark.parametrize("said", ["set the table", "Set the table please.", "lay the table", "put the table"])
def test_set_the_table_says_the_robot_is_taught_one_step_at_a_time(scenario, said):
    lex = load_scenario(scenario).lexicon()
    with pytest.raises(LanguageError) as err:
        parse(said, lex)
    message = str(err.value)
    assert "needs a relation" not in message and "no thing to put" in message, message
    first = message.split("e.g. '", 1)[1].split("'", 1)[0]
    assert parse(first, lex).verb == "pick up", message  # what to send instead is an instruction here
