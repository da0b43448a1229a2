"""`executive run SCENARIO --gui`: the daemon serves the page too (the same `executive gui`, as a child), and a
SIGTERM still stops everything cleanly — the camera's child process must not take the daemon's signal
handling away (multiprocessing's resource tracker unblocks SIGTERM in the thread that starts it)."""

from __future__ import annotations

import signal
import subprocess
import sys
import time

import pytest

from daemon_helpers import free_endpoint
from gui_helpers import free_port, health, new_page

pytestmark = [pytest.mark.browser, pytest.mark.daemon, pytest.mark.slow]


def test_run_gui_serves_the_page_and_stops_cleanly(tmp_path, browser):
    port, endpoint = free_port(), free_endpoint()
    url = f"http://127.0.0.1:{port}/"
    proc = subprocess.Popen([sys.executable, "-m", "executive", "--library", str(tmp_path / "lib"), "run", "hanoi",
                             "--gui", "--gui-port", str(port), "--listen", endpoint],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60
        while not ((h := health(url)) and h["alive"] and h["frame"]):
            assert proc.poll() is None, proc.communicate()[1]
            assert time.monotonic() < deadline, f"the page never saw the daemon and a frame: {h}"
            time.sleep(0.2)
        page = new_page(browser, url)
        page.wait_for_function("executivePage.frames.length > 0")
        assert page.get_by_role("button", name="move to", exact=True).is_visible()
        page.context.close()
        proc.send_signal(signal.SIGTERM)
        _out, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    assert proc.returncode == 0, err
    assert "the teaching page is at" in err and "stopped cleanly" in err
    assert health(url) is None  # the page's server went with the daemon
