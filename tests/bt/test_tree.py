"""The behaviour tree, tick by tick: statuses after each tick, pre-emption, the pause guard."""

import pytest
from py_trees.common import Status

from executive.bt.tree import Runner
from executive.hw.world import World
from executive.language import parse
from executive.scenario import load_scenario


@pytest.fixture
def world():
    with World(load_scenario("hanoi")) as w:
        yield w


def leaf(runner, verb):
    return next(n for n in runner.root.iterate() if n.name == verb and n.__class__.__name__ == "SkillLeaf")


def test_idle_tree_waits_for_an_instruction(world):
    r = Runner(world)
    for _ in range(3):
        assert r.tick() == Status.RUNNING
        assert r.source.status == Status.RUNNING and not r.busy()


def test_move_to_runs_over_several_ticks_then_succeeds(world):
    r = Runner(world, slices_per_tick=1)
    r.submit(parse("move to blue disk", world.scenario.lexicon()))
    statuses = []
    for _ in range(50):
        r.tick()
        statuses.append(leaf(r, "move to").status)
        if r.step_done():
            break
    assert statuses[0] == Status.RUNNING and statuses[-1] == Status.SUCCESS
    assert statuses.count(Status.RUNNING) >= 5  # the base moves a slice per tick: update() never blocks
    assert r.outcome().status == "success"
    assert leaf(r, "pick up").status == Status.INVALID  # other branches never ran


def test_refused_command_fails_the_branch_without_running(world):
    r = Runner(world)
    out = r.execute(parse("pick up blue disk", world.scenario.lexicon()))
    assert out.status == "refused" and "move to blue disk" in out.reason
    assert leaf(r, "pick up").status == Status.FAILURE


def test_pause_guard_halts_running_leaf_and_motion_stops(world):
    r = Runner(world, slices_per_tick=1)
    lex = world.scenario.lexicon()
    r.execute(parse("move to blue disk", lex))
    r.submit(parse("pick up blue disk", lex))
    r.tick()
    r.tick()
    pick = leaf(r, "pick up")
    assert pick.status == Status.RUNNING
    r.pause()
    r.tick()
    assert pick.status == Status.INVALID  # terminate(INVALID) ran
    assert pick.run.reason == "halted" and r.outcome().reason == "halted"
    q = world.robot.arm_q("right").copy()
    for _ in range(5):
        r.tick()
    assert (world.robot.arm_q("right") == q).all()  # motion stopped
    r.resume()
    assert r.execute(parse("pick up blue disk", lex)).status == "success"


def test_show_tree_lists_one_branch_per_verb(world):
    text = Runner(world).show()
    for name in ("Not paused?", "Next instruction", "Dispatch", "move to", "pick up", "put", "done"):
        assert name in text
