"""The wheel carries what the product needs at run time: the scenarios, py.typed, the page's assets.

Issue 12: `pip install .` used to give a wheel without the scenarios (`skills hanoi` listed none,
`demo hanoi` crashed). This test builds the wheel from a copy of the source (a real isolated
`pip wheel` build, so nothing is written into the working tree), reads its file list, then installs
it with `pip install --no-deps --target DIR` and runs the CLI with only DIR on PYTHONPATH and a
working directory outside the repository.

Why `--target` and not a fresh venv: a venv would reinstall numpy, scipy, pybullet and Zenoh (about
a minute and ~300 MB per run) only to prove what the system copies already prove; what can go wrong
in packaging is *our* files, and a `--target` copy is a real, non-editable installed copy of them
(the import is checked to come from DIR, not from the source tree or an editable install). The full
clean-venv `executive demo hanoi` is run by hand for the release (docs/architecture.md, "Three rings").
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ("box_sorting", "hanoi", "risotto", "table_setting")

pytestmark = pytest.mark.slow


def _data_files_in_source() -> set[str]:
    """Every non-Python file of the product package (scenarios, py.typed, page assets), as wheel paths."""
    out = set()
    for p in (ROOT / "executive").rglob("*"):
        if p.is_file() and p.suffix not in (".py", ".pyc") and "__pycache__" not in p.parts:
            out.add(p.relative_to(ROOT).as_posix())
    return out


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    src = tmp_path_factory.mktemp("src")
    shutil.copytree(ROOT / "executive", src / "executive",
                    ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"))
    for name in ("pyproject.toml", "README.md"):
        shutil.copy2(ROOT / name, src / name)
    out = tmp_path_factory.mktemp("wheel")
    proc = subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", str(src), "-w", str(out)],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    (whl,) = out.glob("executive-*.whl")
    return whl


def test_wheel_contains_scenarios_py_typed_and_every_data_file(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    for s in SCENARIOS:
        assert f"executive/scenarios/{s}.toml" in names
    assert "executive/py.typed" in names
    missing = _data_files_in_source() - names  # e.g. executive/gui/static/** once the page has assets
    assert not missing, f"in the source but not in the wheel: {sorted(missing)}"
    assert not any(n.startswith(("studies/", "tests/", "bench/")) for n in names), "studies/tests/bench are not the product"


def test_installed_copy_finds_its_scenarios(wheel, tmp_path):
    target = tmp_path / "site"
    proc = subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--target", str(target), str(wheel)],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    elsewhere = tmp_path / "cwd"
    elsewhere.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "EXECUTIVE_SCENARIOS")}
    env["PYTHONPATH"] = str(target)

    def run(*args: str) -> subprocess.CompletedProcess:
        return subprocess.run([sys.executable, *args], cwd=elsewhere, env=env, capture_output=True, text=True, timeout=120)

    where = run("-c", "import executive; print(executive.__file__)")
    assert where.returncode == 0, where.stderr
    assert Path(where.stdout.strip()).is_relative_to(target), f"imported from {where.stdout.strip()}, not the installed copy"

    for s in SCENARIOS:
        listed = run("-m", "executive", "skills", s)
        assert listed.returncode == 0, f"skills {s}: {listed.stderr}"
        assert "move to" in listed.stdout or "pick up" in listed.stdout, listed.stdout

    unknown = run("-m", "executive", "skills", "no_such_world")
    assert unknown.returncode != 0
    assert "known scenarios: " + ", ".join(SCENARIOS) in unknown.stderr + unknown.stdout
