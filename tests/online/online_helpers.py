"""What the on-line learning tests share besides the daemon tests' helpers."""

import subprocess
import sys


def executive(lib, *args):
    """`python -m executive --library LIB ARGS…`, its output captured (the real CLI)."""
    return subprocess.run([sys.executable, "-m", "executive", "--library", str(lib), *args],
                          capture_output=True, text=True, timeout=600)
