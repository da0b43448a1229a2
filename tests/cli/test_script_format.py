"""Instruction scripts as a newcomer writes them (PROTOCOL.md's format, held-out demonstrations of my own):
comments, blank lines, odd spacing and capitals, one demonstration over several lines, a mistake and its
undo — and the mistakes in the file itself, each refused naming the line, the field and the valid form.

Found replaying my own scripts: PROTOCOL.md's own example (printed over two lines) was refused as
"invalid JSON: Expecting property name enclosed in double quotes at column 77"; `"instructor": "a/b"`,
`"instructor": ""` and `"task": ""` were recorded (names the protocol refuses; the blank task silently
became the scenario's); `"finish": "yes"` passed as true; an unknown fixture in `initial` named no line."""

from __future__ import annotations

import json

import pytest
from hypothesis import given, settings, strategies as st

from cli_helpers import executive, json_lines
from executive.session.script import ScriptError, read_script

#: PROTOCOL.md's example, as printed there (two lines)
PROTOCOL_EXAMPLE = """\
{"task": "hanoi", "instructor": "p07", "initial": {"blue disk": "left peg"},
 "instructions": ["move to blue disk", "pick up blue disk", "move to right peg", "put blue disk on right peg"]}
"""

HANOI_HELD_OUT = """\
# my own Hanoi demonstrations (not the study's)

   {"task": "hanoi",   "instructor": "Newbie1",
    "instructions": ["Move to the Blue Disk.", "PICK UP BLUE DISK", "move   to right peg",
                     "put blue disk on right peg", "move to green disk", "pick up green disk",
                     "move to middle peg", "put green disk on middle peg", "move to blue disk",
                     "pick up the blue disk", "move to middle peg", "put blue disk on middle peg",
                     "move to red disk", "pick up red disk", "move to right peg", "put red disk on right peg",
                     "move to blue disk", "pick up blue disk", "move to left peg", "put blue disk on left peg",
                     "move to green disk", "pick up green disk", "move to right peg",
                     "put green disk on right peg", "move to blue disk", "pick up blue disk",
                     "move to right peg", "put blue disk on right peg"]}

# green on the middle peg, blue on the right; a mistake (green is not where the robot is) and undos
{"task":"hanoi","instructor":"newbie2","initial":{"green disk":"middle peg","blue disk":"right peg"},"instructions":["move to red disk","pick up green disk","move to blue disk","undo","pick up red disk","move to left peg","undo","move to middle peg","put red disk on middle peg"]}
"""

BOX_HELD_OUT = """\
# box sorting by kit sheet 2, both hands
{"task": "box_sorting", "instructor": "Kim", "goal": "sheet 2",
 "instructions": ["Pick up the Turquoise box with left gripper", "pick up red box with right gripper",
                  "put turquoise box in bin A", "put red box in bin A", "pick up yellow box",
                  "put the yellow box into bin A", "grab purple box", "put purple box in bin B",
                  "pick up green box", "put green box on bin B", "put green box in bin B",
                  "pick up blue box", "put blue box in bin B"]}
  # sheet 1: nothing held yet (a bad command), an undo, three picks with two hands (another)
{"task":"box_sorting","instructor":"lee","instructions":["put red box in bin A","pick up red box","put red box in bin B","undo","put red box in bin A","pick up green box","pick up blue box","pick up yellow box","put green box in bin A","put blue box in bin A","pick up yellow box","put yellow box in bin B","pick up purple box","pick up turquoise box","put purple box in bin B","put turquoise box in bin B"]}
"""


def _summary(row: dict) -> tuple:
    return row["instructor"], row["instructions"], row["valid"], row["bad"], row["undo"], row["goal_reached"]


def test_the_protocol_example_as_printed_is_one_demonstration(tmp_path):
    script = tmp_path / "example.jsonl"
    script.write_text(PROTOCOL_EXAMPLE)
    proc = executive("demonstrate", "hanoi", "--script", script, "--json", library=tmp_path / "lib")
    assert proc.returncode == 0, proc.stderr
    assert [_summary(r) for r in json_lines(proc.stdout)] == [("p07", 4, 4, 0, 0, False)]


@pytest.mark.slow  # demonstrate, learn and execute: three processes each
@pytest.mark.parametrize("scenario, text, expected, runner", [
    ("hanoi", HANOI_HELD_OUT, [("Newbie1", 28, 28, 0, 0, True), ("newbie2", 7, 5, 2, 2, False)], "Newbie1"),
    ("box_sorting", BOX_HELD_OUT, [("Kim", 13, 12, 1, 0, True), ("lee", 15, 13, 2, 1, True)], "lee"),
])
def test_held_out_scripts_replay_as_written(tmp_path, scenario, text, expected, runner):
    script = tmp_path / "mine.jsonl"
    script.write_text(text)
    lib = tmp_path / "lib"
    proc = executive("demonstrate", scenario, "--script", script, "--json", library=lib)
    assert proc.returncode == 0, proc.stderr
    assert [_summary(r) for r in json_lines(proc.stdout)] == expected
    learned = executive("learn", scenario, library=lib)
    assert learned.returncode == 0, learned.stderr
    run = executive("execute", scenario, "--instructor", runner, "--json", library=lib)  # (sheet 1: lee's)
    assert json.loads(run.stdout)["goal_reached"] is True, run.stdout


#: (script text, the words the refusal must contain besides the file and line)
MISTAKES = [
    ("{'task': 'hanoi', 'instructions': ['move to blue disk']}", ["invalid JSON", "double quotes"]),
    ('{"task": "hanoi", "instructions": ["move to blue disk",]}', ["invalid JSON", "trailing commas"]),
    ('{"task": "hanoi", "instructions": ["move to blue disk"],}', ["invalid JSON", "trailing commas"]),
    ('{"task": "hanoi", "instructions": "move to blue disk"}', ["instructions", "a list of instruction texts"]),
    ('{"task": "hanoi", "Instructions": ["move to blue disk"]}', ["unknown field 'Instructions'",
                                                                  "did you mean 'instructions'"]),
    ('{"instructor": "", "instructions": ["move to blue disk"]}', ["instructor", "non-empty"]),
    ('{"instructor": "a/b", "instructions": ["move to blue disk"]}', ["instructor", "'/'"]),
    ('{"instructor": "p\\u0007", "instructions": []}', ["instructor", "control character"]),
    ('{"task": " ", "instructions": ["move to blue disk"]}', ["task", "empty or blank", "leave it out"]),
    ('{"instructions": ["move to blue disk", "  "]}', ["instruction 2 is empty or blank"]),
    ('{"instructions": [5]}', ["instructions.0", "valid string", "int 5"]),
    ('{"instructions": ["move to blue disk"], "finish": "yes"}', ["finish", "valid boolean", "true"]),
    ('{"instructions": [], "initial": {"blue disk": 2}}', ["initial.blue disk", "valid string"]),
    ('["move to blue disk"]', ["must be a JSON object"]),
]


@pytest.mark.parametrize("text, words", MISTAKES, ids=[m[0][:40] for m in MISTAKES])
def test_a_mistake_in_the_script_names_its_line_and_what_is_valid(tmp_path, text, words):
    script = tmp_path / "s.jsonl"
    script.write_text(f"# a comment\n\n{text}\n")
    [(number, error)] = list(read_script(script))
    assert number == 3 and isinstance(error, ScriptError), error
    assert str(error).startswith(f"{script}:3: "), error
    for word in words:
        assert word in str(error), (word, str(error))


def test_a_script_mistake_is_an_input_error_naming_the_line(tmp_path):
    script = tmp_path / "s.jsonl"
    script.write_text('\n{"instructions": ["move to blue disk"]}\n'
                      '{"instructions": ["move to blue disk"], "initial": {"blue disk": "mid peg"}}\n')
    proc = executive("demonstrate", "hanoi", "--script", script, library=tmp_path / "lib")
    assert proc.returncode == 2, proc.stderr
    assert f"{script}:3: initial: 'blue disk' cannot start on 'mid peg'" in proc.stderr, proc.stderr
    assert "middle peg" in proc.stderr


# ---- generated layouts ------------------------------------------------------------------------------

HANOI_WORDS = ["move to blue disk", "Pick up the blue disk.", "undo", "PUT BLUE DISK ON RIGHT PEG", "done",
               "move   to right peg", "pick up red disk"]
lines = st.fixed_dictionaries(
    {"instructions": st.lists(st.sampled_from(HANOI_WORDS), max_size=6)},
    optional={"task": st.sampled_from(["hanoi", "my hanoi"]),
              "instructor": st.from_regex(r"[A-Za-z0-9][A-Za-z0-9 _.-]{0,10}[A-Za-z0-9]", fullmatch=True),
              "initial": st.dictionaries(st.sampled_from(["red disk", "green disk", "blue disk"]),
                                         st.sampled_from(["left peg", "middle peg", "right peg"]), max_size=3),
              "finish": st.booleans(), "keywords": st.lists(st.sampled_from(["toy", "stacking"]), max_size=2,
                                                             unique=True)})


@st.composite
def layouts(draw, obj):
    """One object written out as people do: on one line, indented over several, broken after commas,
    with comment and blank lines around it (never inside a string)."""
    style = draw(st.sampled_from(["line", "indent", "broken"]))
    if style == "line":
        text = json.dumps(obj, separators=draw(st.sampled_from([(",", ":"), (", ", ": "), (" ,  ", " :  ")])))
    elif style == "indent":
        text = json.dumps(obj, indent=draw(st.integers(1, 4)))
    else:
        text = json.dumps(obj).replace(", ", ",\n   ")
    before = draw(st.sampled_from(["", "\n", "# my demo\n", "  # indented comment\n\n"]))
    return before + draw(st.sampled_from(["", "  ", "\t"])) + text + "\n"


@settings(max_examples=80)
@given(data=st.data(), objs=st.lists(lines, min_size=1, max_size=4))
def test_every_layout_of_a_script_reads_back_the_same_demonstrations(tmp_path_factory, data, objs):
    text = "".join(data.draw(layouts(o)) for o in objs)
    path = tmp_path_factory.mktemp("layout") / "s.jsonl"
    path.write_text(text)
    read = list(read_script(path))
    assert all(not isinstance(line, ScriptError) for _, line in read), (text, read)
    assert [line.model_dump(exclude_unset=True) for _, line in read] == objs, text
    # each demonstration is reported at the line where its object opens
    opening = [i for i, row in enumerate(text.splitlines(), 1) if row.lstrip().startswith("{")]
    assert [n for n, _ in read] == opening
