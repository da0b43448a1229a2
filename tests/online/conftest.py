"""The on-line learning tests drive the real daemon with the daemon tests' helpers."""

import shutil
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "daemon"))


@pytest.fixture
def lib(taught, tmp_path):
    """A copy of the taught library for one test."""
    shutil.copytree(taught, tmp_path / "lib")
    return tmp_path / "lib"
