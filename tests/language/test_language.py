"""The instruction language: exact round trips and errors that name the closest valid words."""

import pytest

from executive.language import LanguageError, parse, parse_amount
from executive.scenario import load_scenario

HANOI = load_scenario("hanoi").lexicon()
BOXES = load_scenario("box_sorting").lexicon()

CANONICAL = [
    "move to red disk", "pick up red disk", "put red disk on right peg", "done",
    "pick up blue disk with left gripper",
]


@pytest.mark.parametrize("text", CANONICAL)
def test_round_trip_exact(text):
    assert parse(text, HANOI).text == text


def test_round_trip_box_sorting_keeps_scenario_spelling():
    assert parse("put yellow box in bin B", BOXES).text == "put yellow box in bin B"
    assert parse("PUT Yellow Box IN Bin b", BOXES).text == "put yellow box in bin B"


def test_generic_forms_round_trip_without_lexicon():
    for text in ["put bowl 2 left of plate 2", "pour olive oil into sauce pan 2 tbsp", "pour chicken broth into sauce pan 1/2 cup",
                 "wait 5 min", "turn on stove", "open refrigerator", "put cup down", "stir sauce pan", "chop mushrooms",
                 "pour rice into sauce pan all", "wait 30 s"]:
        assert parse(text).text == text


def test_synonyms_print_canonical():
    assert parse("go to left peg", HANOI).text == "move to left peg"
    assert parse("grab blue disk", HANOI).text == "pick up blue disk"


def test_unknown_object_lists_valid_and_closest():
    with pytest.raises(LanguageError) as err:
        parse("move to unicorn", HANOI)
    msg = str(err.value)
    assert "unicorn" in msg and "red disk" in msg and "right peg" in msg
    with pytest.raises(LanguageError) as err:
        parse("pick up blu disk", HANOI)
    assert err.value.suggestions[0] == "blue disk"


def test_unknown_verb_names_closest():
    with pytest.raises(LanguageError) as err:
        parse("pik up red disk", HANOI)
    assert "pick up" in err.value.suggestions


def test_verb_not_in_world_is_refused():
    with pytest.raises(LanguageError) as err:
        parse("move to red box", BOXES)
    assert "not used in this world" in str(err.value)


def test_fixture_cannot_be_picked_up():
    with pytest.raises(LanguageError) as err:
        parse("pick up left peg", HANOI)
    assert "fixture" in str(err.value) and "blue disk" in str(err.value)


def test_bad_amount_lists_valid_amounts():
    with pytest.raises(LanguageError) as err:
        parse_amount("2 gallons")
    assert "tbsp" in str(err.value) and "1/2 cup" in str(err.value)


def test_empty_and_trailing_words():
    with pytest.raises(LanguageError):
        parse("   ", HANOI)
    with pytest.raises(LanguageError):
        parse("done now", HANOI)


def test_subtask_call_arguments_are_names_or_amounts():
    from executive.language import parse_option
    lex = load_scenario("hanoi").lexicon()
    assert parse_option("fetch_put(Blue Disk, right peg)", lex).text == "fetch_put(blue disk, right peg)"
    assert parse_option("fetch_pour(blue disk, right peg, 1/2 cup)", lex).text == "fetch_pour(blue disk, right peg, 1/2 cup)"
    with pytest.raises(LanguageError) as err:
        parse_option("fetch_put(unicorn, right peg)", lex)
    assert "unicorn" in str(err.value) and "blue disk" in str(err.value)


# ---- natural instructions (issue 15 item 7) ---------------------------------------------------------

import re  # noqa: E402

from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from executive.scenario import scenario_names  # noqa: E402

LEXICONS = {name: load_scenario(name).lexicon() for name in scenario_names()}
AMOUNTS = ("2 tbsp", "1/2 cup", "all", "1 cup")
DURATIONS = ("5 min", "30 s")


def canonical_instructions(lex):
    """Every canonical form a scenario's lexicon allows (one per verb × name slot)."""
    names, objects = sorted(lex.names), sorted(lex.objects)
    out = []
    for verb in lex.verbs:
        if verb == "move to":
            out += [f"move to {n}" for n in names]
        elif verb == "pick up":
            out += [f"pick up {o}" for o in objects] + [f"pick up {o} with {g}" for o in objects[:2]
                                                         for g in ("left gripper", "right gripper")]
        elif verb == "put":
            out += [f"put {o} {rel} {n}" for o in objects for n in names[:4] if n != o
                    for rel in ("on", "in", "left of", "right of")] + [f"put {o} down" for o in objects]
        elif verb == "pour":
            out += [f"pour {o} into {n} {a}" for o in objects[:4] for n in names[:3] if n != o for a in AMOUNTS]
        elif verb == "wait":
            out += [f"wait {d}" for d in DURATIONS]
        elif verb == "done":
            out.append("done")
        else:
            out += [f"{verb} {n}" for n in names]
    return out


CANONICAL_BY_WORLD = [(world, text) for world, lex in LEXICONS.items() for text in canonical_instructions(lex)]


def test_every_canonical_form_of_every_world_round_trips():
    assert len(CANONICAL_BY_WORLD) > 500
    for world, text in CANONICAL_BY_WORLD:
        assert parse(text, LEXICONS[world]).text == text, (world, text)


def _with_articles(text, lex, draw):
    """Put an article before some name slots (the longest names first, so 'plate 1' is one slot)."""
    for name in sorted(lex.names, key=len, reverse=True):
        pattern = re.compile(rf"(?<![\w ]{{0}})\b{re.escape(name)}\b(?![\w])")
        if pattern.search(text) and draw(st.booleans()):
            text = pattern.sub(draw(st.sampled_from(("the ", "a ", "the  ", "an "))) + name, text, count=1)
    return text


def _recase(text, draw):
    mode = draw(st.sampled_from(("lower", "upper", "title", "random")))
    if mode == "random":
        flips = draw(st.lists(st.booleans(), min_size=len(text), max_size=len(text)))
        return "".join(c.upper() if f else c for c, f in zip(text, flips))
    return {"lower": text.lower(), "upper": text.upper(), "title": text.title()}[mode]


@st.composite
def variant(draw):
    world, text = draw(st.sampled_from(CANONICAL_BY_WORLD))
    lex = LEXICONS[world]
    out = _with_articles(text, lex, draw) if text != "done" else text
    out = out.replace(" ", draw(st.sampled_from((" ", "  ", " \t "))))
    out = draw(st.sampled_from(("", "  ", "\n"))) + out + draw(st.sampled_from(("", ".", "!", " .", "?", "...", " ! ")))
    return world, text, _recase(out, draw)


@settings(max_examples=600, deadline=None)
@given(variant())
def test_articles_punctuation_case_and_spaces_parse_to_the_same_instruction(case):
    world, canonical, typed = case
    assert parse(typed, LEXICONS[world]) == parse(canonical, LEXICONS[world]), typed


SYNONYMS = [  # (typed as the seed's instructors or a newcomer would, canonical)
    ("grab the blue disk", "pick up blue disk"), ("take blue disk", "pick up blue disk"),
    ("get the red disk", "pick up red disk"), ("pick the green disk up", "pick up green disk"),
    ("pick up the blue disk with the left hand", "pick up blue disk with left gripper"),
    ("go to the left peg", "move to left peg"), ("drive to middle peg", "move to middle peg"),
    ("walk to the table", "move to table"),
    ("place the blue disk onto the right peg", "put blue disk on right peg"),
    ("set blue disk on top of middle peg", "put blue disk on middle peg"),
    ("put down the blue disk on the table", "put blue disk on table"),  # Figure 5.3's wording
    ("put blue disk down in left peg", "put blue disk in left peg"),  # "put newspaper down in trash"
    ("put down the blue disk", "put blue disk down"), ("drop the blue disk", "put blue disk down"),
    ("Put the red disk into the left peg.", "put red disk in left peg"),
    ("Done!", "done"), ("finished", "done"), ("please move to the left peg.", "move to left peg"),
]
KITCHEN = [
    ("pour olive oil into sauce pan 2tbs", "pour olive oil into sauce pan 2 tbsp"),  # Figure 6.12's amount
    ("pour 2 tablespoons of olive oil into the sauce pan", "pour olive oil into sauce pan 2 tbsp"),
    ("pour the chicken broth in the sauce pan 1/2 cups", "pour chicken broth into sauce pan 1/2 cup"),
    ("turn the stove on", "turn on stove"), ("switch off the stove", "turn off stove"),
    ("wait 5 minutes", "wait 5 min"), ("wait for 30 seconds.", "wait 30 s"),
    ("take the knife", "pick up knife"), ("cut the mushrooms", "chop mushrooms"), ("mix the sauce pan", "stir sauce pan"),
]


@pytest.mark.parametrize("typed, canonical", SYNONYMS)
def test_synonyms_of_the_seeds_instructors_hanoi(typed, canonical):
    assert parse(typed, HANOI).text == canonical


@pytest.mark.parametrize("typed, canonical", KITCHEN)
def test_synonyms_of_the_seeds_instructors_kitchen(typed, canonical):
    assert parse(typed, LEXICONS["risotto"]).text == canonical


def test_relations_in_table_setting():
    lex = LEXICONS["table_setting"]
    assert parse("put the bowl 2 to the left of plate 2", lex).text == "put bowl 2 left of plate 2"
    assert parse("put cup 1 to the right of the plate 1.", lex).text == "put cup 1 right of plate 1"


def test_scenario_names_beginning_like_articles_are_kept():
    assert parse("put yellow box in bin a", BOXES).text == "put yellow box in bin B".replace("B", "A")


def test_subtask_calls_take_articles_and_punctuation():
    from executive.language import parse_option
    assert parse_option("fetch_put(the blue disk, the right peg).", HANOI).text == "fetch_put(blue disk, right peg)"


@settings(max_examples=300, deadline=None)
@given(st.text(alphabet="abcdefghijklmnopqrstuvwxyz ", min_size=1, max_size=30))
def test_nonsense_is_refused_with_what_is_valid(text):
    words = text.split()
    from executive.language import VERB_SYNONYMS
    starts_like_a_verb = words and any(" ".join(words[:len(v.split())]) == v
                                       for v in (*HANOI.verbs, *VERB_SYNONYMS))
    if starts_like_a_verb:
        try:  # a verb followed by random words: either a real instruction of this world or refused
            result = parse(text, HANOI)
        except LanguageError:
            return
        assert parse(result.text, HANOI) == result
        return
    with pytest.raises(LanguageError) as err:
        parse(text, HANOI)
    assert "valid" in str(err.value).lower() or "instruction" in str(err.value).lower()


@pytest.mark.parametrize("typed, suggestion", [("pick up the blu disk", "blue disk"), ("move to the rigth peg.", "right peg")])
def test_errors_still_name_the_closest_valid_words(typed, suggestion):
    with pytest.raises(LanguageError) as err:
        parse(typed, HANOI)
    assert suggestion in err.value.suggestions, str(err.value)
