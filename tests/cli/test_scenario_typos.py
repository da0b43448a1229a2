"""A mistyped scenario name gets the name it was meant to be (`did you mean 'hanoi'?`), from every command
that takes SCENARIO; `executive teach hanoii` says so too instead of sending 'hanoii' to the daemon as an
instruction (it came back as "unknown verb in 'hanoii'", or, with no daemon, 10 s of waiting). Found with
`executive teach hanoii` and `executive execute Box-Sorting`."""

import pytest

from cli_helpers import executive
from executive.commands.common import known_scenarios, meant_scenario

COMMANDS = {"run": [], "demonstrate": ["--script", "none.jsonl"], "execute": [], "snapshot": ["--out", "x.png"],
            "skills": [], "teach": ["--connect", "tcp/127.0.0.1:1", "--timeout", "2"]}


def typos(name: str) -> list[str]:
    """What people type for `name`: other case, a hyphen or a space for the underscore, a letter missing,
    doubled or two swapped."""
    middle = len(name) // 2
    return [name.upper(), name.capitalize(), name.replace("_", "-"), name[:-1], name + name[-1],
            name[:middle - 1] + name[middle] + name[middle - 1] + name[middle + 1:]]


CASES = [(name, typo) for name in known_scenarios() for typo in typos(name) if typo != name]


@pytest.mark.parametrize("name, typo", CASES)
def test_every_typo_of_every_scenario_is_recognised(name, typo):
    assert meant_scenario(typo) == name


#: a process per command line costs seconds: every third case, so each command still meets several
#: scenarios and kinds of typo (the recognition itself is checked on every case above)
LINES = [(list(COMMANDS)[i % len(COMMANDS)], *CASES[i * 3 % len(CASES)]) for i in range(len(CASES) // 3)] + [
    ("teach", "hanoi", "hanoii"), ("teach", "box_sorting", "Box-Sorting")]  # the ones that found it


@pytest.mark.parametrize("command, name, typo", LINES)
def test_a_mistyped_scenario_is_refused_with_the_name_it_was_meant_to_be(command, name, typo, tmp_path):
    proc = executive(command, typo, *COMMANDS[command], library=tmp_path / "lib", timeout=60)
    assert proc.returncode == 2, (command, typo, proc.stderr)
    assert f"unknown scenario {typo!r} (did you mean {name!r}?)" in proc.stderr, proc.stderr
    assert "no daemon" not in proc.stderr and "unknown verb" not in proc.stderr


@pytest.mark.parametrize("text", ["done", "kitchen", "pick up red disk", "./my_world.toml", "a/b"])
def test_words_that_are_no_scenario_typo_get_no_suggestion(text):
    assert meant_scenario(text) is None
