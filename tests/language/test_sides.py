"""'The left bin' (found replaying a newcomer's box-sorting script): the side word was dropped as an unknown
adjective and "bin" settled by the focus (the bin named last), so "put the red box in the left bin" could
put it in bin B. Now a side word picks the kind's fixture furthest to that side as the robot sees it from
home (bin A is on its left), "the bin on the right" reads the same, and a side that does not single one
out is refused. Swept over every kind of fixture in every shipped world."""

from __future__ import annotations

import math

import pytest

from executive.language import LanguageError, parse
from executive.scenario import load_scenario, scenario_names

WORLDS = {name: load_scenario(name) for name in scenario_names()}


def _lateral(sc, f):
    x, y, yaw = sc.robot.home
    return -math.sin(yaw) * (f.position[0] - x) + math.cos(yaw) * (f.position[1] - y)


def _kinds(sc):
    lex = sc.lexicon()
    words = {w for f in sc.fixtures for w in f.name.split(" ")}
    return {w: [f for f in sc.fixtures if f.name in lex.kind_of(w)] for w in words
            if len(lex.kind_of(w)) >= 2 and w not in {n.lower() for n in lex.names}
            and all(n in sc.fixture_names for n in lex.kind_of(w))}


CASES = [(w, k) for w in sorted(WORLDS) for k in sorted(_kinds(WORLDS[w]))]


@pytest.mark.parametrize("world, kind", CASES)
def test_a_side_word_picks_the_fixture_on_that_side_or_is_refused(world, kind):
    sc = WORLDS[world]
    lex = sc.lexicon()
    fixtures = _kinds(sc)[kind]
    names = {f.name.lower() for f in sc.fixtures}
    obj = sc.object_names[0]
    for side, pick in (("left", max), ("right", min)):
        if f"{side} {kind}" in names:
            continue  # a name of its own ("left peg")
        best = pick(fixtures, key=lambda f: _lateral(sc, f))
        tie = [f for f in fixtures if abs(_lateral(sc, f) - _lateral(sc, best)) < 0.05]
        for said in (f"the {side} {kind}", f"the {kind} on the {side}", f"the {side}-hand {kind}"):
            text = f"put {obj} on {said}"
            focus = ((), tuple(f.name for f in fixtures[::-1]), ())
            try:
                got = parse(text, lex, it=fixtures[-1].name, it_fixture=fixtures[-1].name, focus=focus).ref
            except LanguageError:
                assert len(tie) > 1, text  # refused only when that side has no single one
                continue
            assert len(tie) == 1 and got == best.name, (text, got)


def test_box_sorting_the_left_bin_is_bin_a_whatever_was_named_last():
    lex = WORLDS["box_sorting"].lexicon()
    for last in ("bin A", "bin B"):
        kw = dict(it=last, it_fixture=last, focus=((), (last,), ()))
        assert parse("put the red box in the left bin", lex, **kw).ref == "bin A"
        assert parse("put the red box in the bin on the right", lex, **kw).ref == "bin B"
        assert parse("put the red box into the right-hand bin", lex, **kw).ref == "bin B"
