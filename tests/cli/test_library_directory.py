"""A `--library` directory that cannot be made (a parent that is a file, a place nothing can be created)
is the user's input error: exit 2 naming the directory and what to pass instead, from every command that
opens the library. Found with `executive --library /proc/nope show hanoi`, which was an internal error."""

import itertools

import pytest

from cli_helpers import executive
from daemon_helpers import free_endpoint

#: every command that opens the library, with arguments that get it as far as opening it
COMMANDS = [
    ["library"], ["library", "--json"], ["library", "--kind", "correction"], ["library", "stats", "hanoi"],
    ["log", "demo-000001"], ["show", "hanoi"], ["show", "hanoi", "--format", "json"],
    ["show", "hanoi", "--tree", "--format", "dot"], ["learn", "hanoi"], ["execute", "hanoi"],
    ["replay", "demo-000001"], ["correct-at", "exec-000001", "1", "move to red disk"],
    ["demonstrate", "hanoi", "--script", "SCRIPT"], ["run", "hanoi", "--listen", "ENDPOINT"],
]


def _bad_directories(tmp_path):
    a_file = tmp_path / "notes.txt"
    a_file.write_text("not a library\n")
    return [a_file / "lib", "/proc/executive-nowhere/lib", "/dev/null/lib"]


@pytest.mark.parametrize("index", range(len(COMMANDS)), ids=lambda i: " ".join(COMMANDS[i][:2]))
def test_a_library_directory_that_cannot_be_made_is_an_input_error(tmp_path, index):
    script = tmp_path / "one.jsonl"
    script.write_text('{"instructions": ["move to blue disk"]}\n')
    args = [str(script) if a == "SCRIPT" else free_endpoint() if a == "ENDPOINT" else a for a in COMMANDS[index]]
    # each command meets one of the bad directories (cycled), so every kind is met by several commands
    bad = next(itertools.islice(itertools.cycle(_bad_directories(tmp_path)), index, None))
    proc = executive(*args, library=bad, timeout=120)
    assert proc.returncode == 2, (proc.returncode, proc.stderr)
    assert "internal error" not in proc.stderr
    assert f"cannot open the library directory '{bad}'" in proc.stderr, proc.stderr
    assert "--library DIR" in proc.stderr and "EXECUTIVE_LIBRARY" in proc.stderr


def test_the_environment_variable_names_the_same_directory(tmp_path):
    proc = executive("library", env={"EXECUTIVE_LIBRARY": "/proc/executive-nowhere"})
    assert proc.returncode == 2, proc.stderr
    assert "cannot open the library directory '/proc/executive-nowhere'" in proc.stderr
