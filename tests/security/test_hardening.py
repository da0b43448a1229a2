"""Issue 13, item 5: no planted robot model, no terminal tricks in names, no absurd scenario numbers."""

from __future__ import annotations

import hashlib
import math
import os
import stat
import subprocess
import sys
import tempfile
import tomllib
import unicodedata
from importlib import resources

import pytest
from hypothesis import given
from hypothesis import strategies as st
from pydantic import ValidationError

from executive.hw import pr2_model
from executive.memory import Library
from executive.scenario import Scenario, ScenarioError, load_scenario

# --- the robot model ----------------------------------------------------------------------------


def test_bug_planted_urdf_at_the_predictable_temp_path_is_not_loaded():
    """The old code loaded /tmp/executive_pr2_<hash>.urdf if it existed, whoever wrote it."""
    text = pr2_model.urdf_text()
    planted = os.path.join(tempfile.gettempdir(), f"executive_pr2_{hashlib.sha1(text.encode()).hexdigest()[:12]}.urdf")
    with open(planted, "w") as f:
        f.write('<?xml version="1.0"?><robot name="planted"></robot>')
    try:
        path = pr2_model.urdf_path()
        assert path != planted
        with open(path) as f:
            assert f.read() == text
        mode = stat.S_IMODE(os.stat(os.path.dirname(path)).st_mode)
        assert mode & 0o077 == 0, f"the model's directory is readable by others: {oct(mode)}"
    finally:
        os.remove(planted)


def test_the_private_model_file_is_written_once_per_process_and_reused():
    assert pr2_model.urdf_path() == pr2_model.urdf_path()


# --- names printed on the terminal --------------------------------------------------------------

TRICKS = ["\x1b[2J\x1b[31mred", "a\rb", "bell\x07", "rtl\u202egnp.exe", "del\x7f", "c1\x9b31m"]


@pytest.mark.parametrize("trick", TRICKS)
def test_library_and_log_print_control_characters_escaped(tmp_path, trick):
    lib = tmp_path / "lib"
    with Library(lib) as library:
        rid = library.start_record("demonstration", "hanoi", instructor=f"p01{trick}", scenario="hanoi")
        library.finish(rid)
    env = dict(os.environ)
    for args in (["library"], ["log", rid]):
        proc = subprocess.run([sys.executable, "-m", "executive", "--library", str(lib), *args],
                              capture_output=True, text=True, timeout=120, env=env)
        assert proc.returncode == 0, proc.stderr
        bad = [c for c in trick if unicodedata.category(c) in ("Cc", "Cf")]
        assert bad and not any(c in proc.stdout for c in bad), repr(proc.stdout)
        assert "p01" in proc.stdout and "\\u" in proc.stdout  # the name is shown, its tricks as escapes


# --- scenario numbers ---------------------------------------------------------------------------


def _raw(name: str) -> dict:
    return tomllib.loads(resources.files("executive").joinpath("scenarios", f"{name}.toml").read_text())


def _numeric_paths(value, path=()):
    if isinstance(value, bool):
        return
    if isinstance(value, (int, float)):
        yield path
    elif isinstance(value, dict):
        for k, v in value.items():
            yield from _numeric_paths(v, (*path, k))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from _numeric_paths(v, (*path, i))


def _replace(data, path, new):
    if not path:
        return new
    head, rest = path[0], path[1:]
    if isinstance(data, dict):
        return {**data, head: _replace(data[head], rest, new)}
    return [(_replace(v, rest, new) if i == head else v) for i, v in enumerate(data)]


WORLDS = ("hanoi", "box_sorting", "risotto", "table_setting")
PATHS = [(w, p) for w in WORLDS for p in _numeric_paths(_raw(w))]


def test_the_worlds_as_shipped_are_valid_and_have_numbers_to_break():
    assert len(PATHS) > 100
    for w in WORLDS:
        Scenario.model_validate(_raw(w))


@given(st.sampled_from(PATHS), st.sampled_from([math.nan, math.inf, -math.inf, 1e300, -1e300, 1e7]))
def test_any_number_made_absurd_is_refused_naming_it(target, value):
    world, path = target
    data = _replace(_raw(world), path, value)
    with pytest.raises(ValidationError) as err:
        Scenario.model_validate(data)
    assert "finite" in str(err.value) or "nan" in str(err.value).lower() or "infinity" in str(err.value).lower()


def test_a_scenario_file_with_nan_is_an_input_error(tmp_path):
    text = resources.files("executive").joinpath("scenarios", "hanoi.toml").read_text()
    first_number = next(p for p in _numeric_paths(_raw("hanoi")) if isinstance(p[-1], str))
    bad = text.replace(f"{first_number[-1]} = ", f"{first_number[-1]} = nan #", 1)
    f = tmp_path / "bad.toml"
    f.write_text(bad)
    with pytest.raises(ScenarioError, match="finite"):
        load_scenario(str(f))
    proc = subprocess.run([sys.executable, "-m", "executive", "skills", str(f)], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 2 and "finite" in proc.stderr, proc.stderr
