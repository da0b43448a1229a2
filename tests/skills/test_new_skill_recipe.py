"""Issue 12 acceptance 3: a new basis behaviour and a new small world, added by following
docs/architecture.md alone — one skill module and one scenario file in tmp_path, no edit elsewhere —
then an instruction script runs the new skill in the new world, with its pre/postconditions and refusal."""

import os
import subprocess
import sys
import textwrap

import pytest

from executive.hw.perception import perceive
from executive.hw.world import World
from executive.language import parse
from executive.scenario import load_scenario
from executive.session.teaching import TeachingSession
from executive.skills.run import SkillRun

#: "How to add a basis behaviour": spec + own predicates + planner from hw.motion, bound by @skill
TIDY_MODULE = '''
"""`tidy X`: drop the held object into the bin within reach (whichever it is)."""

from executive.hw.motion import Motion, Unreachable, place_motion
import executive.skills.predicates  # noqa: F401  (the generic predicates: holding, ...)
from executive.skills.registry import predicate, skill
from executive.skills.spec import Condition as C
from executive.skills.spec import Effect as E
from executive.skills.spec import SkillSpec


def bins_in_reach(world):
    return [n for n, f in world.fixtures.items() if f.spec.kind == "bin" and world.in_reach(n)]


@predicate
def bin_in_reach(b):
    if bins_in_reach(b.world):
        return True, ""
    return False, "there is no bin within reach to tidy into; move to one first"


@predicate
def in_a_bin(b):
    where = b.world.support(b.obj)
    if where in b.world.fixtures and b.world.fixtures[where].spec.kind == "bin":
        return True, ""
    return False, f"{b.object} ended on {where}, not in a bin"


TIDY = SkillSpec(
    verb="tidy", roles=("object",), summary="drop the held object into the bin within reach",
    preconditions=(C("holding", ("object",), "the robot holds {object}"),
                   C("bin_in_reach", (), "a bin is within reach")),
    effects=(E("{object}", "{support}"), E("{gripper}", "empty")),
    postconditions=(C("in_a_bin", ("object",), "{object} lies in a bin"),),
    retries=1,
)


@skill(TIDY)
def plan_tidy(b) -> Motion:
    world = b.world
    arm = world.holder_of(b.obj)
    target = bins_in_reach(world)[0]
    b.gripper, b.support = f"{arm} gripper", target
    for spot in world.rest_candidates(b.obj, target):
        try:
            return place_motion(world, arm, spot, target)
        except Unreachable:
            continue
    raise Unreachable(f"no place in {target} the {arm} arm can reach")
'''

#: "How to add a world": one TOML file naming the module as its domain
DESK_WORLD = '''
name = "tidy_desk"
description = "Two boxes on a desk and a bin: tidy them away"
verbs = ["pick up", "tidy", "done"]
default_goal = "tidy"
features = ["objects", "grippers"]
domain = "tidy_skill"

[robot]
home = [0.0, 0.0, 0.0]
torso = 0.25
move_required = false

[[fixtures]]
name = "desk"
kind = "table"
size = [0.6, 1.2, 0.72]
position = [0.7, 0.0]

[[fixtures]]
name = "bin"
kind = "bin"
size = [0.2, 0.26, 0.08]
position = [0.7, -0.17]
on = "desk"
colour = "grey"

[[objects]]
name = "red box"
shape = "box"
size = [0.05, 0.05, 0.05]
colour = "red"
on = "desk"
position = [0.5, 0.1]

[[objects]]
name = "blue box"
shape = "box"
size = [0.05, 0.05, 0.05]
colour = "blue"
on = "desk"
position = [0.5, 0.2]

[goals.tidy]
description = "both boxes in the bin"
on = { "red box" = "bin", "blue box" = "bin" }
'''


@pytest.fixture
def desk(tmp_path, monkeypatch):
    (tmp_path / "tidy_skill.py").write_text(textwrap.dedent(TIDY_MODULE))
    (tmp_path / "tidy_desk.toml").write_text(textwrap.dedent(DESK_WORLD))
    monkeypatch.syspath_prepend(str(tmp_path))
    return tmp_path


def test_script_runs_the_new_skill_in_the_new_world(desk):
    scenario = load_scenario(str(desk / "tidy_desk.toml"))
    with World(scenario) as world:
        session = TeachingSession(world, None, task="tidy_desk", instructor="t", scenario="tidy_desk")
        session.start()
        script = ["tidy red box", "pick up red box", "tidy red box", "pick up blue box", "tidy blue box", "done"]
        results = [session.command(line) for line in script]
        assert [r.status for r in results] == ["refused", "success", "success", "success", "success", "success"], \
            [(r.text, r.status, r.reason) for r in results]
        # the precondition refused with the reason the generic predicate gives; nothing moved
        assert "not holding red box" in results[0].reason and session.measures.bad == 1
        assert results[0].step.state_after == results[0].step.state_before
        # the postcondition and the effects hold in what perception reports
        after = results[2].step.state_after
        assert after["red box"] == "bin" and after["right gripper"] == "empty" and after["left gripper"] == "empty"
        assert world.goal_reached(), world.goal_unmet()


def test_the_new_skills_own_precondition_refuses_and_effects_are_checked(desk):
    scenario = load_scenario(str(desk / "tidy_desk.toml"))
    with World(scenario) as world:
        lex = scenario.lexicon()
        assert SkillRun(world, parse("pick up red box", lex)).run() == "success"
        world.robot.set_base(-1.5, 0.0, 0.0)  # carried away from the desk: no bin in reach
        world.follow_held()
        refused = SkillRun(world, parse("tidy red box", lex))
        assert refused.run() == "refused" and refused.reason.startswith("there is no bin within reach")
        assert perceive(world)["red box"].endswith("gripper")
        world.robot.set_base(0.0, 0.0, 0.0)
        world.follow_held()
        run = SkillRun(world, parse("tidy red box", lex))
        assert run.run() == "success", run.reason
        assert run.predicted == {"red box": "bin", run.bound.gripper: "empty"} and run.surprises == []


def test_the_cli_lists_the_new_skill_for_the_new_world(desk):
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(desk), os.environ.get("PYTHONPATH", "")])}
    proc = subprocess.run([sys.executable, "-m", "executive", "skills", str(desk / "tidy_desk.toml")],
                          capture_output=True, text=True, env=env, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "tidy: drop the held object into the bin within reach" in proc.stdout
    assert "pre   bin_in_reach(): a bin is within reach" in proc.stdout


def test_a_world_whose_verb_has_no_behaviour_is_refused_by_name(desk):
    (desk / "bad_desk.toml").write_text(DESK_WORLD.replace('"tidy", "done"', '"tidy", "polish", "done"'))
    scenario = load_scenario(str(desk / "bad_desk.toml"))
    from executive.scenario import ScenarioError
    from executive.skills.catalog import load_for
    with pytest.raises(ScenarioError, match="no basis behaviour for verb\\(s\\) polish"):
        load_for(scenario)
