"""Issue 6 acceptance 3 and 5: skills learned in one task reused, offered and renamed in another.

3: the table set by an instructor who calls risotto's `fetch` costs far fewer instructions than
   the same instructor's plan sent as primitives, and still reaches the goal in their layout.
5: a subtask learned in Hanoi, renamed with `executive library rename`, keeps its name and
   decisions through the library, and is offered in a table-setting demonstration after the
   first three instructions that match it.
"""

import json
import re
import sys
from pathlib import Path

import pytest

from executive.hw.perception import perceive
from executive.hw.world import World
from executive.memory import Library
from executive.session.learning import load_policy, subtask_library
from executive.session.teaching import TeachingSession
from studies import table_setting as ts
from studies import transfer
from studies.hanoi_instructions import study_script_lines

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "cli"))
from cli_helpers import executive  # noqa: E402

pytestmark = pytest.mark.slow

STYLE = "all of a kind first"


@pytest.fixture(scope="module")
def risotto_library(tmp_path_factory):
    library = Library(tmp_path_factory.mktemp("transfer") / "lib", durable=False)
    report = transfer.demonstrate_risotto(library)
    yield library, report
    library.close()


@pytest.fixture(scope="module")
def taught(risotto_library):
    library, _ = risotto_library
    return {"without": transfer.teach_table(None, STYLE, use_library=False),
            "with": transfer.teach_table(library, STYLE, use_library=True)}


def test_risotto_teaches_a_fetch(risotto_library):
    """The library holds a fetch (the seed's: move to A, pick up A, …), whatever it is named."""
    _, report = risotto_library
    flats = {st.flat for st in report.policy.subtasks.values()}
    assert any(f[:2] == ("move to A", "pick up A") for f in flats), flats


def test_transfer_cuts_instructions_by_at_least_30_percent(taught):
    without, with_ = taught["without"], taught["with"]
    assert without.instructions == 96 and without.calls == [] and without.failures == []
    assert with_.failures == [] and with_.bad == 0
    assert with_.instructions <= 0.7 * without.instructions, (with_.instructions, without.instructions)
    assert len(with_.calls) >= 12  # at least one fetch per trip
    item = r"(plate|bowl|cup|silverware roll|placemat) \d"
    assert all(re.match(rf"^\w+\({item}(, {item})*\)$", c) for c in with_.calls), with_.calls


def test_transferred_demonstration_still_sets_the_table_their_way(taught):
    for run in taught.values():
        assert run.goal_reached and run.layout_ok


def test_transferred_demonstration_is_recorded_with_its_calls(risotto_library, taught):
    library, _ = risotto_library
    record = library.record(taught["with"].record_id)
    parents = [s.parent for s in record.steps if s.parent]
    assert set(parents) == set(taught["with"].calls)  # every call recorded with the robot's steps inside it
    assert len(parents) >= 2 * len(taught["with"].calls)
    assert record.instructor == "all_of_a_kind_first"


# -- acceptance 5 -------------------------------------------------------------------------------


def _decisions(policy, states, sub, args):
    """Every decision the policy makes at the top and inside `sub(args)` on the given states."""
    out = []
    for state in states:
        top = policy.decide(state, [policy.root()])
        inner = policy.decide(state, [policy.root(), policy.frame_for_call(f"{sub}({', '.join(args)})")])
        out.append((top.kind, top.text, inner.kind, inner.text))
    return out


@pytest.fixture(scope="module")
def renamed(tmp_path_factory):
    """Hanoi demonstrated and learned through the CLI, then its disk-move subtask renamed."""
    root = tmp_path_factory.mktemp("rename")
    lib = root / "lib"
    script = root / "hanoi.jsonl"
    script.write_text("\n".join(study_script_lines()[:8]) + "\n")
    executive("demonstrate", "hanoi", "--script", script, library=lib, check=True)
    executive("learn", "hanoi", library=lib, check=True)
    with Library(lib) as library:
        before = load_policy(library, "hanoi")
        states = [s.state_before for r in library.demonstrations("hanoi", complete_only=True) for s in r.steps]
    old = next(n for n, st in before.subtasks.items() if len(st.flat) == 4)
    proc = executive("library", "rename", old, "carry", library=lib, check=True)
    return {"lib": lib, "before": before, "old": old, "states": states, "out": proc.stdout}


def test_renamed_subtask_keeps_name_and_decisions_after_save_and_load(renamed):
    with Library(renamed["lib"]) as library:
        after = load_policy(library, "hanoi")
        assert "carry" in library.diagram_names(kind="subtask")
    assert "carry" in after.subtasks and renamed["old"] not in after.subtasks
    assert after.subtasks["carry"].flat == renamed["before"].subtasks[renamed["old"]].flat
    old = renamed["old"]
    want = [tuple(x.replace(f"{old}(", "carry(") if isinstance(x, str) else x for x in d)
            for d in _decisions(renamed["before"], renamed["states"], old, ("blue disk", "right peg"))]
    got = _decisions(after, renamed["states"], "carry", ("blue disk", "right peg"))
    assert got == want
    assert any(t and t.startswith("carry(") for _k, t, _ik, _it in got)  # the task calls it by its new name


def test_renamed_subtask_is_offered_in_another_task_within_three_instructions(renamed, table_setting):
    with Library(renamed["lib"]) as library, World(table_setting) as world:
        session = TeachingSession(world, library, task="table_setting", instructor="t", scenario="table_setting")
        session.matcher, session.library_policy = subtask_library(library)
        session.start()
        offered_after = None
        for k, text in enumerate(["move to plate 1", "pick up plate 1", "move to placemat 1"], 1):
            assert session.command(text).status == "success"
            calls = [s["call"] for s in session.suggestions()]
            if "carry(plate 1, placemat 1)" in calls:
                offered_after = k
                break
        assert offered_after is not None and offered_after <= 3
        result = session.run_selected("carry(plate 1, placemat 1)")
        assert result.status == "success", result.reason
        assert perceive(world)["plate 1"] == "placemat 1"
        assert [s.instruction for s in session.steps if s.parent] == ["put plate 1 on placemat 1"]
        assert session.measures.instructions == 4
