"""A newcomer at the refrigerator (table setting), through a real teaching session on the real world.

Found with held-out sequences of my own: after 'open the fridge', 'move to counter' was refused as "it
lies too far back for the arms to reach" (the open door's margin touched the counter's station by a
centimetre); a put into the fridge with the left hand was refused as "robot link l_forearm_roll_link
touches refrigerator"; opening it with a cup in the right hand was refused ("put it down first") although
the left hand was free. Every refusal must say what was wrong and what would work."""

from __future__ import annotations

import re

import pytest

from executive.hw.world import World
from executive.scenario import load_scenario
from executive.session.teaching import TeachingSession

SCENARIO = load_scenario("table_setting")
KINDS = {f.name: f.kind for f in SCENARIO.fixtures}


def _session(world):
    s = TeachingSession(world, None, task="table_setting", instructor="t", scenario="table_setting")
    s.start()
    return s


def _ok(s, text):
    r = s.command(text)
    assert r.status == "success", (text, r.reason)
    return r


def test_with_the_door_open_every_place_is_reached_or_the_refusal_names_what_is_in_the_way():
    with World(SCENARIO) as world:
        s = _session(world)
        _ok(s, "move to the fridge")
        _ok(s, "open the fridge")
        at_fridge = world.snapshot()
        reached = []
        for name in sorted(SCENARIO.fixture_names):
            if KINDS[name] == "wall":
                continue
            world.restore(at_fridge)
            r = s.command(f"move to the {name}")
            if r.status == "success":
                reached.append(name)
                continue
            assert "too far back" not in (r.reason or ""), (name, r.reason)
            assert "door" in (r.reason or "") and "clos" in (r.reason or ""), (name, r.reason)
        assert "counter" in reached and "sink" in reached  # beside the open door: a step sideways does


def test_a_newcomer_carrying_a_cup_in_the_right_hand_opens_the_fridge_with_the_left_and_puts_the_cup_in():
    with World(SCENARIO) as world:
        s = _session(world)
        _ok(s, "go to the counter")
        _ok(s, "pick up cup 4 with your right hand")
        _ok(s, "go to the fridge")
        station = world.robot.base()
        _ok(s, "open the fridge")
        assert world.doors["refrigerator"].is_open()
        assert world.holder_of("cup 4") == "right" and world.held.get("left") is None  # let go of the handle
        assert max(abs(a - b) for a, b in zip(world.robot.base(), station)) < 1e-6  # back at its station
        _ok(s, "put the cup in the fridge")
        assert world.support("cup 4") == "refrigerator"
        _ok(s, "close the fridge")
        assert not world.doors["refrigerator"].is_open()


def test_opening_the_fridge_with_both_hands_full_is_refused_saying_to_put_one_down():
    with World(SCENARIO) as world:
        s = _session(world)
        _ok(s, "go to the counter")
        _ok(s, "pick up plate 4 with the right hand")
        _ok(s, "pick up cup 4 with the left hand")
        _ok(s, "go to the fridge")
        r = s.command("open the fridge")
        assert r.status == "refused"
        assert "plate 4" in r.reason and "cup 4" in r.reason and "put one of them down" in r.reason, r.reason
        assert not world.doors["refrigerator"].is_open()
        assert world.holder_of("plate 4") == "right" and world.holder_of("cup 4") == "left"


@pytest.mark.parametrize("kind", [pytest.param(k, marks=() if k == "cup" else pytest.mark.slow)
                                  for k in ("cup", "bowl", "plate", "silverware roll")])
def test_a_left_hand_put_into_the_fridge_is_refused_as_out_of_reach_saying_what_works(kind):
    with World(SCENARIO) as world:
        s = _session(world)
        _ok(s, "move to the refrigerator")
        _ok(s, "open the refrigerator")
        _ok(s, "move to the counter")
        _ok(s, f"pick up {kind} 4 with the left hand")
        _ok(s, "pick up cup 3 with the right hand" if kind != "cup" else "pick up plate 4 with the right hand")
        _ok(s, "move to the fridge")
        r = s.command(f"put {kind} 4 in the fridge")
        assert r.status == "refused"
        assert "touches" not in r.reason and "link" not in r.reason, r.reason
        assert "out of reach" in r.reason and "left arm" in r.reason
        assert f"pick up {kind} 4 with right gripper" in r.reason and re.search(r"free the right gripper", r.reason)
        assert world.holder_of(f"{kind} 4") == "left"  # nothing half-done


def test_the_right_hand_puts_into_the_fridge_after_the_newcomers_detour():
    with World(SCENARIO) as world:
        s = _session(world)
        for text in ("move to the refrigerator", "open the refrigerator", "move to counter",
                     "pick up plate 4 with right hand", "move to refrigerator", "put plate 4 in refrigerator",
                     "close the fridge door"):
            _ok(s, text)
        assert world.support("plate 4") == "refrigerator"
