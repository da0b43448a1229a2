"""Regression (bug: a daemon killed with SIGKILL left its `run --gui` page server running, holding the port
and showing a page for a robot that was gone; a new `run --gui` on that port then failed): the page
server started by `run --gui` stops by itself once the daemon that started it is gone."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

from daemon_helpers import free_endpoint
from gui_helpers import free_port, health

pytestmark = [pytest.mark.daemon, pytest.mark.slow]


def test_page_server_goes_when_its_daemon_is_killed(tmp_path):
    port, endpoint = free_port(), free_endpoint()
    url = f"http://127.0.0.1:{port}/"
    err = open(tmp_path / "stderr.txt", "w")  # not a pipe: an orphaned child would hold it open
    proc = subprocess.Popen([sys.executable, "-m", "executive", "--library", str(tmp_path / "lib"), "run", "hanoi",
                             "--gui", "--gui-port", str(port), "--listen", endpoint, "--no-camera", "--quiet"],
                            stdout=subprocess.DEVNULL, stderr=err)
    children: list[int] = []
    try:
        deadline = time.monotonic() + 60
        while not ((h := health(url)) and h["alive"]):
            assert proc.poll() is None, (tmp_path / "stderr.txt").read_text()
            assert time.monotonic() < deadline, f"the page never saw the daemon: {h}"
            time.sleep(0.2)
        children = [int(c) for c in open(f"/proc/{proc.pid}/task/{proc.pid}/children").read().split()]
        assert children, "run --gui started no page server"
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=30)
        deadline = time.monotonic() + 20
        while (h := health(url)) is not None:
            assert time.monotonic() < deadline, f"the page server outlived its SIGKILLed daemon by 20 s: {h}"
            time.sleep(0.2)
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.wait(timeout=30)
        for pid in children:  # whatever outlived the daemon (the bug) must not outlive the test
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        err.close()
