"""HierarchicalPolicy as the tree uses it: reuse across tasks, corrections at each level,
rename/save/load, per-instructor weighting and skill suggestions during a demonstration."""

import pytest

from executive.decision import HierarchicalPolicy, SubtaskMatcher, learn_policy
from studies import symbolic_world as w
from studies.hanoi_symbolic import initial_state, study_demonstrations


@pytest.fixture(scope="module")
def kitchen():
    return learn_policy(w.task_demonstrations(w.KITCHEN_START, w.KITCHEN_GOAL, 6, seed=1, prefix="k"),
                        task="kitchen")


@pytest.fixture(scope="module")
def table_demos():
    return w.task_demonstrations(w.TABLE_START, w.TABLE_GOAL, 6, seed=2, prefix="t")


def test_kitchen_hierarchy_puts_fetch_under_both_placing_subtasks(kitchen):
    assert kitchen.subtasks["fetch"].template == ("move to A", "pick up A", "move to B")
    assert kitchen.subtasks["fetch_put"].template == ("fetch(A, B)", "put A in B")
    assert kitchen.subtasks["fetch_put_on"].template == ("fetch(A, B)", "put A on B")
    r = w.run_policy(kitchen, w.KITCHEN_START)
    assert r["outcome"] == "finished" and w.goal_reached(r["state"], w.KITCHEN_GOAL)
    assert len(r["steps"]) == 24


def test_fetch_learned_in_the_kitchen_is_reused_unchanged_to_set_the_table(kitchen, table_demos):
    table = learn_policy(table_demos, task="table", library_subtasks=kitchen)
    assert table.diagrams["fetch"].to_json() == kitchen.diagrams["fetch"].to_json()
    assert table.subtasks["fetch_put_left_of"].template == ("fetch(A, B)", "put A left of C")
    r = w.run_policy(table, w.TABLE_START)
    assert r["outcome"] == "finished" and w.goal_reached(r["state"], w.TABLE_GOAL)
    # fetch runs on objects the kitchen never had: relative features make them `A`/`other`
    assert "fork 1" not in w.KITCHEN_START and r["steps"][:3] == ["move to fork 1", "pick up fork 1",
                                                                   "move to dining table"]


def test_a_demonstration_that_selected_fetch_is_learned_with_fewer_instructions(kitchen, table_demos):
    flat_count = sum(len(d["steps"]) - 1 for d in table_demos)
    with_calls = []
    for d in table_demos:
        steps, i, s = [], 0, d["steps"]
        while i < len(s):
            state, text = s[i]
            if text.startswith("move to") and i + 2 < len(s) and s[i + 1][1].startswith("pick up"):
                obj = text[len("move to "):]
                steps.append((state, f"fetch({obj}, {s[i + 2][1][len('move to '):]})"))
                i += 3
            else:
                steps.append((state, text))
                i += 1
        with_calls.append({"steps": steps, "instructor": d["instructor"]})
    call_count = sum(len(d["steps"]) - 1 for d in with_calls)
    assert call_count <= 0.5 * flat_count
    table = learn_policy(with_calls, task="table", library_subtasks=kitchen)
    r = w.run_policy(table, w.TABLE_START)
    assert r["outcome"] == "finished" and w.goal_reached(r["state"], w.TABLE_GOAL)


def test_a_correction_inside_a_subtask_updates_that_subtask_for_every_binding(kitchen):
    p = HierarchicalPolicy.from_json(kitchen.to_json())
    frame = p.frame_for_call("fetch(cup 1, sink)")
    stack = [p.root(), frame]
    s = w.initial_state(w.KITCHEN_START)
    assert p.decide(s, stack).text == "move to cup 1"
    # the instructor wants the robot to look first: "move to sink" at the start, in any binding
    assert p.correct(s, stack, "move to sink", "move to cup 1") == ["fetch"]
    assert "move to B" in p.diagrams["fetch"].options
    other = [p.root(), p.frame_for_call("fetch(bowl 1, stove)")]
    assert p.decide(s, other).text == "move to stove"
    assert p.diagrams["kitchen"].to_json() == kitchen.diagrams["kitchen"].to_json()


def test_a_primitive_correction_is_accepted_where_the_options_are_calls(kitchen):
    p = HierarchicalPolicy.from_json(kitchen.to_json())
    s = w.initial_state(w.KITCHEN_START)
    assert p.correct(s, [p.root()], "move to cup 2") == ["kitchen"]
    c = p.decide(s, [p.root()])
    assert (c.action, c.text) == ("instruction", "move to cup 2")
    with pytest.raises(KeyError, match="not a known subtask"):
        p.correct(s, [p.root()], "juggle(cup 1, cup 2)")


def test_rename_save_load_keeps_every_decision(kitchen):
    p = HierarchicalPolicy.from_json(kitchen.to_json())
    before = w.run_policy(p, w.KITCHEN_START)["steps"]
    p.rename("fetch_put", "put_away")
    assert "put_away" in p.diagrams and "fetch_put" not in p.subtasks
    assert p.decide(w.initial_state(w.KITCHEN_START), [p.root()]).text == "put_away(cup 1, sink)"
    text = p.to_json()
    q = HierarchicalPolicy.from_json(text)
    assert q.to_json() == text  # byte-stable
    assert w.run_policy(q, w.KITCHEN_START)["steps"] == before
    parts = q.parts()
    assert set(parts) == {"kitchen", "fetch", "put_away", "fetch_put_on"}
    assert HierarchicalPolicy.from_parts(parts).to_json() == text
    with pytest.raises(ValueError, match="taken"):
        q.rename("put_away", "fetch")
    with pytest.raises(KeyError, match="no subtask"):
        q.rename("nothing", "x")


def test_a_renamed_subtask_is_offered_in_another_tasks_demonstration_within_three_instructions():
    hanoi = learn_policy(study_demonstrations(), task="hanoi")
    hanoi.rename("fetch_put", "move_disk")
    library = HierarchicalPolicy.from_json(hanoi.to_json())
    m = SubtaskMatcher(library)
    s = initial_state("LLL")
    steps = [(s, "move to green disk")]
    from studies.hanoi_symbolic import apply
    m.observe(*steps[0])
    assert m.suggestions() == []  # the peg is not known yet
    s2 = apply(s, "move to blue disk")
    m.reset()
    for text in ("move to blue disk", "pick up blue disk", "move to middle peg"):
        m.observe(s2 if text != "move to blue disk" else s, text)
        s2 = apply(s2 if text != "move to blue disk" else s, text)
    sug = m.suggestions()
    assert [x.call for x in sug] == ["move_disk(blue disk, middle peg)"]
    assert sug[0].name == "move_disk" and sug[0].parameters == {"A": "blue disk", "B": "middle peg"}
    assert sug[0].matched == 3 and sug[0].likelihood == pytest.approx(1.0)
    partial = SubtaskMatcher(library, partial=True)
    partial.observe(s, "move to blue disk")
    assert [x.call for x in partial.suggestions()] == ["move_disk(blue disk, ?)"]


def test_per_instructor_weighting_follows_that_instructors_order():
    start = {"cup 1": "counter", "cup 2": "counter", "cup 3": "counter"}
    goal_a = [("cup 1", "sink", "in", "sink"), ("cup 2", "sink", "in", "sink"), ("cup 3", "sink", "in", "sink")]
    goal_b = list(reversed(goal_a))
    demos = (w.task_demonstrations(start, goal_a, 4, seed=3, prefix="a", vary=0)
             + [dict(d, instructor="bea") for d in w.task_demonstrations(start, goal_b, 2, seed=4, prefix="b", vary=0)])
    shared = learn_policy(demos, task="dishes")
    bea = learn_policy(demos, task="dishes", instructor="bea")
    first = lambda p: w.run_policy(p, start)["steps"][0]
    assert first(shared) == "move to cup 1"
    assert first(bea) == "move to cup 3" and bea.instructor == "bea"
    assert w.goal_reached(w.run_policy(bea, start)["state"], goal_b)


def test_replacing_a_step_corrects_the_subtask_that_chose_it_even_given_the_callers_stack(kitchen):
    p = HierarchicalPolicy.from_json(kitchen.to_json())
    s = w.initial_state(w.KITCHEN_START)
    # the robot chose `move to cup 1` inside fetch_put(cup 1, sink) → fetch(cup 1, sink); the
    # execution recorded the stack it started the tick with: just the task's frame
    assert p.correct(s, [p.root()], "move to sink", "move to cup 1") == ["fetch"]
    assert p.decide(s, [p.root(), p.frame_for_call("fetch(cup 2, sink)")]).text == "move to sink"
