"""Seed 6.1.4's Hanoi table at the robot's instruction level, through HierarchicalPolicy.

The robot starts every run at its home pose, a state the flat diagram never saw at most disk
configurations; the hierarchy decides on the disks at the top and on relative features inside
the disk-move subtask, so the table of section 6.1.4 must hold.
"""

import pytest

from executive.decision import HierarchicalPolicy, learn_policy
from studies import hanoi as h
from studies.hanoi_symbolic import demonstration, repair_paths, run_policy, study_demonstrations

SEEN = set(h.OPTIMAL_PATH) | {"LRM", "LRL", "LML"}


@pytest.fixture(scope="module")
def policy():
    return learn_policy(study_demonstrations(), task="hanoi")


@pytest.fixture(scope="module")
def outcomes(policy):
    return {c: run_policy(policy, c) for c in h.ALL_CODES}


def test_the_hierarchy_is_one_disk_move_subtask_called_from_the_task(policy):
    assert set(policy.diagrams) == {"hanoi", "fetch_put"}
    st = policy.subtasks["fetch_put"]
    assert st.signature == "fetch_put(A, B)"
    assert st.template == ("move to A", "pick up A", "move to B", "put A on B")
    top = policy.diagrams["hanoi"]
    assert set(top.decision_parents) == {"red disk", "green disk", "blue disk"}
    assert "robot" not in top.features and "right gripper" not in top.features
    assert all(o == "done" or o.startswith("fetch_put(") for o in top.options)
    assert set(policy.diagrams["fetch_put"].options) == {"move to A", "pick up A", "move to B", "put A on B", "done"}


@pytest.mark.parametrize("start", sorted(SEEN))
def test_solved_from_the_optimal_path_and_the_detour_states(outcomes, start):
    o = outcomes[start]
    assert o["outcome"] == "solved", o
    if start in h.OPTIMAL_PATH:
        assert o["path"] == list(h.OPTIMAL_PATH[h.OPTIMAL_PATH.index(start):])
    assert len(o["steps"]) == 4 * (len(o["path"]) - 1)


def test_llm_is_ambiguous_between_both_demonstrated_disk_moves(outcomes):
    o = outcomes["LLM"]
    assert o["outcome"] == "ambiguous" and o["steps"] == []
    assert sorted(o["options"]) == ["fetch_put(blue disk, left peg)", "fetch_put(green disk, right peg)"]


@pytest.mark.parametrize("start", sorted(set(h.ALL_CODES) - SEEN - {"LLM"}))
def test_never_demonstrated_states_are_unknown_before_any_step(outcomes, start):
    o = outcomes[start]
    assert (o["outcome"], o["steps"]) == ("unknown_state", [])


def test_inside_a_move_the_subtask_decides_concrete_instructions(policy):
    from studies.hanoi_symbolic import initial_state
    stack = [policy.root()]
    s = initial_state("LLL")
    c = policy.decide(s, stack)
    assert (c.action, c.text) == ("call", "fetch_put(blue disk, right peg)")
    stack.append(policy.frame_for_call(c.text, stack))
    assert stack[-1].bound == {"A": "blue disk", "B": "right peg"}
    c = policy.decide(s, stack)
    assert (c.kind, c.action, c.text, c.diagram) == ("choice", "instruction", "move to blue disk", "fetch_put")
    done = dict(s, **{"blue disk": "right peg", "robot": "at right peg"})
    assert policy.decide(done, stack).action == "return"


def test_one_repair_demonstration_from_each_bad_state_then_relearning_solves_all_27(outcomes):
    bad = [c for c, o in outcomes.items() if o["outcome"] != "solved"]
    assert len(bad) == 27 - 11
    repairs = repair_paths(outcomes)
    assert sorted(repairs) == sorted(bad)
    demos = study_demonstrations() + [demonstration(repairs[c]) for c in bad]
    relearned = learn_policy(demos, task="hanoi")
    after = {c: run_policy(relearned, c)["outcome"] for c in h.ALL_CODES}
    assert after == {c: "solved" for c in h.ALL_CODES}
    assert relearned.hidden == ("right gripper", "robot")


def test_corrections_at_the_ambiguous_state_answer_it_online(policy):
    p = HierarchicalPolicy.from_json(policy.to_json())
    from studies.hanoi_symbolic import initial_state
    changed = p.correct(initial_state("LLM"), [p.root()], "fetch_put(green disk, right peg)")
    assert changed == ["hanoi"]
    assert run_policy(p, "LLM")["outcome"] == "solved"
    assert run_policy(p, "LLL")["outcome"] == "solved"
