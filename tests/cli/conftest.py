import sys
from pathlib import Path

import pytest

# the real daemon as a process (DaemonProcess, free_endpoint) for the client commands' tests
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "daemon"))


@pytest.fixture
def daemon(tmp_path):
    """A hanoi daemon process on tmp_path / "lib" that a client has seen come up (a test file's own
    `daemon` fixture, where one needs another world or speed, takes precedence)."""
    from daemon_helpers import DaemonProcess
    d = DaemonProcess(tmp_path / "lib")
    d.client(60)
    yield d
    d.close()
