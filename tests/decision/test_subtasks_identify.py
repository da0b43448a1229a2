"""Subtask identification (Algorithm 4.3), the Figure 4.3 histogram and naming, on scripted demonstrations."""

import pytest

from executive.decision import find_subtasks, histogram
from executive.decision.abstraction import connected, tokenize
from executive.decision.naming import check_name, generate_name
from studies import symbolic_world as w
from studies.hanoi_symbolic import study_demonstrations

DISK_MOVE = ("move to A", "pick up A", "move to B", "put A on B")


@pytest.fixture(scope="module")
def hanoi():
    return study_demonstrations()


def test_the_study_has_twenty_instruction_level_demonstrations_from_home(hanoi):
    assert len(hanoi) == 20
    assert all(d[0][0]["robot"] == "home" and d[-1][1] == "done" for d in hanoi)
    assert all(d[-1][0]["blue disk"] == "right peg" == d[-1][0]["red disk"] for d in hanoi)
    assert sum(len(d) - 1 for d in hanoi) == 4 * (18 * 7 + 9 + 9)


def test_hanoi_identification_finds_the_four_step_disk_peg_subtask_only(hanoi):
    found = find_subtasks(hanoi)
    assert [c.pattern for c in found] == [DISK_MOVE]
    c = found[0]
    assert c.params == ("A", "B")
    assert c.count == 144 and len(c.instances) == 144  # every disk move of every demonstration
    assert c.count > 0.1 * 576


def test_shifted_windows_lose_to_the_skill_that_tiles_the_demonstrations(hanoi):
    # a lower threshold lets many shifted series through; the overlap rule still keeps one subtask
    found = find_subtasks(hanoi, threshold=0.01)
    assert [c.pattern for c in found] == [DISK_MOVE]


def test_connectivity_counts_what_the_robot_carries():
    fetch = [tokenize(t) for t in ("move to cup", "pick up cup", "move to table")]
    assert connected(fetch)
    unrelated = [tokenize(t) for t in ("put cup on table", "move to bowl")]
    assert not connected(unrelated)


def test_a_series_shared_by_two_subtasks_is_kept_as_the_shorter_subtask():
    demos = w.task_demonstrations(w.KITCHEN_START, w.KITCHEN_GOAL, 6, seed=1, prefix="k")
    patterns = [c.pattern for c in find_subtasks(demos)]
    assert patterns[0] == ("move to A", "pick up A", "move to B")
    assert set(patterns[1:]) == {("move to A", "pick up A", "move to B", "put A in B"),
                                 ("move to A", "pick up A", "move to B", "put A on B")}


def test_histogram_counts_instances_per_series_length(hanoi):
    stats = histogram(hanoi, max_len=8)
    assert [s.length for s in stats] == list(range(1, 9))
    assert stats[3].top == 144 and stats[3].top_pattern == DISK_MOVE
    assert stats[0].windows == 576
    assert all(a.windows > b.windows for a, b in zip(stats, stats[1:]))
    assert stats[7].top < stats[3].top  # repetition falls off beyond four instructions
    assert set(stats[0].to_json()) == {"length", "windows", "series", "recurring", "instances", "top", "top_pattern"}


def test_generated_names_read_as_what_the_subtask_does():
    assert generate_name(("move to A", "pick up A", "move to B")) == "fetch"
    assert generate_name(DISK_MOVE) == "fetch_put"
    assert generate_name(DISK_MOVE, taken={"fetch_put"}) == "fetch_put_on"
    assert generate_name(("move to A", "pick up A", "move to B", "pour A into B 2 tbsp")) == "fetch_pour"
    assert generate_name(("pick up A", "chop B")) == "pick_chop"
    with pytest.raises(ValueError, match="letters, digits and underscores"):
        check_name("fetch put")


def test_bad_demonstration_steps_are_refused_with_the_reason():
    with pytest.raises(ValueError, match="step 0"):
        find_subtasks([[({"a": "b"}, "")]])
    with pytest.raises(ValueError, match="not an instruction"):
        find_subtasks([[({"a": "b"}, "fly to the moon"), ({}, "done")]])


@pytest.mark.parametrize("letters", [("A", "B", "C"), ("B", "C", "D"), ("A", "C", "B")])
def test_regression_an_abstract_pour_keeps_its_amount_parameter(letters):
    """`pour A into B C` (a subtask template whose amount is a parameter) was read as pouring all of A
    into a thing named 'B C' once the language let a pour go without an amount, so risotto's
    fetch_pour(A, B, C) was never found (tests/kitchen/test_risotto_learning.py failed)."""
    a, b, c = letters
    tok = tokenize(f"pour {a} into {b} {c}")
    assert tok.args == (a, b, c)
    assert tok.names == (a, b)  # the amount names nothing
    assert tok.text == f"pour {a} into {b} {c}"
    concrete = tokenize("pour olive oil into sauce pan 2 tbsp")
    assert concrete.args == ("olive oil", "sauce pan", "2 tbsp") and concrete.head == tok.head
    assert tokenize("pour sauce pan into bowl").args == ("sauce pan", "bowl", "all")
