"""Effects are used: the State predicted from a skill's effects is checked against perception after the step."""

import textwrap

from executive.hw.perception import perceive
from executive.hw.world import World
from executive.language import parse
from executive.scenario import load_scenario
from executive.skills.run import SkillRun

HANOI = ["move to left peg", "pick up blue disk", "move to right peg", "put blue disk on right peg",
         "move to left peg", "pick up green disk", "move to middle peg", "put green disk on middle peg"]


def test_every_step_of_a_hanoi_script_shows_what_its_effects_predicted(hanoi_world):
    lex = hanoi_world.scenario.lexicon()
    for line in HANOI:
        run = SkillRun(hanoi_world, parse(line, lex))
        assert run.run() == "success", (line, run.reason)
        assert run.predicted, line  # every one of these skills predicts something this world perceives
        assert run.surprises == [], (line, run.surprises)
        state = perceive(hanoi_world)
        assert all(state[f] == v for f, v in run.predicted.items())
    assert SkillRun(hanoi_world, parse("pick up blue disk", lex)).run() == "refused"  # not at the right peg


def test_a_put_predicts_where_the_object_will_be_perceived(hanoi_world):
    lex = hanoi_world.scenario.lexicon()
    for line in HANOI[:3]:
        assert SkillRun(hanoi_world, parse(line, lex)).run() == "success"
    put = SkillRun(hanoi_world, parse("put blue disk on right peg", lex))
    assert put.run() == "success"
    assert put.predicted == {"blue disk": "right peg", put.bound.gripper: "empty"}


WRONG = '''
from executive.hw.motion import Motion, pick_motion
import executive.skills.predicates  # noqa: F401
from executive.skills.registry import skill
from executive.skills.spec import Condition as C
from executive.skills.spec import Effect as E
from executive.skills.spec import SkillSpec

# a behaviour whose model is wrong: it grasps, but claims the object stays on the table
GRAB = SkillSpec(verb="snatch", roles=("object",), summary="grasp, with a wrong effect model",
                 preconditions=(C("gripper_free", (), "a gripper is free"),),
                 effects=(E("{object}", "table"), E("{gripper}", "{object}")),
                 postconditions=(C("object_held_by_gripper", ("object", "gripper"), "{object} is held"),),
                 retries=0)


@skill(GRAB)
def plan_snatch(b) -> Motion:
    b.gripper = "right gripper"
    return pick_motion(b.world, "right", b.obj)
'''


def test_a_mismatch_between_effects_and_perception_is_reported(tmp_path, monkeypatch, caplog):
    (tmp_path / "wrong_effects.py").write_text(textwrap.dedent(WRONG))
    src = (load_scenario("box_sorting").model_dump(mode="json"))
    monkeypatch.syspath_prepend(str(tmp_path))
    from executive.scenario import Scenario
    scenario = Scenario.model_validate({**src, "verbs": ["pick up", "put", "snatch", "done"],
                                        "domain": "wrong_effects", "name": "box_sorting"})
    with World(scenario) as world, caplog.at_level("WARNING", logger="executive.skills"):
        run = SkillRun(world, parse("snatch red box", scenario.lexicon()))
        assert run.run() == "success", run.reason
        assert run.surprises == ["expected red box = table, perceived right gripper"]
        assert "snatch red box: expected red box = table, perceived right gripper" in caplog.text


def test_the_teaching_session_reports_the_surprise_with_the_step(tmp_path, monkeypatch):
    (tmp_path / "wrong_effects.py").write_text(textwrap.dedent(WRONG))
    monkeypatch.syspath_prepend(str(tmp_path))
    from executive.scenario import Scenario
    from executive.session.teaching import TeachingSession
    src = load_scenario("box_sorting").model_dump(mode="json")
    scenario = Scenario.model_validate({**src, "verbs": ["pick up", "put", "snatch", "done"], "domain": "wrong_effects"})
    with World(scenario) as world:
        session = TeachingSession(world, None, task="box_sorting", instructor="t", scenario="box_sorting")
        session.start()
        normal = session.command("pick up green box")
        assert normal.status == "success" and normal.surprises == ()
        odd = session.command("snatch red box")
        assert odd.status == "success" and odd.surprises == ("expected red box = table, perceived right gripper",)
