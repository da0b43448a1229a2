"""'it' stands for what the instructor named last (a newcomer's "pick it up", "put it back on the shelf",
"turn it on"), and `put X back on Y` is `put X on Y`. Generated over every world's names; a session
records the named instruction, so a demonstration taught with pronouns equals one taught with names."""

from __future__ import annotations

import contextlib

import pytest
from hypothesis import given, settings, strategies as st

from executive.hw.world import World
from executive.language import LanguageError, parse
from executive.scenario import load_scenario, scenario_names
from executive.session.teaching import TeachingSession

WORLDS = {name: load_scenario(name) for name in scenario_names()}


@contextlib.contextmanager
def taught(scenario: str, spoken: list[str]):
    """A teaching session on a fresh world that has taken `spoken`, every one succeeding: (session, results)."""
    with World(load_scenario(scenario)) as world:
        session = TeachingSession(world, None, task=scenario, instructor="t", scenario=scenario)
        session.start()
        results = [session.command(t) for t in spoken]
        assert [r.status for r in results] == ["success"] * len(spoken), [(r.text, r.reason) for r in results]
        yield session, results


@st.composite
def world_names(draw):
    scenario = WORLDS[draw(st.sampled_from(sorted(WORLDS)))]
    obj = draw(st.sampled_from(scenario.object_names))
    fixture = draw(st.sampled_from(scenario.fixture_names))
    return scenario, obj, fixture


@settings(max_examples=200, deadline=None)
@given(world_names(), st.sampled_from(["it", "It", "them", "this one"]))
def test_a_pronoun_is_the_name_named_last(names, pronoun):
    scenario, obj, fixture = names
    lex = scenario.lexicon()
    ctx = {"it": fixture, "it_object": obj, "it_fixture": fixture}
    assert parse(f"pick {pronoun} up", lex, **ctx) == parse(f"pick up {obj}", lex)
    if "move to" in scenario.verbs:
        assert parse(f"move to {pronoun}", lex, **ctx) == parse(f"move to {fixture}", lex)
    if "put" in scenario.verbs:
        assert parse(f"put {pronoun} on {fixture}", lex, **ctx) == parse(f"put {obj} on {fixture}", lex)
        assert parse(f"put {pronoun} back on {fixture}", lex, **ctx) == parse(f"put {obj} on {fixture}", lex)
        assert parse(f"put the {obj} back on the {fixture}.", lex) == parse(f"put {obj} on {fixture}", lex)
        assert parse(f"put back {obj} in {fixture}", lex) == parse(f"put {obj} in {fixture}", lex)
    if "turn on" in scenario.verbs:  # the fixture named last, even right after naming an object
        assert parse(f"turn {pronoun} on", lex, it=obj, it_object=obj, it_fixture=fixture) == \
            parse(f"turn on {fixture}", lex)


@pytest.mark.parametrize("text", ["pick it up", "move to it", "put it on the table", "turn it on"])
def test_a_pronoun_before_anything_was_named_asks_for_the_name(text):
    with pytest.raises(LanguageError, match="say which"):
        parse(text, WORLDS["risotto"].lexicon())


def test_with_nothing_named_a_pronoun_for_an_object_is_the_one_object_held():
    lex = WORLDS["risotto"].lexicon()
    assert parse("put it on the stove", lex, holding=("sauce pan",)).text == "put sauce pan on stove"
    with pytest.raises(LanguageError, match="say which"):
        parse("put it on the stove", lex, holding=("sauce pan", "knife"))


def test_a_demonstration_taught_with_pronouns_records_the_names():
    named = ["move to blue disk", "pick up blue disk", "move to right peg", "put blue disk on right peg"]
    spoken = ["Go to the blue disk.", "pick it up", "move to the right peg", "put it on it"]
    records = []
    for script in (named, spoken):
        with taught("hanoi", script) as (_session, results):
            records.append([r.text for r in results])
    assert records[0] == records[1] == named


@settings(max_examples=200, deadline=None)
@given(world_names(), st.data())
def test_a_word_for_several_things_means_the_one_in_focus(names, data):
    """"pick up the plate" with six plates: the plate the robot holds, else the one named last, else the
    one in reach — only when exactly one of them is there; two in the same tier stay ambiguous."""
    scenario, obj, _fixture = names
    lex = scenario.lexicon()
    words = obj.split(" ")
    kinds = {w for w in (words[0], words[-1]) if len(lex.kind_of(w, movable=True)) > 1}
    if not kinds:
        return
    word = data.draw(st.sampled_from(sorted(kinds)))
    same = lex.kind_of(word, movable=True)
    other = data.draw(st.sampled_from([n for n in same if n != obj]))
    verb = "pick up" if "pick up" in scenario.verbs else None
    if verb is None:
        return
    for focus in [((obj,), ()), ((), (obj,)), ((), (), (obj,)), ((), (obj, "nothing"), (other,))]:
        assert parse(f"{verb} the {word}", lex, focus=focus).obj == obj, focus
    with pytest.raises(LanguageError):
        parse(f"{verb} the {word}", lex, focus=((obj, other),))
    with pytest.raises(LanguageError):
        parse(f"{verb} the {word}", lex)


@pytest.mark.parametrize("text", ["go back to the left peg", "return to left peg", "come back to the left peg"])
def test_going_back_is_moving(text):
    assert parse(text, WORLDS["hanoi"].lexicon()).text == "move to left peg"


def test_a_table_setting_taught_with_the_words_people_use():
    """A newcomer's sequence: six plates, and nobody says 'plate 1' twice."""
    spoken = ["go to plate 1", "pick up the plate", "walk to placemat 2", "place the plate on the placemat",
              "go back to bowl 1", "pick it up", "move to placemat 2", "put the bowl on the plate"]
    with taught("table_setting", spoken) as (_session, results):
        assert [r.text for r in results] == [
            "move to plate 1", "pick up plate 1", "move to placemat 2", "put plate 1 on placemat 2",
            "move to bowl 1", "pick up bowl 1", "move to placemat 2", "put bowl 1 on plate 1"]


@settings(max_examples=200, deadline=None)
@given(world_names(), st.sampled_from(sorted(("small", "smallest", "little", "big", "largest", "middle", "medium"))))
def test_size_words_pick_the_extreme_or_middle_of_a_kind(names, adjective):
    """"pick up the small disk" (three disks of three sizes): the smallest; ties say nothing. A word of one
    name ("the small blue" = the blue disk) is that name when the size word agrees or cannot be checked
    (tests/language/test_size_with_a_name.py), and refused when it contradicts ("the big blue")."""
    scenario, obj, _fixture = names
    if "pick up" not in scenario.verbs:
        return
    lex = scenario.lexicon()
    sizes = {o.name: o.size[0] * o.size[1] * o.size[2] for o in scenario.objects}
    for word in {obj.split(" ")[0], obj.split(" ")[-1]}:
        kind = sorted(lex.kind_of(word, movable=True), key=lambda n: sizes[n])
        distinct = len(kind) >= 2 and len({sizes[n] for n in kind}) == len(kind)
        order = {"small": 0, "smallest": 0, "little": 0, "big": -1, "largest": -1, "middle": 1, "medium": 1}[adjective]
        if distinct and (order != 1 or len(kind) == 3):
            assert parse(f"pick up the {adjective} {word}", lex).obj == kind[order]
        elif (len(kind) == 1 or word == obj) and f"{adjective} {word}" not in {n.lower() for n in lex.names}:
            only = kind[0] if len(kind) == 1 else obj  # a word of one name, or a one-word name itself
            if lex.by_size(f"{adjective} {only.split()[-1]}") in (None, only):
                assert parse(f"pick up the {adjective} {word}", lex).obj == only
            else:
                with pytest.raises(LanguageError):
                    parse(f"pick up the {adjective} {word}", lex)
        elif f"{adjective} {word}" not in {n.lower() for n in lex.names}:
            with pytest.raises(LanguageError):
                parse(f"pick up the {adjective} {word}", lex)


def test_hanoi_in_a_newcomers_words():
    spoken = ["Please go to the left peg.", "pick up the small disk", "go to the right peg", "place it on the right peg",
              "go back to the left peg", "grab the middle disk", "move to the middle peg", "put it down on the middle peg"]
    with taught("hanoi", spoken) as (s, results):
        assert [r.text for r in results][1::2] == ["pick up blue disk", "put blue disk on right peg",
                                                 "pick up green disk", "put green disk on middle peg"]
        s.command("move to red disk")
        refused = s.command("put it on top of the blue disk")  # nothing held yet: refused, but not with a stack hint
        assert refused.status == "refused"
        s.command("pick up red disk")
        on_disk = s.command("put red disk on top of the blue disk")  # the top of the right peg's stack: that peg
        assert on_disk.text == "put red disk on right peg" and on_disk.status == "refused", on_disk
        assert "'move to right peg'" in on_disk.reason, on_disk.reason
        s.command("move to the blue disk")
        on_disk = s.command("put red disk on top of the blue disk")
        assert on_disk.status == "refused" and "larger disk on a smaller" in on_disk.reason, on_disk.reason


def test_a_word_for_several_things_left_open_says_which_they_are():
    lex = WORLDS["table_setting"].lexicon()
    with pytest.raises(LanguageError, match=r"'plate' could be plate 1, .*plate 6 \(the robot holds plate 1 and plate 2\);"
                                            r" say which object"):
        parse("put the plate on placemat 1", lex, holding=("plate 1", "plate 2"),
              focus=(("plate 1", "plate 2"), (), ()))


@settings(max_examples=100, deadline=None)
@given(world_names(), st.sampled_from([" and ", " and then ", ", then ", " then "]))
def test_two_instructions_in_one_sentence_are_refused_saying_how_to_send_them(names, joint):
    scenario, obj, fixture = names
    lex = scenario.lexicon()
    first = f"pick up the {obj}"
    second = f"put it on the {fixture}" if "put" in scenario.verbs else "done"
    with pytest.raises(LanguageError, match="send one at a time") as err:
        parse(first + joint + second, lex, it_object=obj)
    said = str(err.value).lower()  # the halves are quoted as read (case does not matter to names)
    assert f"'{first.lower()}'" in said and f"'{second.lower()}'" in said
    for half in (first, second):  # and each half, sent alone, is an instruction
        parse(half, lex, it_object=obj)
