"""Acceptance 3 of issue 10: random valid-looking instruction sequences, generated from each world's
own lexicon (its verbs, objects and fixtures), never leave the robot unable to move, never leave it
interpenetrating anything, and every refusal or failure names its reason.

Hypothesis draws the sequences (derandomized, bounded examples: the test is repeatable and its run
time bounded); each example starts from the world's initial state (a snapshot restore).
"""

from __future__ import annotations

import numpy as np
import pytest
from body_helpers import penetrations, session
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from executive.hw import planning
from executive.hw.world import World
from executive.scenario import load_scenario, scenario_names


def instructions(scenario) -> list[str]:
    """Every instruction a user could plausibly type in this world (the lexicon's combinations)."""
    objs = [o.name for o in scenario.objects]
    fixtures = [f for f in scenario.fixtures if f.kind != "wall"]
    verbs = set(scenario.verbs)
    out: list[str] = []
    if "move to" in verbs:
        out += [f"move to {n}" for n in [*objs, *(f.name for f in fixtures)]]
    if "pick up" in verbs:
        out += [f"pick up {o}" for o in objs]
    if "put" in verbs:
        out += [f"put {o} down" for o in objs]
        out += [f"put {o} {f.accepts[0]} {f.name}" for o in objs for f in fixtures if f.accepts]
        out += [f"put {o} {side} {r}" for o in objs[:6] for r in objs[:6] if r != o for side in ("left of", "right of")]
    containers = [o.name for o in scenario.objects if o.container]
    if "pour" in verbs:
        out += [f"pour {a} into {b} {amt}" for a in containers for b in containers if a != b for amt in ("1 tbsp", "all")]
    for verb in ("stir", "chop"):
        if verb in verbs:
            out += [f"{verb} {o}" for o in objs]
    for verb in ("turn on", "turn off", "open", "close"):
        if verb in verbs:
            out += [f"{verb} {f.name}" for f in fixtures if f.kind in ("stove", "refrigerator")]
    if "wait" in verbs:
        out.append("wait 1 min")
    return sorted(set(out))


def chunks(scenario) -> st.SearchStrategy[list[str]]:
    """Pieces of what people send: a single instruction from the pool, or a short natural chunk
    (go to something and pick it up; go somewhere and put what might be held there)."""
    pool = instructions(scenario)
    objs = [o.name for o in scenario.objects]
    places = [f.name for f in scenario.fixtures if f.accepts and f.kind != "wall"]
    single = st.sampled_from(pool).map(lambda t: [t])
    if "move to" not in scenario.verbs:
        fetch = st.sampled_from(objs).map(lambda o: [f"pick up {o}"])
        deliver = st.tuples(st.sampled_from(objs), st.sampled_from(places)).map(
            lambda t: [f"put {t[0]} {scenario.fixture(t[1]).accepts[0]} {t[1]}"])
    else:
        fetch = st.sampled_from(objs).map(lambda o: [f"move to {o}", f"pick up {o}"])
        deliver = st.tuples(st.sampled_from(objs), st.sampled_from(places + objs)).map(
            lambda t: [f"move to {t[1]}", f"put {t[0]} down" if t[1] in objs
                       else f"put {t[0]} {scenario.fixture(t[1]).accepts[0]} {t[1]}"])
    return st.one_of(single, fetch, deliver)


def _can_move(world) -> str | None:
    """Why the robot could not move now (None: each arm can plan its way to the ready pose)."""
    for arm in world.robot.ARMS:
        q, home = world.robot.arm_q(arm), world.robot.home_q(arm)
        if float(np.max(np.abs(q - home))) < 1e-6:
            continue
        try:
            planning.arm_path(world, arm, q, home, what=f"the ready pose of the {arm} arm")
        except planning.NoPath as exc:
            return str(exc)
    return None


@pytest.mark.slow
@pytest.mark.parametrize("name", scenario_names())
def test_random_sequences_never_jam_the_robot(name):
    scenario = load_scenario(name)
    with World(scenario) as world:
        start = world.snapshot()

        @settings(max_examples=15, deadline=None, derandomize=True, database=None,
                  suppress_health_check=list(HealthCheck))
        @given(st.lists(chunks(scenario), min_size=2, max_size=6).map(lambda cs: [t for c in cs for t in c]))
        def check(script):
            world.restore(start)
            s = session(world, name)
            for text in script:
                result = s.command(text)
                assert result.status in ("success", "refused", "failed"), (text, result.status)
                if result.status != "success":
                    assert result.reason and result.reason.strip() and result.reason != "None", (text, result)
                assert planning.contact(world) is None, (text, planning.contact(world))
                assert penetrations(world) == [], text
                stuck = _can_move(world)
                assert stuck is None, (text, stuck)

        check()
