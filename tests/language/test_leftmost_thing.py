"""'pick up the leftmost box', 'the box on the right': side words for movable things, where they lie now.

Side words worked for fixtures only ("the left bin"): for a box they were an unknown object. Every
world, every kind of movable thing with two or more members, every side wording, against an oracle
computed from the live poses (metres left of the robot's home): the extreme one when it is alone
within 5 cm, else refused naming the tied ones.
"""

import pytest

from executive.language import LanguageError, parse
from executive.scenario import left_of_home
from tests.teaching_helpers import teaching

WORDINGS = {"left": ["the leftmost {k}", "the {k} on the left", "the left {k}", "the {k} on the far left",
                     "the left-hand {k}"],
            "right": ["the rightmost {k}", "the {k} on the right", "the right {k}", "the right-hand {k}"]}


def kinds(world):
    out = {}
    for n in world.objects:
        out.setdefault(n.split(" ")[-1] if not n.split(" ")[-1].isdigit() else n.rsplit(" ", 1)[0], []).append(n)
    return {k: v for k, v in out.items() if len(v) > 1 and all(m in world.scenario.lexicon().kind_of(k, True) for m in v)}


@pytest.mark.parametrize("scenario", ["box_sorting", "table_setting", "risotto", "hanoi"])
def test_side_words_pick_the_extreme_thing_or_name_the_tie(scenario):
    checked = 0
    with teaching(scenario) as (s, world):
        lex, home = world.scenario.lexicon(), world.scenario.robot.home
        for kind, members in sorted(kinds(world).items()):
            where = {m: left_of_home(home, tuple(world.object_pose(m)[0][:2])) for m in members}
            for side, wordings in WORDINGS.items():
                best = max(where.values()) if side == "left" else min(where.values())
                tied = sorted(m for m, v in where.items() if abs(v - best) < 0.05)
                if max(where.values()) - min(where.values()) < 0.05:
                    continue  # all in one place: no side to speak of
                for wording in wordings:
                    text = "pick up " + wording.format(k=kind)
                    if len(tied) == 1:
                        assert parse(text, lex, lateral=s._lateral).obj == tied[0], text
                    else:
                        with pytest.raises(LanguageError, match="about as far") as err:
                            parse(text, lex, lateral=s._lateral)
                        assert err.value.suggestions == tied, text
                    checked += 1
    if scenario in ("box_sorting", "table_setting"):
        assert checked >= 9


def test_sorting_boxes_by_side_end_to_end():
    with teaching("box_sorting") as (s, world):
        picked = s.command("pick up the leftmost box")
        assert (picked.text, picked.status) == ("pick up red box", "success"), picked.reason
        put = s.command("put it in the left bin")
        assert (put.text, put.status) == ("put red box in bin A", "success"), put.reason
        picked = s.command("pick up the box on the right")
        assert (picked.text, picked.status) == ("pick up turquoise box", "success"), picked.reason
