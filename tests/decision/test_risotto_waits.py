"""Issue 11 acceptance 2: risotto demonstrations with waits, written for this test from the seed's
recipe (Figure 6.10) and phrased differently from studies/ (natural phrasing, `put X down`, the
oil poured before the stove is lit, chopping first), are reproduced after learning from three
copies: the learned policy cooks the recipe with no help.

The waits are steps the State must see (DESIGN.md, Markov features): warming the oil changes
only how hot the pan is (`sauce pan heat`), cooking changes `mushrooms state`, letting the rice
cook `rice state`, letting the broth absorb between two additions (h3) `time since last addition`.
Real simulator, real library file; each demonstration is recorded once by a TeachingSession and
stored twice more as further records with the same steps.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from executive.hw.perception import perceive
from executive.hw.world import World
from executive.language import parse
from executive.memory import Library
from executive.scenario import load_scenario
from executive.session.execution import ExecutionSession
from executive.session.learning import learn_task, load_policy
from executive.session.teaching import TeachingSession
from executive.skills.run import SkillRun

SCRIPTS = [json.loads(line) for line in (Path(__file__).parent / "data" / "risotto_waits.jsonl").read_text().splitlines()
           if line.strip()]


def _record_three(lib: Library, scenario, script: dict) -> None:
    with World(scenario) as world:
        session = TeachingSession(world, lib, task="risotto", instructor=script["instructor"], scenario="risotto")
        session.start()
        results = [session.command(t) for t in script["instructions"] if t != "done"]
        summary = session.finish()
    assert all(r.status == "success" for r in results), [(r.status, r.reason) for r in results if r.status != "success"]
    assert summary["goal_reached"], summary
    first = lib.demonstrations("risotto", complete_only=True)[-1]
    for _ in range(2):
        rid = lib.start_record("demonstration", task="risotto", instructor=script["instructor"], scenario="risotto")
        for step in first.steps:
            lib.append_step(rid, step)
        lib.finish(rid, {"goal_reached": True})


def test_time_since_the_last_addition_is_what_a_wait_between_additions_changes():
    """Before anything is poured, just after a pour, after a minute's wait: three values; a
    wait after stirring the broth changes this feature and no other kitchen feature but the
    cooking food's."""
    scenario = load_scenario("risotto")
    with World(scenario) as world:
        lex = scenario.lexicon()
        assert perceive(world)["time since last addition"] == "nothing added"
        for line in ["go to the chicken broth", "pick up the chicken broth", "go to the sauce pan",
                     "pour the chicken broth into the sauce pan 1/2 cup"]:
            assert SkillRun(world, parse(line, lex)).run() == "success", line
        before = perceive(world)
        assert before["time since last addition"] == "under a minute"
        assert SkillRun(world, parse("wait 1 min", lex)).run() == "success"
        after = perceive(world)
    assert after["time since last addition"] == "a minute or more"
    changed = {f for f in before if before[f] != after[f]}
    assert changed == {"time since last addition"}, changed


@pytest.mark.slow
@pytest.mark.parametrize("script", SCRIPTS, ids=[s["instructor"] for s in SCRIPTS])
def test_a_demonstration_with_waits_is_cooked_without_help(tmp_path, script):
    assert any(t.startswith("wait") for t in script["instructions"])
    scenario = load_scenario("risotto")
    with Library(str(tmp_path)) as lib:
        _record_three(lib, scenario, script)
        learn_task(lib, "risotto")
        policy = load_policy(lib, "risotto")
        with World(scenario) as world:
            session = ExecutionSession(world, policy, None, task="risotto", scenario="risotto", wait_for_help=False,
                                       max_steps=400)
            session.start()
            session.run()
            out = session.to_json()
    assert out["outcome"] == "success", (out["outcome"], out.get("reason"), out.get("options"), out["steps"][-3:])
    assert out["goal_reached"], out.get("unmet")
    taught = [t for t in script["instructions"] if t != "done"]
    waits = [s["instruction"] for s in out["steps"] if s["instruction"].startswith("wait")]
    assert len(waits) == sum(t.startswith("wait") for t in taught)  # every wait reproduced, none added
    assert all(s["chosen_by"] != "instructor" for s in out["steps"])  # no help, no correction
