"""Pouring tips the source over the target (issue 10, faithful behaviours): at the pour the source
stands past horizontal with its centre above the target's footprint, and it is carried as before afterwards.
The test leaves a head-camera and an observer's PNG of the moment in its tmp dir for a human look."""

from __future__ import annotations

import numpy as np
import pybullet as p
from body_helpers import session
from PIL import Image

from executive.hw.world import World
from executive.language import parse
from executive.scenario import load_scenario
from executive.skills.run import SkillRun


def _tilt_deg(orn) -> float:
    z = np.array(p.getMatrixFromQuaternion(list(orn))).reshape(3, 3)[2, 2]
    return float(np.degrees(np.arccos(np.clip(z, -1.0, 1.0))))


def _observer(world, at, path):
    view = p.computeViewMatrix(list(at + np.array([1.2, 0.6, 0.5])), list(at), [0, 0, 1], physicsClientId=world.client)
    proj = p.computeProjectionMatrixFOV(50, 4 / 3, 0.05, 8, physicsClientId=world.client)
    _, _, rgba, _, _ = p.getCameraImage(320, 240, view, proj, renderer=p.ER_TINY_RENDERER, physicsClientId=world.client)
    Image.fromarray(np.asarray(rgba, np.uint8).reshape(240, 320, 4)[:, :, :3]).save(path)


def test_pour_tips_the_source_over_the_target(tmp_path):
    with World(load_scenario("risotto")) as world:
        s = session(world, "risotto")
        for text in ["move to olive oil", "pick up olive oil", "move to sauce pan"]:
            assert s.command(text).status == "success", text
        carried = _tilt_deg(world.object_pose("olive oil")[1])
        run = SkillRun(world, parse("pour olive oil into sauce pan 2 tbsp", world.scenario.lexicon()))
        assert run.start() == "running", run.reason
        most = (0.0, None)
        while run.step() == "running":
            pos, orn = world.object_pose("olive oil")
            if _tilt_deg(orn) > most[0]:
                most = (_tilt_deg(orn), pos)
                Image.fromarray(world.robot.camera_image(320, 240)).save(tmp_path / "pour_head.png")
                _observer(world, world.object_pose("sauce pan")[0], tmp_path / "pour_observer.png")
        assert run.status == "success", run.reason
        tilt, pos = most
        assert tilt > 90.0  # past horizontal: the mouth points down into the pan
        pan = world.object_pose("sauce pan")[0]
        fx, fy = world.objects["sauce pan"].footprint
        assert abs(pos[0] - pan[0]) < fx / 2 and abs(pos[1] - pan[1]) < fy / 2
        assert abs(_tilt_deg(world.object_pose("olive oil")[1]) - carried) < 2.0  # carried as before
        assert (tmp_path / "pour_observer.png").stat().st_size > 1000
