"""Page tests: a real daemon process, a real page server process, real headless Chromium (Playwright)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest


sys.path.insert(0, str(Path(__file__).parent.parent / "daemon"))  # DaemonProcess, free_endpoint


@pytest.fixture
def robot(tmp_path):
    """A Hanoi daemon (fast motion, library in tmp_path / "lib") and its page server."""
    from gui_helpers import robot_and_page
    with robot_and_page(tmp_path / "lib") as pair:
        yield pair
