import sys
from pathlib import Path

# the real daemon as a process (DaemonProcess, free_endpoint) for the client commands' tests
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "daemon"))
