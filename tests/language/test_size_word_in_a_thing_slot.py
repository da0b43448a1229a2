"""'pick up the middle one' in Towers of Hanoi: the middle-sized disk, not the middle peg.

It was refused ("'middle peg' is a fixture and cannot be the object"): the size word 'middle' is also
the first word of a fixture's name, and that name won even where only a movable thing can be meant.
And 'put it on the top disk' with a disk in hand named the held disk ("cannot put blue disk
relative to itself"): the disk it took off stood for "the top disk" in the place slot too.
A newcomer's whole Towers of Hanoi in such words reaches the goal; the sweeps check every world.
"""

import random

import pytest

from executive.language import SIZE_WORDS, parse
from executive.scenario import load_scenario
from tests.teaching_helpers import teaching

WORLDS = ("hanoi", "box_sorting", "risotto", "table_setting")


@pytest.mark.parametrize("scenario", WORLDS)
def test_a_size_word_before_one_picks_by_size_where_only_a_thing_can_be_meant(scenario):
    lex = load_scenario(scenario).lexicon()
    checked = 0
    ranked = sorted((v, n) for n, v in dict(lex.sizes).items() if n in lex.objects)
    if len({v for v, _ in ranked}) != len(ranked):
        return  # sizes tie: no size word picks one of every movable thing here
    for word, order in SIZE_WORDS.items():
        if order == "mid" and len(ranked) != 3:
            continue
        meant = ranked[0][1] if order == "min" else ranked[-1][1] if order == "max" else ranked[1][1]
        for said in (f"pick up the {word} one", f"grab the {word} one", f"take the {word} one please"):
            assert parse(said, lex).obj == meant, said
            checked += 1
    if scenario == "hanoi":
        assert checked >= 3 * 3  # small, middle, large at least
        assert parse("move to the middle one", lex).obj == "middle peg"  # a place: the peg's name still wins


SAID = ["go to the top disk", "grab it", "Drive to the right peg.", "put it down on the right peg",
        "go to the left peg", "pick up the middle one", "walk to the middle peg", "drop it on the middle peg",
        "go to the right peg", "pick up the top disk", "move to middle peg", "put it on the green one",
        "move to the left peg", "pick up the big one", "move to the rightmost peg", "put it down",
        "move to the middle peg", "pick up the top disk", "go to the leftmost peg", "put it on the left peg",
        "move to middle peg", "lift the green disk", "move to right peg", "put it on top of the red disk.",
        "move to the left peg", "get the small one", "go to right peg", "put it on the top disk"]


def test_a_newcomers_towers_of_hanoi_reaches_the_goal():
    with teaching("hanoi") as (s, world):
        for said in SAID:
            result = s.command(said)
            assert result.status == "success", (said, result.text, result.reason)
        assert world.goal_reached(), world.goal_unmet()


PEGS = ("left peg", "middle peg", "right peg")
SIZE = {"red disk": 3, "green disk": 2, "blue disk": 1}


@pytest.mark.parametrize("seed", [4, 5, 6])
def test_put_it_on_the_top_disk_is_the_top_of_the_stack_in_front_not_the_one_held(seed):
    rng = random.Random(seed)
    pegs = {"left peg": ["red disk", "green disk", "blue disk"], "middle peg": [], "right peg": []}
    said_top = 0
    with teaching("hanoi") as (s, world):
        for _ in range(10):
            src = rng.choice([p for p in PEGS if pegs[p]])
            dst = rng.choice([p for p in PEGS if p != src])
            disk = pegs[src][-1]
            assert s.command(f"move to {src}").status == "success"
            assert s.command("pick up the top disk").text == f"pick up {disk}"
            assert s.command(f"move to {dst}").status == "success"
            top = pegs[dst][-1] if pegs[dst] else None
            result = s.command(rng.choice(["put it on the top disk", "put it on the disk on top", "drop it on the top one"])
                               if top else f"put it on {dst}")
            assert result.text == f"put {disk} on {dst}", (result.text, result.reason)  # never the held disk
            said_top += top is not None
            if top is None or SIZE[disk] < SIZE[top]:
                assert result.status == "success", result.reason
                pegs[src].pop()
                pegs[dst].append(disk)
            else:
                assert result.status == "refused" and "larger disk on a smaller" in result.reason, result.reason
                assert s.command(f"move to {src}").status == "success"
                assert s.command(f"put it on {src}").status == "success"
            assert {d: world.support(d) for d in SIZE} == {d: p for p, ds in pegs.items() for d in ds}
        assert said_top >= 3


@pytest.mark.parametrize("scenario", WORLDS)
def test_a_size_word_alone_is_that_size_of_one(scenario):
    """'pick up the smallest' was "unknown object 'smallest'": the size word with no noun after it."""
    lex = load_scenario(scenario).lexicon()
    for word in SIZE_WORDS:
        for said in (f"pick up the {word}", f"grab the {word} please", f"move to the {word}"):
            verb = said.split(" the ")[0]
            try:
                expected = parse(f"{verb} the {word} one", lex).text
            except Exception as exc:  # refused alike: with the same reason
                with pytest.raises(type(exc)) as err:
                    parse(said, lex)
                assert "unknown object 'smallest'" not in str(err.value)
                continue
            assert parse(said, lex).text == expected, said
    if scenario == "hanoi":
        assert parse("pick up the smallest", lex).obj == "blue disk"
        assert parse("take the largest", lex).obj == "red disk"
