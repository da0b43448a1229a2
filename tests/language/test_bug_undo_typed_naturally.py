"""Regression: "Undo." and "undo please" were not undos (bug of 2026-12-22).

The session compared the raw text with 'undo', so "Undo.", "undo please", "can you undo that?" were
read as instructions and refused ("send just 'undo'"): a newcomer who typed what the Undo button
says, with a full stop, was told to type it again. Now the tidied text is compared (is_undo), and
a real session undoes the step.
"""

from hypothesis import given
from hypothesis import strategies as st

from executive.language import is_undo
from tests.teaching_helpers import teaching
from studies import risotto
from studies.hanoi_instructions import solving_script
from studies.natural import natural_risotto

CORES = ["undo", "undo that", "undo it", "undo the last step", "undo the last instruction", "take that back",
         "scratch that", "cancel that", "revert", "go back", "oops, undo that", "sorry, undo that"]
BEFORE = ["", "please ", "Please ", "can you ", "could you please ", "ok ", "robot, "]
AFTER = ["", ".", "!", "?", " please", ", please.", "  "]


@given(st.sampled_from(BEFORE), st.sampled_from(CORES), st.sampled_from(AFTER), st.booleans())
def test_an_undo_however_typed_is_an_undo(before, core, after, upper):
    text = f"{before}{core}{after}"
    assert is_undo(text.upper() if upper else text), text


def test_instructions_and_bare_oops_are_not_undos():
    lines = [line for script in risotto.SCRIPTS.values() for line in script()] + natural_risotto()
    lines += solving_script("LLL")
    assert len(lines) > 100
    lines += ["move to the blue disk", "pick up blue disk", "put red disk on right peg", "oops", "undo the last two",
              "go to the left peg", "undock", "undone"]
    assert not [t for t in lines if is_undo(t)]


def test_a_session_undoes_the_step_on_undo_with_a_full_stop():
    with teaching("hanoi") as (s, world):
        assert s.command("move to blue disk").status == "success"
        assert s.command("pick up blue disk").status == "success"
        assert world.holder_of("blue disk") is not None
        for text in ("Undo.", "undo please"):
            result = s.command(text)
            assert result.status == "undone", (text, result.reason)
        assert world.holder_of("blue disk") is None  # the pick is taken back
        assert s.measures.undo == 2 and len(s.steps) == 0
