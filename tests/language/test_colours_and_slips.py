"""Colour words, "the red one", a name's word in the singular, and slips of the keyboard (found by replaying
a newcomer's box-sorting script: "grab the green one" was refused as an unknown object, and "pick up the
turqoise box" and "pick up the teal box" were taken for the purple box, the box named last; the robot
would have learned that step as picking up another box).

A colour word is never dropped as a mere adjective: it picks the things of that colour ("the white bin"
is bin A), and a colour nothing of the kind has is refused naming the kind's colours. A word one letter
off a name's word is not dropped either: the instruction is refused with the name it was likely meant for
(PROTOCOL: an unknown word gets an error that names the closest valid ones). Generated over every
coloured name of every shipped world, Hypothesis over the slips."""

from __future__ import annotations

import pytest
from hypothesis import given, settings, strategies as st

from executive.language import COLOUR_WORDS, LanguageError, parse
from executive.scenario import NAMED_COLOURS, load_scenario, scenario_names

WORLDS = {name: load_scenario(name) for name in scenario_names()}


def _verb(scenario, name: str) -> str:
    return "pick up" if name in scenario.object_names else "move to"


def _coloured(world: str):
    """(name, colour word, kind word) for every body whose colour is a named one and whose name has a kind."""
    sc = WORLDS[world]
    out = []
    for body in [*sc.objects, *sc.fixtures]:
        colour = next((c for c, rgba in NAMED_COLOURS.items() if rgba == body.colour), None)
        if colour is None or " " in colour or (body in sc.fixtures and "move to" not in sc.verbs):
            continue
        out.append((body.name, colour, body.name.split(" ")[-1] if " " in body.name else body.name))
    return out


CASES = [(w, *c) for w in WORLDS for c in _coloured(w)]


@pytest.mark.parametrize("world, name, colour, kind", CASES)
def test_a_colour_and_a_kind_mean_the_things_of_that_colour(world, name, colour, kind):
    sc = WORLDS[world]
    lex = sc.lexicon()
    verb = _verb(sc, name)
    same = [n for n, c in lex.colours if colour in c.split() and (n == kind or n.endswith(" " + kind)
                                                                or n.startswith(kind + " "))]
    if verb == "pick up":
        same = [n for n in same if n in sc.object_names]
    try:
        got = parse(f"{verb} the {colour} {kind}", lex).text
    except LanguageError as err:  # several of that colour: the refusal lists exactly them
        assert len(same) > 1, str(err)
        assert name in err.suggestions and set(err.suggestions) <= set(same), str(err)
        return
    assert got.endswith(name) and len(same) == 1, got


@pytest.mark.parametrize("world", sorted(WORLDS))
def test_the_colour_one_means_the_only_thing_of_that_colour(world):
    sc = WORLDS[world]
    lex = sc.lexicon()
    by_colour: dict[str, list[str]] = {}
    for n, c in lex.colours:
        if n in sc.object_names:
            by_colour.setdefault(c, []).append(n)
    checked = 0
    for colour, names in by_colour.items():
        if len(names) == 1 and " " not in colour:
            assert parse(f"pick up the {colour} one", lex).text == f"pick up {names[0]}"
            checked += 1
    assert world in ("table_setting",) or checked > 0


@pytest.mark.parametrize("world", sorted(WORLDS))
def test_a_colour_nothing_of_the_kind_has_is_refused_never_another_thing(world):
    sc = WORLDS[world]
    lex = sc.lexicon()
    focus = ((), tuple(sc.object_names), tuple(sc.object_names))  # everything named and in reach
    for name in sc.object_names:
        words = name.split(" ")
        kind = " ".join(words[:-1]) if words[-1].isdigit() else words[-1]
        if sum(n.endswith(" " + kind) or n.startswith(kind + " ") for n in sc.object_names) < 2:
            continue  # a one-of-a-kind name ("rice") is no kind
        own = {w for n, c in lex.colours if n.endswith(" " + kind) or n.startswith(kind + " ") for w in c.split()}
        own |= {w for n in sc.object_names for w in n.split(" ")}  # "white wine": a name, whatever its colour
        for colour in sorted(COLOUR_WORDS - own - {"cyan"}):
            with pytest.raises(LanguageError) as err:
                parse(f"pick up the {colour} {kind}", lex, it_object=name, focus=focus)
            assert f"there is no {colour} {kind}" in str(err.value)


def test_box_sorting_colours_of_the_bins_and_their_order():
    lex = WORLDS["box_sorting"].lexicon()
    assert parse("put the red box into the white bin", lex).text == "put red box in bin A"
    assert parse("put the red box into the gray bin", lex).text == "put red box in bin B"
    assert parse("put the red box in the first bin", lex).text == "put red box in bin A"
    assert parse("put the red box in bin 2", lex).text == "put red box in bin B"
    assert parse("grab the green one", lex).text == "pick up green box"
    assert parse("pick up the biggest one", WORLDS["hanoi"].lexicon()).text == "pick up red disk"


def test_a_names_word_said_in_the_singular():
    lex = WORLDS["risotto"].lexicon()
    assert parse("chop the mushroom", lex).text == "chop mushrooms"
    assert parse("dice the shallot", lex).text == "chop shallots"
    assert parse("put the mushroom cup on the table", lex).text == "put mushrooms on table"


def _slips(word: str):
    """What a hurried hand makes of a word: a letter left out, doubled, or two swapped."""
    out = set()
    for i in range(len(word)):
        out.add(word[:i] + word[i + 1:])
        out.add(word[:i] + word[i] + word[i:])
        if i + 1 < len(word):
            out.add(word[:i] + word[i + 1] + word[i] + word[i + 2:])
    return sorted(s for s in out if s != word)


SLIPPED = [(w, n) for w in WORLDS for n in WORLDS[w].object_names if " " in n and len(n.split(" ")[0]) >= 4]


@settings(max_examples=150, deadline=None)
@given(case=st.sampled_from(SLIPPED), data=st.data())
def test_a_slip_in_a_names_first_word_is_never_taken_for_another_thing(case, data):
    world, name = case
    sc = WORLDS[world]
    lex = sc.lexicon()
    first, rest = name.split(" ", 1)
    slip = data.draw(st.sampled_from(_slips(first)))
    if slip in lex._name_words:
        return  # the slip is another name's word ("bin"): a different instruction, not a slip
    others = tuple(n for n in sc.object_names if n != name)
    try:
        got = parse(f"pick up the {slip} {rest}", lex, it_object=others[0], focus=((), others, others))
    except LanguageError as err:
        return  # refused (naming the closest, as any unknown word)
    assert got.obj == name, f"'{slip} {rest}' was taken for {got.obj}"


def test_a_names_own_word_before_one_wins_over_size_and_colour():
    """'go to the middle one' in Hanoi is the middle peg, not the middle-sized disk; 'the white one' in the
    risotto is the white wine, not one of the white jars (found replaying a Hanoi script after 'the biggest
    one' learned to mean the biggest object)."""
    hanoi = WORLDS["hanoi"].lexicon()
    assert parse("go to the middle one", hanoi).text == "move to middle peg"
    assert parse("pick up the biggest one", hanoi).text == "pick up red disk"
    assert parse("pick up the white one", WORLDS["risotto"].lexicon()).text == "pick up white wine"


@pytest.mark.parametrize("held", ["blue disk", "green disk", "red disk"])
def test_the_smallest_or_biggest_to_pick_up_is_not_the_one_in_hand(held):
    hanoi = WORLDS["hanoi"].lexicon()
    sizes = sorted((v, n) for n, v in hanoi.sizes)
    rest = [n for _, n in sizes if n != held]
    for word, meant in (("smallest", rest[0]), ("biggest", rest[-1]), ("small", rest[0]), ("largest", rest[-1])):
        for said in (f"pick up the {word} disk", f"pick up the {word} one"):
            assert parse(said, hanoi, holding=(held,)).obj == meant, said
