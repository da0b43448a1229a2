"""The study scripts said the way a newcomer says them: every instruction of the risotto (Figure 6.10, and
the natural first-timer's script) and of both table-setting styles, reworded with articles, synonyms,
amounts and numbers in words, 'please', capitals and trailing punctuation, must mean exactly the canonical
instruction; and a whole risotto taught so through a real teaching session records the canonical script
and cooks the dish."""

from __future__ import annotations

import random

import pytest
from hypothesis import given, settings, strategies as st

from executive.hw.world import World
from executive.language import parse
from executive.scenario import load_scenario
from executive.session.teaching import TeachingSession
from executive.vocabulary import Instruction
from studies import risotto, table_setting
from studies.natural import natural_risotto

WORDS = dict(enumerate("zero one two three four five six seven eight nine ten eleven twelve".split()))
SCRIPTS = {
    "risotto": sorted(set(risotto.figure_6_10()) | set(natural_risotto())),
    "table_setting": sorted(set(table_setting.all_of_a_kind_first()) | set(table_setting.place_by_place())),
}
LEXICONS = {w: load_scenario(w).lexicon() for w in SCRIPTS}
UNIT_WORDS = {"tbsp": ("tablespoons", "tbsp", "tbs"), "cup": ("cups", "cup")}


def _name(name: str, pick) -> str:
    head, _, number = name.rpartition(" ")
    if number.isdigit():
        return pick([name, f"{head} {WORDS[int(number)]}", f"{head} #{number}", f"{head}{number}"])
    return name


def _amount(amount: str, pick) -> str:
    """An amount as a person says it before the source ("two tablespoons of"), or '' for all."""
    if amount == "all":
        return pick(["", "all of the ", "all the "])
    qty, unit = amount.split(" ")
    if qty == "1/2":
        return pick([f"half a {unit} of ", f"1/2 {unit} of "]) if unit == "cup" else f"1/2 {unit} of "
    if qty == "1/4":
        return pick([f"a quarter {unit} of ", f"1/4 {unit} of "])
    n = int(float(qty)) if float(qty).is_integer() else None
    if n is None:
        return f"{qty} {unit} of "
    word = pick([str(n), WORDS.get(n, str(n))])
    return f"{word} {pick(UNIT_WORDS[unit]) if n != 1 else unit} of "


def paraphrase(ins: Instruction, pick) -> str:
    """`ins` reworded; `pick(options)` chooses one of several ways to say a part."""
    x = _name(ins.obj, pick) if ins.obj else None
    y = _name(ins.ref, pick) if ins.ref else None
    the = lambda: pick(["the ", ""])  # noqa: E731
    v = ins.verb
    if v == "move to":
        text = pick([f"go to {the()}{x}", f"move to {the()}{x}", f"walk over to {the()}{x}", f"head to {the()}{x}",
                     f"go back to {the()}{x}"])
    elif v == "pick up":
        text = pick([f"grab {the()}{x}", f"pick {the()}{x} up", f"take {the()}{x}", f"pick up {the()}{x}"])
        if ins.gripper:
            side = ins.gripper.split()[0]
            text += pick([f" with the {side} hand", f" with your {side} gripper", f" using the {side} arm"])
    elif v == "put" and ins.relation == "down":
        text = pick([f"put {the()}{x} down", f"put down {the()}{x}", f"set {the()}{x} down"])
    elif v == "put" and ins.relation == "on":
        text = pick([f"put {the()}{x} on {the()}{y}", f"place {the()}{x} onto {the()}{y}",
                     f"set {the()}{x} on top of {the()}{y}", f"put {the()}{x} back on {the()}{y}"])
    elif v == "put" and ins.relation == "in":
        text = pick([f"put {the()}{x} in {the()}{y}", f"put {the()}{x} into {the()}{y}",
                     f"place {the()}{x} inside {the()}{y}"])
    elif v == "put":
        side = ins.relation.split()[0]
        text = pick([f"put {the()}{x} to the {side} of {the()}{y}", f"set {the()}{x} on the {side} side of {the()}{y}",
                     f"place {the()}{x} {side} of {the()}{y}"])
    elif v == "pour":
        amount = _amount(ins.amount, pick)
        text = pick([f"pour {amount}{the()}{x} into {the()}{y}", f"add {amount}{the()}{x} to {the()}{y}"])
    elif v == "stir":
        text = pick([f"stir {the()}{x}", f"mix {the()}{x}", f"stir {the()}{x} with the spoon"])
    elif v == "chop":
        text = pick([f"chop {the()}{x}", f"cut up {the()}{x}", f"chop {the()}{x} into small pieces",
                     f"chop {the()}{x} with the knife"])
    elif v == "wait":
        qty, unit = ins.amount.split(" ")
        n = int(float(qty))
        word = pick([str(n), WORDS.get(n, str(n))])
        text = f"wait {word} {pick(['minutes', 'mins', 'min'] if unit == 'min' else ['seconds', 'secs', 's'])}"
        if n == 1 and unit == "min":
            text = pick([text, "wait a minute"])
    elif v in ("turn on", "turn off"):
        on = v.split()[1]
        text = pick([f"turn {the()}{x} {on}", f"switch {on} {the()}{x}", f"turn {on} {the()}{x}"])
    elif v in ("open", "close"):
        text = pick([f"{v} {the()}{x}", f"{v} the {x} door"])
    else:
        text = ins.text
    text = pick([text, f"please {text}", f"{text} please", text.capitalize()])
    return text + pick(["", ".", "!", " "])


@pytest.mark.parametrize("world", sorted(SCRIPTS))
@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_every_study_instruction_said_like_a_newcomer_means_the_canonical_one(world, seed):
    rng = random.Random(seed)
    lex = LEXICONS[world]
    for text in SCRIPTS[world]:
        ins = parse(text, lex)
        if ins.verb == "done":
            continue
        said = paraphrase(ins, rng.choice)
        assert parse(said, lex).text == ins.text, said


@pytest.mark.slow
def test_a_risotto_taught_in_a_newcomers_words_records_the_script_and_cooks_the_dish():
    rng = random.Random(7)
    lex = LEXICONS["risotto"]
    script = [t for t in natural_risotto() if t != "done"]
    with World(load_scenario("risotto")) as world:
        s = TeachingSession(world, None, task="risotto", instructor="newcomer", scenario="risotto")
        s.start()
        for text in script:
            said = paraphrase(parse(text, lex), rng.choice)
            r = s.command(said)
            assert (r.status, r.text) == ("success", text), (said, r.reason)
        assert world.goal_reached(), world.goal_unmet()
