"""`execute` of a task or an instructor that has no diagram says what the library does hold — the tasks with
a diagram, the instructors with their own — instead of only "run `executive learn hanoii` first" (found
with `executive execute hanoi --task hanoii` and `--instructor newbie1` after Newbie1 taught it). The
daemon's `execute` refusal is the same text (session/learning.py's load_policy)."""

import pytest
from hypothesis import given, settings, strategies as st

from cli_helpers import executive
from studies.hanoi_instructions import solving_script

from executive.memory import Library
from executive.session.learning import NothingToLearn, load_policy


@pytest.fixture(scope="module")
def learned(tmp_path_factory):
    lib = tmp_path_factory.mktemp("learned") / "lib"
    script = lib.parent / "s.jsonl"
    import json
    script.write_text(json.dumps({"instructor": "Newbie1", "instructions": solving_script("LLL")}) + "\n")
    executive("demonstrate", "hanoi", "--script", script, library=lib, check=True)
    executive("learn", "hanoi", library=lib, check=True)
    return lib


def test_an_unknown_task_lists_the_tasks_with_a_diagram(learned):
    proc = executive("execute", "hanoi", "--task", "hanoii", library=learned)
    assert proc.returncode == 2, proc.stderr
    assert "no diagram for task 'hanoii'" in proc.stderr and "tasks with a diagram: hanoi" in proc.stderr


def test_an_instructor_without_a_diagram_lists_those_with_one(learned):
    proc = executive("execute", "hanoi", "--instructor", "newbie1", library=learned)
    assert proc.returncode == 2, proc.stderr
    assert "instructors with their own diagram of hanoi: Newbie1" in proc.stderr, proc.stderr


@settings(max_examples=40)
@given(task=st.text(st.characters(codec="ascii", categories=["L", "N"]), min_size=1, max_size=12),
       instructor=st.one_of(st.none(), st.text(st.characters(codec="ascii", categories=["L", "N"]), min_size=1,
                                                max_size=8)))
def test_every_missing_policy_names_what_there_is(learned, task, instructor):
    if task == "hanoi" and instructor in (None, "Newbie1"):
        return  # (these exist)
    with Library(learned) as library:
        with pytest.raises(NothingToLearn) as caught:
            load_policy(library, task, instructor=instructor)
    text = str(caught.value)
    if task == "hanoi":
        assert f"for instructor '{instructor}'" in text and ": Newbie1 (" in text, text
    else:
        assert f"no diagram for task '{task}'" in text and text.endswith("tasks with a diagram: hanoi"), text
