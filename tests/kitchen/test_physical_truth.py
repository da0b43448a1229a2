"""Issue 5 acceptance 4: what perception and the goal say matches the simulated bodies and amounts."""

import math

import pybullet as p

from executive.domains.kitchen import state as K
from executive.hw.perception import perceive

from kitchen_helpers import run_script


def in_frame(world, point, fixture):
    """(forward, left) of a world point in a fixture's frame, from the fixture's centre."""
    fb = world.fixtures[fixture]
    yaw = fb.spec.yaw
    dx, dy = point[0] - fb.spec.position[0], point[1] - fb.spec.position[1]
    return dx * math.cos(yaw) + dy * math.sin(yaw), -dx * math.sin(yaw) + dy * math.cos(yaw)


def test_put_left_of_a_plate_lands_on_the_mat_left_of_it_not_touching(dining):
    script = ["move to plate 4", "pick up plate 4", "move to bowl 4", "pick up bowl 4", "move to placemat 4",
              "put plate 4 on placemat 4", "put bowl 4 left of plate 4"]
    session, results = run_script(dining, script, "table_setting")
    assert all(r.status == "success" for r in results), [(r.text, r.reason) for r in results]
    mat = dining.fixtures["placemat 4"]
    bowl, plate = dining.object_pose("bowl 4")[0], dining.object_pose("plate 4")[0]
    bowl_spec = dining.objects["bowl 4"].spec
    # on the mat: inside its outline, bottom on its top
    fwd, left = in_frame(dining, bowl, "placemat 4")
    assert abs(fwd) + bowl_spec.size[0] / 2 <= mat.half_x + 1e-6 and abs(left) + bowl_spec.size[1] / 2 <= mat.half_y + 1e-6
    assert abs((bowl[2] - bowl_spec.size[2] / 2) - mat.top) < 0.003
    # left of the plate in the mat's frame (the mat faces -x: its left is world -y)
    pf, pl = in_frame(dining, plate, "placemat 4")
    assert left - pl > (bowl_spec.size[1] + dining.objects["plate 4"].spec.size[1]) / 2 and abs(fwd - pf) < 0.02
    assert bowl[1] < plate[1]
    # not intersecting
    gap = p.getClosestPoints(dining.objects["bowl 4"].body, dining.objects["plate 4"].body, 0.05,
                             physicsClientId=dining.client)
    assert gap and min(c[8] for c in gap) > 0.005
    assert dining.support("bowl 4") == "placemat 4" and perceive(dining)["bowl 4 layout"] == "left of plate 4"


def test_pour_moves_exactly_the_amount(kitchen):
    script = ["move to chicken broth", "pick up chicken broth", "move to sauce pan"]
    session, results = run_script(kitchen, script, "risotto")
    assert all(r.status == "success" for r in results)
    src0, dst0 = K.amount(kitchen, "chicken broth", "chicken broth"), K.amount(kitchen, "sauce pan", "chicken broth")
    assert session.command("pour chicken broth into sauce pan 1/2 cup").status == "success"
    src1, dst1 = K.amount(kitchen, "chicken broth", "chicken broth"), K.amount(kitchen, "sauce pan", "chicken broth")
    assert src0 - src1 == dst1 - dst0 == 8  # tablespoons
    assert session.command("pour chicken broth into sauce pan all").status == "success"
    assert K.amount(kitchen, "chicken broth", "chicken broth") == 0
    assert K.amount(kitchen, "sauce pan", "chicken broth") == 64
    state = perceive(kitchen)
    assert state["sauce pan chicken broth"] == "4 cup" and state["stirred since last addition"] is False
    r = session.command("pour chicken broth into sauce pan 1 tbsp")
    assert r.status == "refused" and "chicken broth is empty" in r.reason
    # the source was held over the pan while pouring and came back: it is still in the gripper
    assert kitchen.holder_of("chicken broth") is not None


def test_stove_holds_what_physically_rests_on_it(kitchen):
    session, results = run_script(kitchen, ["move to sauce pan", "pick up sauce pan"], "risotto")
    assert all(r.status == "success" for r in results)
    assert perceive(kitchen)["stove holds"] == "spoon"
    assert session.command("put sauce pan on stove").status == "success"
    assert perceive(kitchen)["stove holds"] == "sauce pan, spoon"
    assert kitchen.support("sauce pan") == "stove"
