"""--library and --seed work after the command too (`executive demonstrate hanoi --script F --library DIR`,
as a newcomer types it); found when that line answered `unrecognized arguments: --library DIR`."""

import pytest

from cli_helpers import executive, json_lines
from executive.cli import COMMANDS, build_parser

#: the smallest argument list each command parses (its required positionals and options)
REQUIRED = {"demonstrate": ["hanoi", "--script", "f.jsonl"], "learn": ["hanoi"], "execute": ["hanoi"],
            "show": ["hanoi"], "log": ["demo-000001"], "snapshot": ["hanoi", "--out", "x.png"],
            "correct": ["move to red disk"], "interrupt": ["pause"], "run": ["hanoi"],
            "replay": ["demo-000001"], "correct-at": ["exec-000001", "1", "move to red disk"],
            "secure": ["init", "dir"], "demo": ["hanoi"]}


@pytest.mark.parametrize("command", list(COMMANDS))
def test_every_command_takes_the_global_options_before_or_after_it(command):
    parser = build_parser(command)
    rest = REQUIRED.get(command, [])
    before = parser.parse_args(["--library", "/tmp/lib-a", "--seed", "7", command, *rest])
    after = parser.parse_args([command, *rest, "--library", "/tmp/lib-a", "--seed", "7"])
    assert (before.library, before.seed) == (after.library, after.seed) == ("/tmp/lib-a", 7)
    # given before only, the value before is kept (the option after the command defaults to nothing)
    kept = parser.parse_args(["--library", "/tmp/lib-b", command, *rest])
    assert kept.library == "/tmp/lib-b" and kept.seed == 0


def test_a_script_replayed_with_library_after_the_command_lands_in_that_library(tmp_path):
    script = tmp_path / "mine.jsonl"
    script.write_text('{"instructor": "me", "instructions": ["move to blue disk", "pick up blue disk"]}\n')
    lib = tmp_path / "lib"
    proc = executive("demonstrate", "hanoi", "--script", script, "--library", lib, "--json")
    assert proc.returncode == 0, proc.stderr
    listed = executive("library", "--json", "--library", lib)
    assert listed.returncode == 0, listed.stderr
    assert [(r["kind"], r["instructor"]) for r in json_lines(listed.stdout)] == [("demonstration", "me")]
    assert executive("--library", lib, "library", "--json").stdout == listed.stdout
