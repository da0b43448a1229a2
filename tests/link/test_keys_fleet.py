"""The fleet's keys come from link/keys.py like every other key (they were built by hand in four places)."""

from __future__ import annotations

import pytest
from hypothesis import given, strategies as st

from executive.link.keys import ALIVE_ANY, Keys, check_robot, robot_of_alive


def test_fleet_keys_of_one_robot():
    k = Keys("pr2")
    assert k.library_index == "l3d/pr2/library/index"
    assert k.library_doc("subtask", "set place") == "l3d/pr2/library/subtask/set place"
    assert k.library_docs == "l3d/pr2/library/*/**" and k.status == "l3d/pr2/status"
    assert ALIVE_ANY == "l3d/*/alive"


@given(st.text(min_size=1, max_size=12))
def test_robot_of_alive_is_the_name_a_daemon_could_have(name):
    try:
        valid = check_robot(name) == name
    except ValueError:
        valid = False
    got = robot_of_alive(f"l3d/{name}/alive")
    assert got == (name if valid else None)
    if valid:
        assert Keys(got).alive == f"l3d/{name}/alive"


@pytest.mark.parametrize("key", ["l3d/pr2/state", "l3d/pr2/alive/x", "other/pr2/alive", "l3d//alive", "l3d/a*/alive"])
def test_other_keys_announce_no_robot(key):
    assert robot_of_alive(key) is None
