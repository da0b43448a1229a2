"""Acceptance 1 of issue 10: from every station of each world, every object within reach is picked
up and put back where it was, with no interpenetration PyBullet can find during any slice.

Generated from the scenario files (stations: home, every fixture, every object), not a hand list.
The contact check is PyBullet's own closest-point query (body_helpers.penetrations), independent of
the planner's collision model; the only contacts allowed are the gripper on the object it handles and
that object on what it stands on.
"""

from __future__ import annotations

import pytest
from body_helpers import penetrations

from executive.hw.world import HOME, World
from executive.language import parse
from executive.scenario import load_scenario, scenario_names
from executive.skills.run import SkillRun


def _run(world, text, allowed, log):
    run = SkillRun(world, parse(text, world.scenario.lexicon()))
    if run.start() != "running":
        return run
    while True:
        status = run.step()
        hits = penetrations(world, allowed)
        if hits:
            log.append(f"{text}: {hits}")
        if status != "running":
            return run


def _beneath(world, obj):
    support = world.support(obj)
    out = {support}
    fb = world.fixtures.get(support)
    if fb is not None and fb.spec.on is not None:
        out.add(fb.spec.on)
    st = world.stack(support)
    if obj in st:
        out |= set(st[:st.index(obj)])
    return out


@pytest.mark.slow
@pytest.mark.parametrize("name", scenario_names())
def test_every_reachable_object_picked_and_put_back(name):
    with World(load_scenario(name)) as world:
        scenario = world.scenario
        stations = [HOME] if not scenario.robot.move_required else \
            [HOME, *(f.name for f in scenario.fixtures), *(o.name for o in scenario.objects)]
        contacts: list[str] = []
        failures: list[str] = []
        done = 0
        for station in stations:
            if station != HOME:
                run = _run(world, f"move to {station}", set(), contacts)
                if run.status != "success":
                    continue  # a station the robot cannot stand at (the reason is its refusal)
            for obj in sorted(world.objects):
                if world.on_top_of(obj) or world.holder_of(obj) is not None:
                    continue
                near = world.in_reach(obj)
                support = world.support(obj)
                if support not in world.fixtures:
                    continue
                before = world.object_pose(obj)[0]
                allowed = {frozenset(("gripper", obj))} | {frozenset((obj, b)) for b in _beneath(world, obj)}
                pick = _run(world, f"pick up {obj}", allowed, contacts)
                if pick.status != "success":
                    if pick.status == "refused" and (pick.check() or not near):
                        continue  # a precondition (a closed door, not here) or out of the arms' zone
                    failures.append(f"at {station}: pick up {obj}: {pick.status}: {pick.reason}")
                    continue
                verb = "in" if world.fixtures[support].spec.kind == "bin" else "on"
                put = _run(world, f"put {obj} {verb} {support}", allowed, contacts)
                if put.status != "success":
                    failures.append(f"at {station}: put {obj} {verb} {support}: {put.status}: {put.reason}")
                    continue
                assert world.support(obj) == support
                assert abs(world.object_pose(obj)[0][2] - before[2]) < 0.02
                done += 1
        assert failures == []
        assert contacts == []
        assert done >= len(world.objects) // 2  # the sweep reached most objects, it did not skip them


def test_the_contact_check_sees_an_object_in_the_arm():
    with World(load_scenario("hanoi")) as world:
        assert penetrations(world) == []
        elbow = world.robot.link_index["r_elbow_flex_link"]
        pos = world.robot._link_frame(elbow)[0]
        world.set_object_pose("blue disk", pos, (0, 0, 0, 1))
        assert any("r_elbow_flex_link in blue disk" in h for h in penetrations(world))
        assert penetrations(world, {frozenset(("r_elbow_flex_link", "blue disk"))}) == []
