"""`--gui` under a virtual display (Xvfb): the PyBullet window opens, a demonstration runs in it to
its goal through the real CLI, and the window's OpenGL renderer gives a screenshot (saved in the
test's tmp dir; the test checks it shows a scene, not a blank frame)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from PIL import Image

from tests.system_packages import ensure_debian

pytestmark = pytest.mark.slow

XVFB = ["xvfb-run", "-a", "-s", "-screen 0 1024x768x24"]


@pytest.fixture(autouse=True, scope="module")
def _xvfb():
    """xvfb-run, installed from Debian when missing (the test fails saying so if it cannot be)."""
    ensure_debian("/usr/bin/xvfb-run", "xvfb", "running PyBullet's --gui window in a test")


def _env():
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    return {**os.environ, "PYTHONPATH": os.pathsep.join([root, os.environ.get("PYTHONPATH", "")])}


def test_demonstrate_with_gui_under_xvfb(tmp_path):
    script = tmp_path / "hanoi.jsonl"
    steps = ["move to blue disk", "pick up blue disk", "move to right peg", "put blue disk on right peg"]
    script.write_text(json.dumps({"task": "hanoi", "instructor": "x", "instructions": steps}) + "\n")
    proc = subprocess.run([*XVFB, sys.executable, "-m", "executive", "--library", str(tmp_path / "lib.db"),
                           "demonstrate", "hanoi", "--gui", "--script", str(script), "--json"],
                          capture_output=True, text=True, timeout=300, env=_env())
    assert proc.returncode == 0, proc.stderr[-2000:]
    out = [json.loads(line) for line in proc.stdout.splitlines() if line.startswith("{")]
    assert out and out[0]["bad"] == 0 and out[0]["valid"] == len(steps)


def test_gui_window_screenshot_under_xvfb(tmp_path):
    shot = tmp_path / "gui.png"
    code = textwrap.dedent(f"""
        import numpy as np, pybullet as p
        from PIL import Image
        from executive.hw.world import World
        from executive.scenario import load_scenario
        from executive.session.teaching import TeachingSession
        w = World(load_scenario("hanoi"), gui=True)
        assert p.getConnectionInfo(w.client)["connectionMethod"] == p.GUI
        s = TeachingSession(w, None, task="hanoi", instructor="t", scenario="hanoi"); s.start()
        for t in ["move to blue disk", "pick up blue disk"]:
            assert s.command(t).status == "success", t
        view, proj = w.robot.camera_matrices(320, 240)
        img = p.getCameraImage(320, 240, view, proj, renderer=p.ER_BULLET_HARDWARE_OPENGL,
                               physicsClientId=w.client)[2]
        Image.fromarray(np.asarray(img, np.uint8).reshape(240, 320, 4)[:, :, :3]).save({str(shot)!r})
        w.close()
    """)
    proc = subprocess.run([*XVFB, sys.executable, "-c", code], capture_output=True, text=True, timeout=300, env=_env())
    assert proc.returncode == 0, proc.stderr[-2000:]
    img = np.asarray(Image.open(shot))
    assert img.shape == (240, 320, 3)
    assert img.std() > 20  # a rendered scene, not an empty frame
    # the table's wood fills much of the view, the blue disk is in the gripper above the pegs
    wood = (img[:, :, 0] > 100) & (img[:, :, 0] > img[:, :, 2] + 30)
    assert wood.mean() > 0.2
