"""Scenario files: errors name the file, the field and the reason."""

import pytest

from executive.scenario import ScenarioError, load_scenario


def test_builtin_scenarios_load():
    h = load_scenario("hanoi")
    assert {o.name for o in h.objects} == {"red disk", "green disk", "blue disk"}
    assert {"left peg", "middle peg", "right peg"} <= set(h.fixture_names)
    b = load_scenario("box_sorting")
    assert set(b.goals) == {"sheet 1", "sheet 2"} and b.default_goal == "sheet 1"
    assert b.goal("sheet 1").on["red box"] == "bin A" and b.goal("sheet 1").on["yellow box"] == "bin B"


def test_bad_reference_names_file_field_reason(tmp_path):
    text = (load_scenario.__globals__["scenario_path"]("hanoi")).read_text()
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace('on = "left peg"\ncolour = "red"', 'on = "lft peg"\ncolour = "red"', 1)
                   .replace('name = "red disk"\nshape = "cylinder"\nsize = [0.085, 0.085, 0.03]\ncolour = "red"\non = "left peg"',
                            'name = "red disk"\nshape = "cylinder"\nsize = [0.085, 0.085, 0.03]\ncolour = "red"\non = "lft peg"'))
    with pytest.raises(ScenarioError) as err:
        load_scenario(str(bad))
    msg = str(err.value)
    assert str(bad) in msg and "objects[0]" in msg and "lft peg" in msg and "left peg" in msg


def test_wrong_type_and_unknown_field(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "x"\nverbs = ["fly", "done"]\ndefault_goal = "g"\nfixtures = []\nobjects = []\n'
                   '[goals.g]\n')
    with pytest.raises(ScenarioError) as err:
        load_scenario(str(bad))
    assert "verbs" in str(err.value) and "fly" in str(err.value)
    bad.write_text('name = "x"\ncolour = 3\ndefault_goal = "g"\nfixtures = []\nobjects = []\n[goals.g]\n')
    with pytest.raises(ScenarioError) as err:
        load_scenario(str(bad))
    assert "colour" in str(err.value) and "Extra inputs" in str(err.value)


def test_unknown_scenario_lists_known():
    with pytest.raises(ScenarioError) as err:
        load_scenario("atlantis")
    assert "hanoi" in str(err.value) and "box_sorting" in str(err.value)
