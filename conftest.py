"""Shared test configuration: markers, the fast default run, and the fixtures every folder uses.

The default `python -m pytest` is the run a developer can afford after every change: it leaves out
tests marked `slow` (over ~5 s), `daemon` (spawns an `executive run` process) and `browser` (drives
headless Chromium). `python -m pytest --full` (the README's test command and `.ci/run`, with
pytest-xdist) runs everything. An explicit `-m EXPR` replaces the default selection.
"""

from __future__ import annotations

import pytest
from hypothesis import settings

# Generated cases are derived from each test's source, not drawn at random per run: a test that
# passed once passes every time (and a failure reproduces). No deadline: the machine is shared.
settings.register_profile("executive", derandomize=True, deadline=None, print_blob=True)
settings.load_profile("executive")

HEAVY = ("slow", "daemon", "browser")


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--full", action="store_true", default=False,
                     help="run every test, including those marked slow, daemon or browser")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if config.getoption("--full") or config.getoption("markexpr"):
        return
    kept, left_out = [], []
    for item in items:
        (left_out if any(item.get_closest_marker(m) for m in HEAVY) else kept).append(item)
    if left_out:
        config.hook.pytest_deselected(items=left_out)
        items[:] = kept


def pytest_report_header(config: pytest.Config) -> str:
    if config.getoption("--full") or config.getoption("markexpr"):
        return "executive: full selection"
    return "executive: fast run (slow, daemon and browser tests left out; --full runs everything)"


def _scenario(name: str):
    from executive.scenario import load_scenario  # imported here: the fast unit tests need no simulator
    return load_scenario(name)


def _world(scenario):
    from executive.hw.world import World
    return World(scenario)


@pytest.fixture(scope="session")
def hanoi():
    return _scenario("hanoi")


@pytest.fixture(scope="session")
def box_sorting():
    return _scenario("box_sorting")


@pytest.fixture(scope="session")
def risotto():
    return _scenario("risotto")


@pytest.fixture(scope="session")
def table_setting():
    return _scenario("table_setting")


@pytest.fixture
def hanoi_world(hanoi):
    """A fresh PyBullet world of the Hanoi table, closed after the test."""
    with _world(hanoi) as w:
        yield w


@pytest.fixture
def kitchen(risotto):
    """A fresh PyBullet kitchen (risotto scenario), closed after the test."""
    with _world(risotto) as w:
        yield w


@pytest.fixture
def dining(table_setting):
    """A fresh PyBullet kitchen and dining room (table-setting scenario), closed after the test."""
    with _world(table_setting) as w:
        yield w


@pytest.fixture(scope="session")
def browser():
    """One headless Chromium (Debian's, driven by Playwright) for every page test of a worker.

    One per session, not one per test file: Playwright's sync API runs an event loop in the
    thread, so a second `sync_playwright()` beside a live one fails.
    """
    import sys
    from pathlib import Path
    sys.path.insert(0, str(Path(__file__).parent / "tests" / "gui"))
    from gui_helpers import ARTEFACTS, ensure_chromium  # installs chromium when missing, or says what to install
    from playwright.sync_api import sync_playwright

    executable = ensure_chromium()
    ARTEFACTS.mkdir(exist_ok=True)
    with sync_playwright() as pw:
        b = pw.chromium.launch(executable_path=executable, args=["--no-sandbox"])
        yield b
        b.close()


@pytest.fixture(scope="session")
def taught(tmp_path_factory):
    """A library taught the 20 Hanoi study demonstrations of section 6.1.4 through `executive
    demonstrate` and learned with `executive learn` (hanoi + fetch_put); shared, so copy it before
    changing it."""
    import subprocess
    import sys

    from executive.session.hanoi_codes import study_script_lines

    lib = tmp_path_factory.mktemp("taught") / "lib"
    script = lib.parent / "study.jsonl"
    script.write_text("\n".join(study_script_lines()) + "\n")
    for args in (["demonstrate", "hanoi", "--script", str(script)], ["learn", "hanoi"]):
        proc = subprocess.run([sys.executable, "-m", "executive", "--library", str(lib), *args],
                              capture_output=True, text=True, timeout=600)
        assert proc.returncode == 0, f"{args}: exit {proc.returncode}: {proc.stderr}"
    return lib


@pytest.fixture
def library(tmp_path):
    """A library directory that does not exist yet (the commands create it)."""
    return tmp_path / "lib"
