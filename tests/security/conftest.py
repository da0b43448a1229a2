"""Security tests drive the real daemon process (tests/daemon/daemon_helpers.py) over real Zenoh."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "daemon"))
