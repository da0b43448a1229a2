"""Acceptance 1 with the generated secure configuration (usrpwd + TLS + access control), real daemon."""

from __future__ import annotations

import subprocess
import sys

import pytest

from daemon_helpers import free_endpoint
from executive.link import LinkClient, NoReply, make_config

pytestmark = [pytest.mark.daemon, pytest.mark.slow]


def secure_init(directory, endpoint):
    out = subprocess.run([sys.executable, "-m", "executive", "secure", "init", str(directory), "--instructor", "p01",
                          "--instructor", "p02", "--observer", "o1", "--endpoint", endpoint],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    return directory


def daemon(tmp_path, config):
    return subprocess.Popen([sys.executable, "-m", "executive", "--library", str(tmp_path / "lib"), "run", "hanoi",
                             "--zenoh-config", str(config), "--speed", "0", "--quiet"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def client(dep, user, **kw):
    return LinkClient("pr2", make_config("client", zenoh_config=str(dep / "clients" / f"{user}.json5")), **kw)


@pytest.fixture(scope="module")
def deployment(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("secure")
    endpoint = free_endpoint().replace("tcp/", "tls/")
    dep = secure_init(tmp / "dep", endpoint)
    proc = daemon(tmp, dep / "daemon.json5")
    yield dep, endpoint
    proc.terminate()
    proc.communicate(timeout=60)


def test_an_instructor_commands_only_as_themself(deployment):
    dep, _ = deployment
    with client(dep, "p01", instructor="p01") as p01:
        assert p01.wait_for_daemon(60)
        assert p01.interrupt("resume", timeout=10)["ok"] is False  # a verdict: not paused
        with pytest.raises(NoReply):  # p02's key: denied by access control, no verdict
            p01.send("interrupt", {"action": "resume", "instructor": "p02"}, 3, instructor="p02")
        refused = p01.send("instruction", {"text": "move to red disk", "instructor": "p02"}, 10)
        assert not refused["ok"] and "names instructor 'p02'" in refused["error"]


def test_an_observer_watches_but_cannot_command(deployment):
    dep, _ = deployment
    with client(dep, "o1", instructor="o1") as o1, client(dep, "p02", instructor="p02") as p02:
        assert o1.wait_for_daemon(60) and p02.wait_for_daemon(60)
        with pytest.raises(NoReply):
            o1.instruction("move to red disk", timeout=3)
        v = p02.instruction("move to blue disk", timeout=10)
        assert v["ok"], v
        seen = o1.wait_feedback(lambda m: m.get("ref") == v["id"] and m["kind"] in ("success", "error"), 60)
        assert seen["kind"] == "success"


def test_without_credentials_no_verdict(deployment, tmp_path):
    dep, endpoint = deployment
    import json
    cfg = json.loads((dep / "clients" / "p01.json5").read_text())
    cfg["transport"]["auth"]["usrpwd"]["password"] = "wrong"
    bad = tmp_path / "bad.json5"
    bad.write_text(json.dumps(cfg))
    with client(dep, "p01", instructor="p01") as good:  # the daemon is there for the right credentials
        assert good.wait_for_daemon(60)
    with LinkClient("pr2", make_config("client", zenoh_config=str(bad)), instructor="p01") as c:
        assert not c.wait_for_daemon(3)
        with pytest.raises(NoReply):
            c.interrupt("resume", timeout=3)
    del cfg["transport"]["auth"]
    bad.write_text(json.dumps(cfg))
    with LinkClient("pr2", make_config("client", zenoh_config=str(bad)), instructor="p01") as c:
        with pytest.raises(NoReply):
            c.interrupt("resume", timeout=3)


def test_a_forged_daemon_is_not_trusted(tmp_path):
    endpoint = free_endpoint().replace("tcp/", "tls/")
    real = secure_init(tmp_path / "real", endpoint)
    forged = secure_init(tmp_path / "forged", endpoint)  # same users and endpoint, its own CA and key
    import json
    cfg = json.loads((forged / "daemon.json5").read_text())
    cfg["transport"]["auth"]["usrpwd"]["dictionary_file"] = str(real / "users.txt")  # even knowing the users
    (forged / "daemon.json5").write_text(json.dumps(cfg))
    proc = daemon(tmp_path, forged / "daemon.json5")
    try:
        trusting = json.loads((real / "clients" / "p01.json5").read_text())  # p01's credentials...
        trusting["transport"]["link"]["tls"]["root_ca_certificate"] = str(forged / "tls" / "ca.pem")  # ...forger's CA
        (tmp_path / "trusting.json5").write_text(json.dumps(trusting))
        with LinkClient("pr2", make_config("client", zenoh_config=str(tmp_path / "trusting.json5"))) as own:
            assert own.wait_for_daemon(60), proc.stderr.read() if proc.poll() is not None else "not seen"
        with client(real, "p01", instructor="p01") as c:
            assert not c.wait_for_daemon(5)
            with pytest.raises(NoReply):
                c.interrupt("resume", timeout=3)
    finally:
        proc.terminate()
        proc.communicate(timeout=60)
