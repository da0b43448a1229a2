"""A box put into the wrong bin (found replaying a newcomer's box-sorting script that changed its mind:
"pick up the purple box" after "put it in bin B"). Most boxes sit snug in a bin where the fingers cannot
reach down around them; the refusal was "the bin B is in the way (the right gripper at purple box): robot
link r_gripper_l_finger_link touches bin B", which names robot links and no way out. Now it says the box
sits snug in the bin and to send 'undo', and following that advice puts the box where it belongs. Swept
over every box and both bins in the real PyBullet world."""

from __future__ import annotations

import pytest

from executive.hw.world import World
from executive.scenario import load_scenario
from executive.session.teaching import TeachingSession

pytestmark = pytest.mark.slow
SCENARIO = load_scenario("box_sorting")


@pytest.mark.parametrize("box", SCENARIO.object_names)
def test_a_box_in_the_wrong_bin_is_taken_back_as_the_refusal_says(box):
    for wrong, right in (("bin A", "bin B"), ("bin B", "bin A")):
        with World(SCENARIO) as world:
            s = TeachingSession(world, None, task="box_sorting", instructor="t", scenario="box_sorting")
            s.start()
            assert s.command(f"pick up the {box}").status == "success"
            assert s.command(f"put it in {wrong}").status == "success"
            again = s.command(f"pick up the {box}")
            if again.status == "success":  # it lay where the fingers reach: put it right directly
                assert s.command(f"put it in {right}").status == "success"
            else:
                assert again.status == "refused"
                assert f"sits snug in {wrong}" in again.reason and "'undo'" in again.reason, again.reason
                assert s.command("undo").status == "undone"
                assert world.holder_of(box) is not None
                assert s.command(f"put it in {right}").status == "success"
            assert world.support(box) == right
