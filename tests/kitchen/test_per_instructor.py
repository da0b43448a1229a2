"""Issue 6 acceptance 4: per-instructor diagrams for the seed's two table-setting styles (6.4.3).

Each style is demonstrated by its own instructor through the CLI, `executive learn table_setting`
builds the shared policy and one per instructor, and `executive execute table_setting
--instructor X` should set the table in X's order and layout.

The place-by-place instructor demonstrates without the seed's superfluous refrigerator open and
close: that detour ends in the state it began in, so no policy over the state can learn it.
"""

import json
import sys
from pathlib import Path

import pytest

from executive.memory import Library
from studies import table_setting as ts

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "cli"))
from cli_helpers import executive, json_lines  # noqa: E402

pytestmark = pytest.mark.slow

WHO = {style: style.replace(" ", "_") for style in ts.SCRIPTS}
SCRIPTS = ts.MARKOV_SCRIPTS  # place by place without the seed's open-and-close detour (see place_by_place)


@pytest.fixture(scope="module")
def learned(tmp_path_factory):
    root = tmp_path_factory.mktemp("per_instructor")
    lib, script = root / "lib", root / "table.jsonl"
    script.write_text("\n".join(ts.script_line(style, WHO[style], SCRIPTS) for style in ts.SCRIPTS) + "\n")
    demos = json_lines(executive("demonstrate", "table_setting", "--script", script, "--json",
                                 library=lib, check=True).stdout)
    report = json.loads(executive("learn", "table_setting", "--json", library=lib, check=True).stdout)
    runs, run_index = {}, {}
    for style, who in WHO.items():
        run_index[style] = len(runs)
        proc = executive("execute", "table_setting", "--instructor", who, "--json", "--max-steps", "150", library=lib)
        runs[style] = json.loads(proc.stdout)
    return {"demos": demos, "report": report, "runs": runs, "lib": lib, "run_index": run_index}


def test_each_style_was_demonstrated_to_the_goal(learned):
    assert [(d["instructor"], d["goal_reached"], d["bad"]) for d in learned["demos"]] == \
        [(WHO[s], True, 0) for s in ts.SCRIPTS]


def test_learning_builds_a_policy_per_instructor(learned):
    assert set(learned["report"]["instructors"]) == set(WHO.values())


@pytest.mark.parametrize("style", list(ts.SCRIPTS))
def test_each_instructors_policy_starts_their_way(learned, style):
    """From the same start the two instructors' policies take their own instructor's first step."""
    steps = learned["runs"][style]["steps"]
    assert steps and steps[0]["instruction"] == SCRIPTS[style]()[0]
    assert steps[0]["result"] == "success"


def _placement_order(steps):
    """(kind, placemat) in the order the run put items down."""
    out = []
    for s in steps:
        if s["result"] == "success" and s["instruction"].startswith("put "):
            item = s["instruction"][4:].split(" on ")[0].split(" left of ")[0].split(" right of ")[0]
            kind, i = item.rsplit(" ", 1)
            out.append((kind, int(i)))
    return out


@pytest.mark.parametrize("style", list(ts.SCRIPTS))
def test_execute_as_an_instructor_sets_the_table_in_their_order_and_layout(learned, style):
    run = learned["runs"][style]
    assert run["outcome"] == "success", (run["outcome"], run["reason"], run["options"], len(run["steps"]))
    assert run["goal_reached"]
    assert _placement_order(run["steps"]) == ts.item_order(style)
    # `final_state` holds placements only; the layout features are in the stored execution's last State
    execution = Library(learned["lib"]).executions("table_setting")[learned["run_index"][style]]
    last = execution.steps[-1].state_after
    layout = {k: v for k, v in last.items() if k.endswith(" layout")}
    assert layout == ts.expected_layout(style)
