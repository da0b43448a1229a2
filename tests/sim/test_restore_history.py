"""Regression: a world restored to a snapshot settles exactly like a freshly built one.

Bug: Bullet's contact manifolds outlived `World.restore`, and their accumulated impulses warm-started
the next settle; a daemon that reuses one world (restoring a pristine snapshot at each start) then
recorded poses up to ~1 mm away from what a fresh world (a replay) gives, and replay reported it.
"""

import json

from executive.hw.world import World
from executive.language import parse
from executive.skills.run import SkillRun
from studies.hanoi_instructions import study_script_lines


def _teach(world, line):
    for text in line["instructions"]:
        assert SkillRun(world, parse(text)).run() == "success", text
    return world.poses()


def test_bug_restored_world_settles_like_a_fresh_one(hanoi):
    lines = [json.loads(x) for x in study_script_lines()]
    first, later = lines[0], lines[6]
    with World(hanoi, initial=later.get("initial")) as fresh:
        pristine = fresh.snapshot()
        expected = _teach(fresh, later)
    with World(hanoi, initial=first.get("initial")) as reused:
        _teach(reused, first)
        reused.restore(pristine)
        got = _teach(reused, later)
    worst = max(abs(a - b) for k in expected for a, b in zip(expected[k][0] + expected[k][1], got[k][0] + got[k][1]))
    assert worst == 0.0, f"a restored world settled {worst:.2e} m/rad away from a fresh one"
