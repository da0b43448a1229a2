"""The README's example command lines are real: each one parses with the command line it documents."""

import re
import shlex
from pathlib import Path

import pytest

from executive.cli import build_parser

README = (Path(__file__).resolve().parents[2] / "README.md").read_text()


def _examples():
    out = []
    for block in re.findall(r"```bash\n(.*?)```", README, re.S):
        for line in block.splitlines():
            for part in line.split("&&"):
                part = part.strip()
                if part.startswith("executive "):
                    out.append(shlex.split(part, comments=True)[1:])
    return out


EXAMPLES = _examples()


def test_the_readme_shows_the_client_commands():
    commands = {tuple(a[:1]) for a in EXAMPLES} | {tuple(a[:2]) for a in EXAMPLES}
    for expected in [("run",), ("teach",), ("correct",), ("interrupt",), ("watch",), ("demo",)]:
        assert expected in commands, expected
    assert any(a[0] == "execute" and "--connect" in a for a in EXAMPLES)


@pytest.mark.parametrize("argv", EXAMPLES, ids=" ".join)
def test_each_readme_example_parses(argv):
    args = build_parser(every=True).parse_args(argv)
    assert args.func is not None
