"""`executive router --zenoh-config FILE`: the router takes a Zenoh file (the secure deployment's form), and a
daemon and `executive robots` configured by files reach each other through it (real processes, loopback)."""

import subprocess
import sys

import pytest

from fleet_helpers import executive, free_endpoint, json_lines, wait_until

pytestmark = pytest.mark.daemon


def test_router_daemon_and_client_all_from_config_files(tmp_path):
    ep = free_endpoint()
    router_cfg = tmp_path / "router.json5"
    router_cfg.write_text('{ // the file says peer: the router command makes it a router\n'
                          f'  mode: "peer", listen: {{ endpoints: ["{ep}"] }}, scouting: {{ multicast: {{ enabled: false }} }} }}\n')
    robot_cfg = tmp_path / "robot.json5"
    robot_cfg.write_text(f'{{ mode: "client", connect: {{ endpoints: ["{ep}"] }}, scouting: {{ multicast: {{ enabled: false }} }} }}\n')
    router = subprocess.Popen([sys.executable, "-m", "executive", "router", "--zenoh-config", str(router_cfg)],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    daemon = subprocess.Popen([sys.executable, "-m", "executive", "--library", str(tmp_path / "lib"), "run", "hanoi",
                               "--robot", "cfgbot", "--zenoh-config", str(robot_cfg), "--speed", "0", "--no-camera",
                               "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        def listed():
            out = executive("robots", "--zenoh-config", robot_cfg, "--json")
            return [r for r in json_lines(out.stdout) if r["robot"] == "cfgbot"]
        rows = wait_until(listed, 90, period=0.5)
        assert rows and rows[0]["scenario"] == "hanoi" and rows[0]["mode"] == "idle", rows
    finally:
        for p in (daemon, router):
            p.terminate()
        outputs = [p.communicate(timeout=60) for p in (daemon, router)]
    assert router.returncode == 0 and "router on" in outputs[1][1], outputs


def test_router_with_both_a_file_and_listen_is_a_usage_error(tmp_path):
    cfg = tmp_path / "r.json5"
    cfg.write_text("{}")
    out = executive("router", "--zenoh-config", cfg, "--listen", free_endpoint())
    assert out.returncode == 2 and "--zenoh-config replaces every other Zenoh option" in out.stderr
