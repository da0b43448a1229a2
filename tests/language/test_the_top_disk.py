"""'pick up the top disk': of a kind, the one with nothing on it (where the robot is, when several).

It was refused as ambiguous ("'disk' could be blue disk, green disk, red disk"): the word 'top' was
dropped as one no name has. Seeded random legal Hanoi games played with the top-disk wordings,
each checked against a symbolic Towers of Hanoi: the disk read is the top of the stack at the peg
the robot stands at, and what the robot then does is what the named disk's instruction does.
"""

import random

import pytest

from executive.language import parse
from tests.teaching_helpers import teaching

PEGS = ("left peg", "middle peg", "right peg")
SIZE = {"red disk": 3, "green disk": 2, "blue disk": 1}
PICK = ["pick up the top disk", "pick up the disk on top", "grab the topmost disk", "take the top one",
        "pick up the uppermost disk", "Please pick up the top disk."]
PUT = ["put the top disk on the {peg}", "put it on the {peg}", "place the disk on the {peg}", "put the topmost disk onto the {peg}"]


@pytest.mark.parametrize("seed", [4, 5, 6])
def test_the_top_disk_is_the_top_of_the_stack_at_hand(seed):
    rng = random.Random(seed)
    pegs = {"left peg": ["red disk", "green disk", "blue disk"], "middle peg": [], "right peg": []}
    with teaching("hanoi") as (s, world):
        for _ in range(7):
            src = rng.choice([p for p in PEGS if pegs[p]])
            disk = pegs[src][-1]
            legal = [p for p in PEGS if p != src and (not pegs[p] or SIZE[pegs[p][-1]] > SIZE[disk])]
            dst = rng.choice(legal)
            assert s.command(f"move to {src}").status == "success"
            picked = s.command(rng.choice(PICK))
            assert (picked.text, picked.status) == (f"pick up {disk}", "success"), (picked.text, picked.reason)
            assert s.command(f"move to {dst}").status == "success"
            put = s.command(rng.choice(PUT).format(peg=dst))
            assert (put.text, put.status) == (f"put {disk} on {dst}", "success"), (put.text, put.reason)
            pegs[dst].append(pegs[src].pop())
            assert {d: world.support(d) for d in SIZE} == {d: p for p, ds in pegs.items() for d in ds}


def test_two_stacks_and_nothing_at_hand_is_refused_listing_both_tops():
    with teaching("hanoi") as (s, world):
        for text in ("move to blue disk", "pick up blue disk", "move to right peg", "put blue disk on right peg",
                     "move to middle peg"):
            assert s.command(text).status == "success", text
        s.it_object = s.it = None  # nothing named last: only where the robot stands could settle it
        refused = s.command("pick up the top disk")
        assert refused.status == "refused"
        assert "blue disk" in refused.reason and "green disk" in refused.reason, refused.reason


def test_without_the_world_the_word_top_changes_nothing(hanoi):
    lex = hanoi.lexicon()
    with pytest.raises(Exception, match="could be"):
        parse("pick up the top disk", lex)  # no `uncovered`: as before, the instructor must say which
