"""Key expressions and session configuration: what a user types on the command line ends up here."""

from __future__ import annotations

import argparse
import json

import pytest

from executive.link import DEFAULT_ENDPOINT, ConfigError, Keys, add_arguments, config_from_args, make_config


def test_keys_follow_the_protocol_prefix():
    k = Keys()
    assert k.instruction == "l3d/pr2/instruction" and k.alive == "l3d/pr2/alive"
    assert Keys("robby").feedback == "l3d/robby/feedback" and Keys("robby").state == "l3d/robby/state"
    assert k.command("execute") == "l3d/pr2/execute" and k.kind_of("l3d/pr2/interrupt") == "interrupt"
    assert k.kind_of("l3d/other/interrupt") is None


def test_robot_names_that_would_widen_keys_are_refused():
    for bad in ("", "pr2/*", "**", "my robot", "a$b"):
        with pytest.raises(ValueError):
            Keys(bad)
    with pytest.raises(ValueError, match="valid kinds"):
        Keys().command("teleport")


def test_defaults_daemon_listens_client_connects_scouting_off():
    d = make_config("daemon")
    assert json.loads(d.get_json("listen/endpoints")) == [DEFAULT_ENDPOINT]
    assert json.loads(d.get_json("connect/endpoints")) == []
    assert json.loads(d.get_json("scouting/multicast/enabled")) is False
    assert json.loads(d.get_json("scouting/delay")) == 0
    assert json.loads(d.get_json("mode")) == "peer"
    c = make_config("client")
    assert json.loads(c.get_json("connect/endpoints")) == [DEFAULT_ENDPOINT]
    assert json.loads(c.get_json("listen/endpoints")) == []


def test_command_line_options(tmp_path):
    p = argparse.ArgumentParser()
    add_arguments(p, "daemon")
    cfg = config_from_args(p.parse_args(["--listen", "tcp/127.0.0.1:9000"]), "daemon")
    assert json.loads(cfg.get_json("listen/endpoints")) == ["tcp/127.0.0.1:9000"]
    with pytest.raises(ConfigError, match="--connect.*PROTOCOL/ADDRESS.*did you mean --connect tcp/localhost:7447"):
        make_config("client", connect="localhost:7447")


def test_zenoh_config_file_replaces_the_defaults_and_excludes_other_options(tmp_path):
    f = tmp_path / "z.json5"
    f.write_text('{ mode: "peer", // routers, TLS, ... go here\n listen: { endpoints: ["tcp/127.0.0.1:9123"] },'
                 ' scouting: { multicast: { enabled: true } } }')
    cfg = make_config("daemon", zenoh_config=f)
    assert json.loads(cfg.get_json("listen/endpoints")) == ["tcp/127.0.0.1:9123"]
    assert json.loads(cfg.get_json("scouting/multicast/enabled")) is True
    with pytest.raises(ConfigError, match="replaces every other"):
        make_config("daemon", zenoh_config=f, listen="tcp/127.0.0.1:1")
    with pytest.raises(ConfigError, match="no such file"):
        make_config("client", zenoh_config=tmp_path / "missing.json5")
    (tmp_path / "bad.json5").write_text("{ mode: ")
    with pytest.raises(ConfigError, match="bad.json5"):
        make_config("client", zenoh_config=tmp_path / "bad.json5")
