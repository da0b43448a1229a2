"""The library lands where PROTOCOL.md says when --library is not given."""

from pathlib import Path

from executive.memory import default_directory


def test_environment_variable_wins():
    assert default_directory({"EXECUTIVE_LIBRARY": "/data/lib", "XDG_DATA_HOME": "/x"}) == Path("/data/lib")


def test_xdg_data_home_then_home():
    assert default_directory({"XDG_DATA_HOME": "/x"}) == Path("/x/executive")
    assert default_directory({}) == Path.home() / ".local" / "share" / "executive"
