"""Issue 15 items 4 and 9, issue 12's error tree: what a newcomer sees of the command line.

Everything runs the real entry point (`python -m executive`) in a subprocess.
"""

import json
import re
import sqlite3
import subprocess
import sys

import pytest

from cli_helpers import executive
from daemon_helpers import free_endpoint

from executive.cli import COMMANDS
from executive.scenario import scenario_names

CLIENTS = [  # a client command line against an endpoint where nobody listens: it starts, connects, gives up
    ["interrupt", "pause"], ["correct", "move to red disk"], ["correct", "move to red disk", "--no-wait"],
    ["watch", "--count", "1"], ["teach", "move to red disk"], ["execute", "--task", "hanoi"],
]


def _available():
    proc = executive("--help")
    return [c for c in COMMANDS if re.search(rf"^\s+{c}\s", proc.stdout, re.M)]


def test_every_subcommand_has_a_one_line_description_in_help():
    proc = executive("--help")
    assert proc.returncode == 0
    listed = _available()
    assert {"run", "execute", "teach", "correct", "show", "log", "library"} <= set(listed)
    for name in listed:
        line = re.search(rf"^\s+{name}\s+(\S.*)$", proc.stdout, re.M)
        assert line and len(line.group(1)) > 10, f"{name} has no description in --help"


@pytest.mark.parametrize("command", [c for c in COMMANDS if c != "gui"])
def test_every_subcommand_help_works_and_describes_itself(command):
    proc = executive(command, "--help")
    if "invalid choice" in proc.stderr:
        pytest.skip(f"{command} is not built in this tree")
    assert proc.returncode == 0, proc.stderr
    description = re.search(r"\n\n(\S[^\n]{10,})", proc.stdout)  # the paragraph after the usage lines
    assert description and not description.group(1).startswith(("positional", "options")), proc.stdout[:400]


@pytest.mark.parametrize("command", ["run", "demonstrate", "execute", "snapshot", "skills", "teach"])
def test_scenario_argument_lists_the_known_scenarios(command):
    text = " ".join(executive(command, "--help").stdout.split())
    for name in scenario_names():
        assert name in text, (command, name)


@pytest.mark.parametrize("command, option, words", [
    ("execute", "--json", "JSON object"), ("execute", "--max-steps", "steps"), ("demonstrate", "--json", "JSON object"),
    ("run", "--robot", "l3d/NAME"), ("teach", "--robot", "l3d/NAME"), ("execute", "--robot", "l3d/NAME"),
    ("snapshot", "--width", "pixels"), ("snapshot", "--height", "pixels"), ("watch", "--json", "JSON object"),
    ("log", "--json", "JSON object"), ("correct", "--no-wait", "without following"),
])
def test_options_are_explained(command, option, words):
    text = " ".join(executive(command, "--help").stdout.split(" options: ", 1)[-1].split())
    m = re.search(r"(?:^| )" + re.escape(option) + r"(?: [A-Z_.]+)? (.*?)(?: --[a-z]|$)", text)
    assert m and words in m.group(1), (command, option, text[:600])


def test_the_cheap_scenario_list_is_the_scenario_modules():
    from executive.commands.common import known_scenarios
    assert known_scenarios() == scenario_names() and "hanoi" in known_scenarios()


def test_library_help_points_to_files_that_exist():
    from pathlib import Path
    root = Path(__file__).resolve().parents[2]
    text = executive("library", "--help").stdout
    named = re.findall(r"[\w./-]+\.md", text)
    assert named, "library --help should say where the fields are documented"
    for name in named:
        assert (root / name).exists() or (root / "docs" / name).exists(), name


def _imports(*args):
    proc = subprocess.run([sys.executable, "-X", "importtime", "-m", "executive", *args], capture_output=True,
                          text=True, timeout=120)
    return proc, {line.split("|")[-1].strip() for line in proc.stderr.splitlines() if line.startswith("import time:")}


def test_help_imports_no_simulation_and_prints_nothing_extra():
    proc, modules = _imports("--help")
    assert proc.returncode == 0
    assert "pybullet" not in modules and "executive.decision" not in modules and "numpy" not in modules
    assert "pybullet build time" not in proc.stdout + proc.stderr


@pytest.mark.parametrize("args", CLIENTS, ids=lambda a: " ".join(a))
def test_zenoh_clients_do_not_import_pybullet(args):
    proc, modules = _imports(*args, "--connect", free_endpoint(), "--timeout", "0.3")
    assert proc.returncode == 2, proc.stderr[-500:]  # nobody answered: an input error that names the fix
    assert "no daemon for robot 'pr2'" in proc.stderr
    assert "zenoh" in modules  # it did start a client
    assert "pybullet" not in modules, sorted(m for m in modules if "executive" in m)


def test_simulating_commands_do_not_print_pybullets_banner(tmp_path):
    proc = executive("snapshot", "hanoi", "--out", tmp_path / "view.png", "--width", "32", "--height", "24")
    assert proc.returncode == 0, proc.stderr
    assert "pybullet build time" not in proc.stdout + proc.stderr
    assert proc.stderr == ""


def test_input_errors_exit_2_with_what_is_valid():
    proc = executive("execute", "hanoy")
    assert proc.returncode == 2
    assert "unknown scenario 'hanoy'" in proc.stderr and "hanoi" in proc.stderr
    assert "internal error" not in proc.stderr


def _corrupt_library(tmp_path):
    """A library whose stored diagram document lost its fields (a bug elsewhere, or a damaged file)."""
    lib = tmp_path / "lib"
    from executive.memory import Library
    library = Library(lib)
    library.save_diagram("broken", json.dumps({"format": "executive.policy-part"}), kind="subtask")
    library.close()
    files = list(lib.glob("*.sqlite*")) + list(lib.glob("*.db"))
    assert files, list(lib.iterdir())
    with sqlite3.connect(files[0]) as conn:
        assert conn.execute("SELECT COUNT(*) FROM diagrams").fetchone()[0] == 1
    return lib


def test_a_bug_is_an_internal_error_not_an_input_error(tmp_path):
    lib = _corrupt_library(tmp_path)
    proc = executive("show", "broken", library=lib)
    assert proc.returncode == 1, (proc.returncode, proc.stderr)
    assert "internal error, please report it" in proc.stderr
    assert "Traceback" not in proc.stderr and "-v" in proc.stderr
    verbose = executive("-v", "show", "broken", library=lib)
    assert verbose.returncode == 1 and "Traceback (most recent call last)" in verbose.stderr
