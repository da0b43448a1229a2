"""Autonomous runs through the tree: decisions, help requests, corrections, interrupts."""

import numpy as np
import pytest

from executive.decision import learn
from executive.decision.policy import FlatPolicy
from executive.hw.world import World
from executive.scenario import load_scenario
from executive.session.execution import ExecutionSession
from executive.session.teaching import TeachingSession
from studies.hanoi_instructions import initial_for, study_script_lines

import json


@pytest.fixture(scope="module")
def hanoi():
    return load_scenario("hanoi")


@pytest.fixture(scope="module")
def study_rows(hanoi):
    """The 20 study demonstrations taught on the real simulator, as learning rows."""
    rows = []
    for line in study_script_lines():
        spec = json.loads(line)
        with World(hanoi, initial=spec["initial"]) as w:
            s = TeachingSession(w, None, task="hanoi", instructor=spec["instructor"], scenario="hanoi")
            s.start()
            for t in spec["instructions"]:
                assert s.command(t).status == "success"
            s.finish()
            rows += [(st.state_before, st.instruction) for st in s.steps]
    return rows


def run(hanoi, policy, initial=None, **kw):
    world = World(hanoi, initial=initial)
    session = ExecutionSession(world, policy, None, task="hanoi", scenario="hanoi", **kw)
    session.start()
    return world, session


def test_flat_diagram_solves_from_the_demonstrated_start(hanoi, study_rows):
    world, session = run(hanoi, FlatPolicy("hanoi", learn(study_rows)))
    result = session.run()
    out = session.to_json()
    assert result.outcome == "success" and out["goal_reached"]
    assert len(out["steps"]) == 29 and out["steps"][-1]["instruction"] == "done"
    assert {s["chosen_by"] for s in out["steps"]} == {"diagram"}
    assert out["final_state"] == {"red disk": "right peg", "green disk": "right peg", "blue disk": "right peg"}
    world.close()


def test_unknown_state_asks_for_help_before_any_step(hanoi, study_rows):
    world, session = run(hanoi, FlatPolicy("hanoi", learn(study_rows)), initial=initial_for("MLR"))
    result = session.run()
    assert (result.outcome, result.reason) == ("needs_help", "unknown_state")
    assert session.steps == []
    world.close()


def test_correction_answers_help_and_the_run_reaches_the_goal(hanoi, study_rows):
    events = []
    policy = FlatPolicy("hanoi", learn(study_rows))
    world, session = run(hanoi, policy, initial=initial_for("LLM"), wait_for_help=True,
                         notify=lambda k, t, d: events.append((k, d)))
    for _ in range(50):
        session.tick()
    assert session.waiting and not session.finished
    assert [k for k, _ in events] == ["help"] and events[0][1]["reason"] == "unknown_state"
    assert session.correct("move to blue disk", "p01") is None
    result = session.run()
    assert result.outcome == "success" and world.goal_reached()
    assert session.steps[0].chosen_by == "instructor" and session.steps[0].instruction == "move to blue disk"
    # the diagram learned it: the same start now needs no help
    world.close()
    world2, again = run(hanoi, policy, initial=initial_for("LLM"))
    assert again.run().outcome == "success" and again.steps[0].chosen_by == "diagram"
    world2.close()


def test_correction_replacing_a_step_restores_the_world_first(hanoi, study_rows):
    policy = FlatPolicy("hanoi", learn(study_rows))
    world, session = run(hanoi, policy, wait_for_help=True)
    poses0 = world.poses()
    while not session.steps:
        session.tick()
    assert session.steps[0].instruction == "move to blue disk"
    restored = {}
    original = world.restore

    def spy(snap):
        original(snap)
        restored.update(world.poses())
        restored["base"] = world.robot.base()

    world.restore = spy
    assert session.correct("move to green disk", "p02") is None
    for name, (pos, orn) in poses0.items():
        assert np.allclose(restored[name][0], pos, atol=1e-6)
    assert restored["base"] == tuple(load_scenario("hanoi").robot.home)
    session.tick()
    while session.runner.busy():
        session.tick()
    assert [s.instruction for s in session.steps] == ["move to green disk"]
    assert session.steps[0].chosen_by == "instructor"
    assert policy.diagrams["hanoi"].decide(session.steps[0].state_before).option == "move to green disk"
    world.close()


def test_pause_resume_stop(hanoi, study_rows):
    world, session = run(hanoi, FlatPolicy("hanoi", learn(study_rows)), wait_for_help=True)
    while not session.runner.busy():
        session.tick()
    session.pause()
    base = world.robot.base()
    for _ in range(10):
        session.tick()
    assert world.robot.base() == base and session.steps == []
    session.resume()
    result = session.run()
    assert result.outcome == "success" and world.goal_reached()
    assert session.steps[0].instruction == "move to blue disk" and session.steps[0].chosen_by == "diagram"
    world.close()
    world, session = run(hanoi, FlatPolicy("hanoi", learn(study_rows)), wait_for_help=True)
    for _ in range(30):
        session.tick()
    session.stop()
    assert session.result.outcome == "stopped" and session.to_json()["outcome"] == "stopped"
    world.close()
