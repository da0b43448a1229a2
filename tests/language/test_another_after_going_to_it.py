"""'move to plate 3', 'take another plate' (holding plate 4) picks up plate 3.

It was refused: "another" left out everything named last, and the plate the robot had only gone to
was named last; what "another" is not is the thing last worked on (picked up, put, poured). And with
only the held plate in reach the refusal said "none of plate 1 ... plate 6 is in the robot's hands or
within its reach" though one was in its hand; it now says which plate that is and where to go.
Swept over the table setting's kinds (and their everyday words); box sorting checks that "another"
is still not the box just put down.
"""

import random

import pytest

from executive.scenario import load_scenario
from tests.teaching_helpers import teaching

KINDS = {"plate": "plate", "bowl": "bowl", "cup": "cup", "fork": "silverware roll"}


@pytest.mark.parametrize("said", sorted(KINDS))
def test_another_is_the_one_gone_to_not_the_one_held(said):
    kind = KINDS[said]
    rng = random.Random(said)
    with teaching("table_setting") as (s, world):
        assert s.command("go to the counter").status == "success"
        first = s.command(f"grab a {said}")
        assert first.status == "success", first.reason
        held = first.instruction.obj
        here = [o for o in world.objects if o.startswith(kind + " ") and o != held and world.in_reach(o)]
        near = s.command(f"take another {said}")
        if not here:  # only the held one within reach: the refusal says so, and where to go
            assert near.status == "refused" and f"the robot holds {held}" in near.reason, near.reason
            assert "move to another first, e.g. 'move to " in near.reason and "none of" not in near.reason
        else:
            assert near.status == "success" and near.instruction.obj in here, (near.text, here)
            return  # both hands full now
        if said == "plate":  # the plates lie wider apart than the arms reach: the refusal is checked
            assert not here
        other = rng.choice([o for o in world.objects if o.startswith(kind + " ") and o != held])
        assert s.command(f"move to {other}").status == "success"
        result = s.command(rng.choice([f"take another {said}", f"pick up another {said}", f"grab the other {said}"]))
        assert (result.status, result.text) == ("success", f"pick up {other}"), (result.text, result.reason)
        assert {world.holder_of(held), world.holder_of(other)} == {"left", "right"}


def test_another_box_is_not_the_one_just_put_down():
    with teaching("box_sorting") as (s, world):
        first = s.command("pick up a box")
        assert first.status == "success", first.reason
        assert s.command("put it down").status == "success"
        again = s.command("pick up another box")
        assert again.status == "success" and again.instruction.obj != first.instruction.obj, again.text


@pytest.mark.parametrize("scenario", ["table_setting", "box_sorting", "hanoi", "risotto"])
def test_the_other_kind_word_or_one_is_the_other_of_that_kind_in_reach(scenario):
    """'grab the other fork' was "unknown object 'other fork'" and 'pick up the other one' "unknown
    object 'other one'": 'other' stayed stuck to an everyday word or to 'one'."""
    from executive.language import KIND_SYNONYMS, parse

    world = load_scenario(scenario)
    lex = world.lexicon()
    checked = 0
    for x in sorted(lex.objects):
        words = x.split(" ")
        kind = next((k for k in [" ".join(words[i:]) for i in range(1, len(words))]
                     + [" ".join(words[:i]) for i in range(len(words) - 1, 0, -1)]
                     if not k.split(" ")[-1].isdigit() and len(lex.kind_of(k, True)) > 1 and x in lex.kind_of(k, True)),
                    None)
        if kind is None:
            continue
        y = next(n for n in lex.kind_of(kind, True) if n != x)
        said = ["one", kind] + [w for w, k in KIND_SYNONYMS.items() if k == kind and " " not in w]
        for word in said:
            for text in (f"pick up the other {word}", f"grab another {word}", f"take that other {word}"):
                read = parse(text, lex, it=x, it_object=x, focus=((), (x,), (x, y)), used=(x,))
                assert read.obj == y, (text, read.text)
                checked += 1
    assert checked >= 6
