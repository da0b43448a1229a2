"""'put the blue disk on the green disk': a disk on top of a peg's stack stands for that peg.

It was refused with advice ("say 'put blue disk on right peg'"): a newcomer names the disk they
see, not the peg under it. Played as random legal and illegal moves (seeded), worded by the disk on
top whenever the target peg has one, against a symbolic Towers of Hanoi: each move is carried out
exactly when the rules allow it, refused for the rule otherwise, and recorded as the peg move.
"""

import random

import pytest

from tests.teaching_helpers import teaching

PEGS = ("left peg", "middle peg", "right peg")
SIZE = {"red disk": 3, "green disk": 2, "blue disk": 1}


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_random_moves_worded_by_the_top_disk_follow_the_rules(seed):
    rng = random.Random(seed)
    pegs = {"left peg": ["red disk", "green disk", "blue disk"], "middle peg": [], "right peg": []}
    worded_by_disk = 0
    with teaching("hanoi") as (s, world):
        for _ in range(8):
            src = rng.choice([p for p in PEGS if pegs[p]])
            dst = rng.choice([p for p in PEGS if p != src])
            disk = pegs[src][-1]
            assert s.command(f"move to {disk}").status == "success"
            assert s.command(f"pick up the {disk}").status == "success"
            top = pegs[dst][-1] if pegs[dst] else None
            target = f"the {top}" if top else dst
            assert s.command(f"move to {target}").status == "success"
            result = s.command(f"put the {disk} on {'top of ' if rng.random() < 0.5 else ''}{target}")
            assert result.text == f"put {disk} on {dst}", result.text  # read, and recorded, as the peg move
            worded_by_disk += top is not None
            if top is None or SIZE[disk] < SIZE[top]:
                assert result.status == "success", result.reason
                pegs[src].pop()
                pegs[dst].append(disk)
            else:
                assert result.status == "refused" and "larger disk on a smaller" in result.reason, result.reason
                assert s.command(f"move to {src}").status == "success"
                assert s.command(f"put {disk} on {src}").status == "success"
            assert {d: world.support(d) for d in SIZE} == {d: p for p, ds in pegs.items() for d in ds}
        assert worded_by_disk >= 2  # the sweep did exercise the disk wording
        assert all(step.instruction.startswith(("move to", "pick up", "put")) for step in s.steps)


def test_a_disk_under_another_is_refused_naming_the_top():
    with teaching("hanoi") as (s, world):
        assert s.command("move to blue disk").status == "success"
        assert s.command("pick up blue disk").status == "success"
        result = s.command("put blue disk on red disk")  # red is under green on the left peg
        assert result.status == "refused"
        assert "red disk is under green disk" in result.reason and "puts it on green disk" in result.reason, result.reason


def test_on_a_table_thing_is_not_on_the_table():
    with teaching("risotto") as (s, world):
        assert s.command("move to knife").status == "success"
        assert s.command("pick up knife").status == "success"
        result = s.command("put knife on olive oil")
        assert result.status == "refused" and result.text == "put knife on olive oil", (result.text, result.reason)
