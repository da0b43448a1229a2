"""What a test needs beyond pip, from Debian: installed with apt-get when missing (as root), else the
test fails saying what to install. Never a skip: a skipped test reads as passed in a summary."""

from __future__ import annotations

import os
import shutil
import subprocess

_updated = False


def ensure_debian(path: str, package: str, needed_for: str) -> str:
    """`path` (a program or file that `package` installs), installing the package when it is missing."""
    global _updated
    if os.path.exists(path):
        return path
    if os.geteuid() == 0 and shutil.which("apt-get"):
        if not _updated:  # once per test process
            subprocess.run(["apt-get", "update"], check=False, capture_output=True, timeout=600)
            _updated = True
        subprocess.run(["apt-get", "install", "-y", package], check=False, capture_output=True, timeout=1800,
                       env={**os.environ, "DEBIAN_FRONTEND": "noninteractive"})
    if not os.path.exists(path):
        raise RuntimeError(f"{needed_for} needs {path} from Debian's {package}: run"
                           f" `apt-get update && apt-get install -y {package}` (as root)")
    return path
