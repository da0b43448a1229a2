"""Recovery and the issue's failing sequences (issue 10, acceptance 2), on the real simulator.

Before planning and recovery, `move to stove` + `turn on stove` stopped the arm in contact with the
spoon and every later motion failed; `pick up chives` after `put knife down` swept the chives
through the knife. Both sequences must now succeed, a contact seeded mid-motion must back the robot
out to a free configuration with a `failed` reason, and the next command must work.
"""

from __future__ import annotations

import numpy as np
import pytest
from body_helpers import natural_risotto, penetrations, session

from executive.hw import planning
from executive.hw.perception import perceive
from executive.hw.world import World
from executive.language import parse
from executive.scenario import load_scenario
from executive.skills.run import SkillRun


@pytest.fixture
def kitchen():
    with World(load_scenario("risotto")) as w:
        yield w


def run_all(s, script):
    return [(t, s.command(t)) for t in script]


def test_turn_on_stove_right_after_moving_there(kitchen):
    s = session(kitchen, "risotto")
    results = run_all(s, ["move to stove", "turn on stove", "move to olive oil", "pick up olive oil",
                          "move to sauce pan", "pour olive oil into sauce pan 2 tbsp"])
    assert [(t, r.status, r.reason) for t, r in results if r.status != "success"] == []
    assert perceive(kitchen)["stove"] == "on"
    assert planning.contact(kitchen) is None


def test_chives_picked_after_the_knife_is_put_down(kitchen):
    s = session(kitchen, "risotto")
    script = ["move to knife", "pick up knife", "move to chives", "pick up chives", "move to cutting board",
              "put chives on cutting board", "chop chives", "put knife down", "pick up chives",
              "move to sauce pan", "pour chives into sauce pan all", "move to table", "put chives on table"]
    results = run_all(s, script)
    assert [(t, r.status, r.reason) for t, r in results if r.status != "success"] == []
    assert kitchen.support("knife") in ("cutting board", "table")
    assert planning.contact(kitchen) is None


@pytest.mark.slow
def test_natural_risotto_reaches_the_goal_with_no_bad_command(kitchen):
    s = session(kitchen, "risotto")
    results = run_all(s, natural_risotto())
    bad = [(t, r.status, r.reason) for t, r in results if r.status != "success"]
    assert bad == []
    assert kitchen.goal_unmet() == []


def _palm(world, arm):
    link = world.robot.link_index[f"{arm[0]}_wrist_roll_link"]
    return np.array(world.robot._link_frame(link)[0])


def _tool_track(world, text):
    """The right and left palm positions after each slice of `text`, run on a snapshot."""
    snap = world.snapshot()
    run = SkillRun(world, parse(text, world.scenario.lexicon()))
    assert run.start() == "running", run.reason
    track = []
    while run.step() == "running":
        track.append({a: _palm(world, a) for a in world.robot.ARMS})
    assert run.status == "success", run.reason
    arm = run.bound.gripper.split()[0]
    world.restore(snap)
    return track, arm


@pytest.mark.parametrize("text", ["pick up olive oil", "put olive oil on table"])
def test_contact_seeded_mid_motion_backs_out(kitchen, text):
    s = session(kitchen, "risotto")
    before = ["move to olive oil"] + (["pick up olive oil"] if text.startswith("put") else [])
    assert all(r.status == "success" for _, r in run_all(s, before))
    track, arm = _tool_track(kitchen, text)
    # a slice where the hand moves on, and a point at least 10 cm further along its path
    k, j = next((i, m) for i in range(len(track) // 4, len(track) - 2)
                if np.linalg.norm(track[i + 1][arm] - track[i][arm]) > 0.005
                for m in range(i + 1, len(track)) if np.linalg.norm(track[m][arm] - track[i][arm]) >= 0.1)
    run = SkillRun(kitchen, parse(text, kitchen.scenario.lexicon()))
    assert run.start() == "running"
    for _ in range(k + 1):
        assert run.step() == "running"
    # the spoon appears in the path of the wrist (not where the robot is now)
    ahead = track[j][arm]
    kitchen.set_object_pose("spoon", ahead, (0, 0, 0, 1))
    assert "spoon" not in (planning.contact(kitchen) or "")
    while run.step() == "running":
        pass
    assert run.status == "failed", run.reason
    assert "collision" in run.reason and "spoon" in run.reason and "backed out" in run.reason
    assert run.motion.backed_out
    # the world is not left interpenetrating, and the wrist stopped short of the spoon
    assert penetrations(kitchen, {frozenset(("gripper", "olive oil")), frozenset(("olive oil", "table"))}) == []
    assert "spoon" not in (planning.contact(kitchen) or "")
    assert float(np.linalg.norm(_palm(kitchen, arm) - ahead)) > 0.02
    # the next command plans from there and succeeds
    nxt = s.command("move to stove")
    assert nxt.status == "success", nxt.reason
    assert planning.contact(kitchen) is None
