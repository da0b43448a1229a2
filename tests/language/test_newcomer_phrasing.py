"""How a newcomer who never saw our scripts writes instructions in the kitchen worlds (found by typing
held-out sequences of our own into a real teaching session): numbers as words or glued to the name
("placemat one", "plate1", "placemat #2", "the fourth cup"), plurals ("the plates"), the first words of a
name ("the parmesan"), everyday words for a kind ("the fork": a silverware roll), containers around a name
("the oil bottle", "the jar of rice"), amounts in words ("two cups", "half a cup", "a minute"), "add X to
Y", a pour with no amount (all of it), decimals ("0.5 cup" is "1/2 cup"), "on the left of", and "next to"
(refused saying which relations exist). Generated over every name of every shipped world and Hypothesis
over the phrasings."""

from __future__ import annotations

import re

import pytest
from hypothesis import given, settings, strategies as st

from executive.language import (KIND_SYNONYMS, NUMBER_WORDS, ORDINALS, RELATION_SYNONYMS, SIDELESS, LanguageError,
                                parse)
from executive.scenario import load_scenario, scenario_names

WORLDS = {name: load_scenario(name) for name in scenario_names()}
KITCHENS = ("risotto", "table_setting")
NUMBERED = sorted((w, n) for w, sc in WORLDS.items() for n in sc.lexicon().names if re.fullmatch(r".+ \d+", n))
WORDS = {i: w for w, i in NUMBER_WORDS.items()}
ORDINAL_WORDS = {i: w for w, i in ORDINALS.items()}


def _verb_for(scenario, name: str) -> str:
    return "move to" if "move to" in scenario.verbs else "pick up"


@pytest.mark.parametrize("world, name", NUMBERED)
def test_a_names_number_in_words_glued_or_marked_means_that_name(world, name):
    scenario = WORLDS[world]
    lex = scenario.lexicon()
    kind, number = name.rsplit(" ", 1)
    verb = "move to" if "move to" in scenario.verbs else "pick up"
    if verb == "pick up" and name not in lex.objects:
        pytest.skip("a fixture in a world without move to")
    spoken = [f"{kind} {WORDS[int(number)]}", f"{kind}{number}", f"{kind} #{number}", f"{kind} number {number}",
              f"{kind} no. {number}", f"the {ORDINAL_WORDS[int(number)]} {kind}", f"The {kind.title()} {number}."]
    for said in spoken:
        assert parse(f"{verb} {said}", lex).text == f"{verb} {name}", said


@pytest.mark.parametrize("world", sorted(WORLDS))
def test_the_first_words_of_exactly_one_name_mean_that_name(world):
    lex = WORLDS[world].lexicon()
    lowered = {n.lower() for n in lex.names}
    heads: dict[str, set[str]] = {}
    for name in lex.names:
        words = name.split()
        for i in range(1, len(words)):
            heads.setdefault(" ".join(words[:i]).lower(), set()).add(name)
    checked = 0
    for head, owners in sorted(heads.items()):
        tails = [n for n in lex.names if n.lower().endswith(" " + head)]
        if head in lowered or len(owners) != 1 or tails:
            continue
        assert lex.canonical(head, "place") == next(iter(owners))
        checked += 1
    if world in KITCHENS:
        assert checked > 0


@pytest.mark.parametrize("world", KITCHENS)
def test_a_plural_or_an_everyday_word_for_a_kind_is_the_one_of_it_held(world):
    lex = WORLDS[world].lexicon()
    kinds = {n.rsplit(" ", 1)[0] for n in lex.objects if re.fullmatch(r".+ \d+", n)}
    for kind in sorted(kinds):
        held = f"{kind} 2"
        assert parse(f"put the {kind}s down", lex, holding=(held,), focus=((held,),)).text == f"put {held} down"
        for word, meant in KIND_SYNONYMS.items():
            if meant == kind and word not in {n.lower() for n in lex.names}:
                assert parse(f"put the {word} down", lex, holding=(held,), focus=((held,),)).text == f"put {held} down"
    for word, meant in KIND_SYNONYMS.items():  # a world's own name wins: the risotto's knife is the knife
        if word in lex.names:
            assert parse(f"pick up the {word}", lex).text == f"pick up {word}"


def test_an_everyday_kind_word_several_things_could_be_is_refused_naming_both_words():
    lex = WORLDS["table_setting"].lexicon()
    with pytest.raises(LanguageError, match=r"'fork' \(a silverware roll here\) could be silverware roll 1"):
        parse("pick up the fork", lex)


def test_a_cup_is_any_cup_in_reach_and_the_cup_of_two_is_asked_about():
    lex = WORLDS["table_setting"].lexicon()
    reach = (("plate 1",), (), ("cup 3", "cup 4", "bowl 2"))
    assert parse("grab a cup", lex, holding=("plate 1",), focus=reach).text == "pick up cup 3"
    assert parse("take another plate", lex, holding=("plate 1",), focus=((("plate 1",)), (), ("plate 2",))).text \
        == "pick up plate 2"
    with pytest.raises(LanguageError, match="could be cup 1"):
        parse("grab the cup", lex, holding=("plate 1",), focus=reach)


@st.composite
def kitchen_pour(draw):
    lex = WORLDS[draw(st.sampled_from(KITCHENS))].lexicon()
    src = draw(st.sampled_from(sorted(lex.objects)))
    dst = draw(st.sampled_from(sorted(lex.names - {src})))
    n = draw(st.integers(1, 12))
    unit, spoken_units = draw(st.sampled_from([("tbsp", ("tablespoons", "tbsp", "tbs")), ("cup", ("cups",))]))
    return lex, src, dst, n, unit, draw(st.sampled_from(spoken_units))


@settings(max_examples=150, deadline=None)
@given(kitchen_pour(), st.booleans())
def test_amounts_in_words_and_add_x_to_y_are_pours(case, capital):
    lex, src, dst, n, unit, spoken = case
    want = f"pour {src} into {dst} {n} {unit}"
    for said in (f"pour {WORDS[n]} {spoken} of the {src} into the {dst}", f"add {WORDS[n]} {spoken} of {src} to the {dst}",
                 f"please pour {n} {spoken} of {src} in the {dst}.", f"Add {n} {spoken} of the {src} into {dst}!"):
        assert parse(said.upper() if capital else said, lex).text == want, said
    assert parse(f"pour the {src} into the {dst}", lex).text == f"pour {src} into {dst} all"
    assert parse(f"add the {src} to the {dst}", lex).text == f"pour {src} into {dst} all"
    assert parse(f"pour half a cup of {src} into {dst}", lex).text == f"pour {src} into {dst} 1/2 cup"
    assert parse(f"pour a quarter cup of {src} into {dst}", lex).text == f"pour {src} into {dst} 1/4 cup"
    assert parse(f"pour {src} into {dst} 0.5 cup", lex).text == f"pour {src} into {dst} 1/2 cup"
    assert parse(f"pour a tablespoon of {src} into {dst}", lex).text == f"pour {src} into {dst} 1 tbsp"
    assert parse(f"pour everything into the {dst}", lex, holding=(src,)).text == f"pour {src} into {dst} all"


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 12), st.sampled_from(["minutes", "minute", "mins", "seconds", "secs"]))
def test_durations_in_words(n, unit):
    lex = WORLDS["risotto"].lexicon()
    canonical = "min" if unit.startswith("min") else "s"
    assert parse(f"Wait {WORDS[n]} {unit}.", lex).text == f"wait {n} {canonical}"
    assert parse(f"wait for {n} more {unit}", lex).text == f"wait {n} {canonical}"
    assert parse("wait a minute", lex).text == "wait 1 min"


@pytest.mark.parametrize("world", KITCHENS)
def test_a_container_said_around_a_name_is_the_name(world):
    lex = WORLDS[world].lexicon()
    checked = 0
    for name in sorted(lex.objects):
        if name.split()[-1] in ("cup", "bowl") or re.search(r"\d", name):
            continue
        for said in (f"the {name} bottle", f"the jar of {name}", f"the {name} container", f"a bottle of {name}"):
            assert parse(f"pick up {said}", lex).text == f"pick up {name}", said
            checked += 1
    if "refrigerator" in lex.names:
        assert parse("open the fridge door", lex).text == "open refrigerator"
        assert parse("close the door", lex).text == "close refrigerator"
    assert checked or world == "table_setting"


@pytest.mark.parametrize("spoken, rel", sorted((s, r) for s, r in RELATION_SYNONYMS.items() if " " in s))
def test_every_relation_phrase_is_its_relation(spoken, rel):
    lex = WORLDS["table_setting"].lexicon()
    assert parse(f"put the cup 1 {spoken} the plate 2", lex).text == f"put cup 1 {rel} plate 2"
    assert parse(f"set cup 1 {spoken} plate 2", lex).text == f"put cup 1 {rel} plate 2"


@pytest.mark.parametrize("word", SIDELESS)
def test_a_relation_that_names_no_side_is_refused_saying_which_would_do(word):
    lex = WORLDS["table_setting"].lexicon()
    with pytest.raises(LanguageError) as err:
        parse(f"put cup 1 {word} plate 2", lex)
    assert f"'{word}'" in str(err.value) and "left of" in str(err.value) and "right of" in str(err.value)


@pytest.mark.parametrize("said, meant", [
    ("go to the pot", "move to sauce pan"), ("stir the pot", "stir sauce pan"), ("light the stove", "turn on stove"),
    ("turn on the burner", "turn on stove"), ("chop up the mushrooms", "chop mushrooms"),
    ("go over to the chicken stock", "move to chicken broth"), ("pick up the parmesan", "pick up parmesan cheese"),
])
def test_risotto_everyday_words(said, meant):
    assert parse(said, WORLDS["risotto"].lexicon()).text == meant


@pytest.mark.parametrize("world", sorted(w for w, sc in WORLDS.items() if sc.rooms))
def test_a_room_is_refused_naming_what_is_in_it(world):
    scenario = WORLDS[world]
    lex = scenario.lexicon()
    for room in scenario.rooms:
        inside = [f.name for f in scenario.fixtures if f.room == room.name and f.kind != "wall"]
        for said in (f"go to the {room.name}", f"Walk to the {room.name.title()}."):
            with pytest.raises(LanguageError) as err:
                parse(said, lex)
            assert f"'{room.name}' is a room" in str(err.value.args[0]).lower()
            assert all(f in str(err.value) for f in inside) and "wall" not in str(err.value)


@pytest.mark.parametrize("world", KITCHENS)
def test_a_word_no_name_has_before_a_name_is_that_name(world):
    lex = WORLDS[world].lexicon()
    for name in sorted(lex.objects):
        assert parse(f"pick up the shiny {name}", lex).text == f"pick up {name}"
        assert parse(f"grab the wooden {name}.", lex).text == f"pick up {name}"


def test_an_everyday_kind_word_with_a_number_is_that_numbered_thing():
    lex = WORLDS["table_setting"].lexicon()
    for name in sorted(lex.names):
        kind, _, number = name.rpartition(" ")
        if not number.isdigit():
            continue
        for word in [w for w, k in KIND_SYNONYMS.items() if k == kind and w not in {n.lower() for n in lex.names}]:
            verb = "pick up" if name in lex.objects else "move to"
            assert parse(f"{verb} {word} {number}", lex).text == f"{verb} {name}", word
            assert parse(f"{verb} the {word} number {WORDS[int(number)]}", lex).text == f"{verb} {name}", word


@pytest.mark.parametrize("tail", ["with the knife", "using a knife", "into small pieces", "in thin slices", "up", "finely"])
def test_chop_and_stir_take_the_tool_or_manner_said_after_the_object(tail):
    lex = WORLDS["risotto"].lexicon()
    for food in ("mushrooms", "shallots", "chives"):
        assert parse(f"chop the {food} {tail}", lex).text == f"chop {food}"
        assert parse(f"cut the {food} {tail}.", lex).text == f"chop {food}"
    assert parse("stir the pot with the spoon", lex).text == "stir sauce pan"
    assert parse("stir the sauce pan well", lex).text == "stir sauce pan"


def test_mixed_numbers_and_the_middle_of_a_placemat():
    assert parse("pour 1 1/2 cups of broth into the pan", WORLDS["risotto"].lexicon()).text == \
        "pour chicken broth into sauce pan 1.5 cup"
    assert parse("put plate 1 in the middle of placemat one", WORLDS["table_setting"].lexicon()).text == \
        "put plate 1 on placemat 1"


def test_a_mistyped_numbered_name_is_refused_suggesting_it_not_read_as_a_bare_number():
    with pytest.raises(LanguageError) as err:
        parse("pick up plat 1", WORLDS["table_setting"].lexicon())
    assert err.value.suggestions[0] == "plate 1"


def test_pour_everything_is_what_the_robot_holds_even_after_naming_the_target():
    lex = WORLDS["risotto"].lexicon()
    assert parse("pour everything into the bowl", lex, it_object="bowl", holding=("sauce pan",)).text == \
        "pour sauce pan into bowl all"


def test_two_things_in_one_pick_up_are_refused_saying_how_to_send_them():
    lex = WORLDS["table_setting"].lexicon()
    for verb in ("get", "pick up", "grab"):
        with pytest.raises(LanguageError) as err:
            parse(f"{verb} a cup and a fork", lex)
        assert f"send '{verb} a cup', then '{verb} a fork'" in str(err.value)


def test_another_is_not_the_one_named_last_and_a_kind_out_of_reach_says_to_move_first():
    lex = WORLDS["table_setting"].lexicon()
    reach = ((), ("bowl 4",), ("bowl 4", "bowl 5"))
    assert parse("pick up another bowl", lex, it="bowl 4", it_object="bowl 4", focus=reach).text == "pick up bowl 5"
    with pytest.raises(LanguageError, match="within its reach here; move to one first, e.g. 'move to plate 1'"):
        parse("pick up another plate", lex, it="plate 4", it_object="plate 4", focus=((), ("plate 4",), ()))
    with pytest.raises(LanguageError, match="could be plate 1"):  # where to go is still asked, not 'move first'
        parse("move to the plate", lex, focus=((), (), ()))


@settings(max_examples=60, deadline=None)
@given(kitchen_pour(), st.sampled_from(["the", "", "a"]))
def test_a_pour_that_names_only_the_amount_pours_what_the_robot_holds(case, article):
    lex, src, dst, n, unit, spoken = case
    named_last = dst if dst in lex.objects else None  # "go to the pan" named the pan; the held thing still pours
    assert parse(f"pour {WORDS[n]} {spoken} into {article} {dst}", lex, it=dst, it_object=named_last,
                 holding=(src,)).text == f"pour {src} into {dst} {n} {unit}"
    assert parse(f"pour it into the {dst} {n} {unit}", lex, it=dst, it_object=named_last, holding=(src,)).text \
        == f"pour {src} into {dst} {n} {unit}"


def test_stir_for_a_while_and_put_back_without_where_are_refused_saying_what_to_send():
    lex = WORLDS["risotto"].lexicon()
    with pytest.raises(LanguageError, match=r"send 'stir it', then 'wait 2 minutes'"):
        parse("stir it for 2 minutes", lex, it="sauce pan")
    with pytest.raises(LanguageError, match=r"'put \.\.\. back' needs where: put wine on Y"):
        parse("put the wine back", lex)
    assert parse("stir the risotto", lex).text == "stir sauce pan"
