"""Page tests: a real daemon process, a real page server process, real headless Chromium (Playwright)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest


sys.path.insert(0, str(Path(__file__).parent.parent / "daemon"))  # DaemonProcess, free_endpoint


@pytest.fixture
def robot(tmp_path):
    """A Hanoi daemon (fast motion, library in tmp_path / "lib") and its page server."""
    from daemon_helpers import DaemonProcess
    from gui_helpers import PageServer
    daemon = DaemonProcess(tmp_path / "lib", speed=0.0)
    server = None
    try:
        daemon.client()
        server = PageServer(daemon.endpoint)
        server.wait_ready()
        yield daemon, server
    finally:
        if server is not None:
            server.close()
        daemon.close()
