"""Page tests: a real daemon process, a real page server process, real headless Chromium (Playwright)."""

from __future__ import annotations

import sys
from pathlib import Path


sys.path.insert(0, str(Path(__file__).parent.parent / "daemon"))  # DaemonProcess, free_endpoint
