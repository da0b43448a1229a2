"""The on-line learning tests drive the real daemon with the daemon tests' helpers."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "daemon"))

from studies.hanoi_instructions import study_script_lines  # noqa: E402


def executive(lib, *args):
    return subprocess.run([sys.executable, "-m", "executive", "--library", str(lib), *args],
                          capture_output=True, text=True, timeout=600)


@pytest.fixture(scope="session")
def taught(tmp_path_factory):
    """The 20 Hanoi study demonstrations, recorded with `demonstrate` and learned with `learn`."""
    lib = tmp_path_factory.mktemp("taught") / "lib"
    script = lib.parent / "study.jsonl"
    script.write_text("\n".join(study_script_lines()) + "\n")
    assert executive(lib, "demonstrate", "hanoi", "--script", str(script)).returncode == 0
    assert executive(lib, "learn", "hanoi").returncode == 0
    return lib


@pytest.fixture
def lib(taught, tmp_path):
    """A copy of the taught library for one test."""
    shutil.copytree(taught, tmp_path / "lib")
    return tmp_path / "lib"
