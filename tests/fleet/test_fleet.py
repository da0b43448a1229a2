"""Issue 16 acceptance 1-3: two robots behind one real router (real processes, loopback, real SQLite).

Robot A (`pr2a`, risotto) holds a library in which the scripted cooks of studies/risotto.py taught
the risotto and with it the `fetch` (move to A, pick up A) that table setting reuses (as
tests/kitchen/test_transfer.py); robot B (`pr2b`, table setting) starts empty. An instructor client
that only knows the router's address drives both, pulls A's fetch into B and uses it on B.
"""

import pytest

from executive.memory import Library
from fleet_helpers import RobotProcess, Router, executive, json_lines, wait_until

pytestmark = [pytest.mark.daemon, pytest.mark.slow]


@pytest.fixture(scope="module")
def fleet(tmp_path_factory):
    from studies import transfer
    root = tmp_path_factory.mktemp("fleet")
    lib_a, lib_b = root / "a", root / "b"
    with Library(lib_a, durable=False) as library:
        transfer.demonstrate_risotto(library)
    router = Router()
    robots = {"pr2a": RobotProcess(router, "pr2a", "risotto", lib_a),
              "pr2b": RobotProcess(router, "pr2b", "table_setting", lib_b)}
    clients = {}
    try:
        for name in robots:
            clients[name] = router.client(name, instructor="p09")
        yield {"router": router, "robots": robots, "clients": clients, "lib_a": lib_a, "lib_b": lib_b}
    finally:
        for c in clients.values():
            c.close()
        for r in robots.values():
            r.close()
        router.close()


def _robots(fleet):
    out = executive("robots", "--connect", fleet["router"].endpoint, "--json")
    assert out.returncode == 0, out.stderr
    return {r["robot"]: r for r in json_lines(out.stdout)}


def _ok(client, text):
    verdict = client.instruction(text)
    assert verdict["ok"], verdict
    cue = client.wait_feedback(lambda m: m["ref"] == verdict["id"] and m["kind"] in ("success", "error"), 60)
    assert cue["kind"] == "success", cue
    return cue


def test_robots_lists_both_with_scenario_and_mode(fleet):
    listed = _robots(fleet)
    assert listed["pr2a"]["scenario"] == "risotto" and listed["pr2b"]["scenario"] == "table_setting"
    assert {listed[r]["mode"] for r in listed} == {"idle"}


def test_an_instructor_on_the_router_drives_either_robot_by_name(fleet):
    a, b = fleet["clients"]["pr2a"], fleet["clients"]["pr2b"]
    _ok(a, "move to sauce pan")
    _ok(b, "move to plate 1")
    # each robot moved in its own world: B has no sauce pan, A no plate 1
    refused = b.instruction("move to sauce pan")
    assert not refused["ok"] and "sauce pan" in refused["error"]
    # the status shows what each one is doing: a demonstration on B is B's alone
    assert b.demonstration("start", "table_setting")["ok"]
    try:
        listed = wait_until(lambda: (r := _robots(fleet)) and r["pr2b"]["mode"] == "teach" and r, 10)
        assert listed["pr2b"]["task"] == "table_setting" and listed["pr2a"]["mode"] == "idle"
    finally:
        assert b.demonstration("abort")["ok"]


def test_search_finds_the_fetch_in_the_fleet_not_locally(fleet):
    local = executive("library", "search", "fetch", "--json", library=fleet["lib_b"])
    assert local.returncode == 0 and json_lines(local.stdout) == []
    found = executive("library", "search", "fetch", "--fleet", "--connect", fleet["router"].endpoint, "--json",
                      library=fleet["lib_b"])
    rows = json_lines(found.stdout)
    assert ("pr2a", "subtask", "fetch") in {(r["robot"], r["kind"], r["name"]) for r in rows}, found.stdout
    by_verb = json_lines(executive("library", "search", "pick", "up", "--fleet", "--connect", fleet["router"].endpoint,
                                   "--json", library=fleet["lib_b"]).stdout)
    subtasks = [r for r in by_verb if r["kind"] == "subtask"]
    assert subtasks and all("pick up A" in r["steps"] and "pick up" in r["verbs"] for r in subtasks), by_verb


def test_b_pulls_a_fetch_is_offered_it_and_completes_it(fleet):
    pull = executive("library", "pull", "--from", "pr2a", "fetch", "--connect", fleet["router"].endpoint,
                     library=fleet["lib_b"])
    assert pull.returncode == 0, pull.stderr
    assert "pulled pr2a's subtask fetch" in pull.stdout
    b = fleet["clients"]["pr2b"]
    assert b.demonstration("start", "table_setting")["ok"]
    try:
        b.feedback().drain()
        verdict = b.instruction("move to plate 1")
        assert verdict["ok"], verdict
        seen = b.feedback().collect(lambda m: m["kind"] == "suggestions"
                                    and any(s["name"] == "fetch" for s in m["data"]["suggestions"]), 60)
        fetch = next(s for s in seen[-1]["data"]["suggestions"] if s["name"] == "fetch")
        assert fetch["call"] == "fetch(plate 1)" and fetch["parameters"] == {"A": "plate 1"}, fetch
        if not any(m["ref"] == verdict["id"] and m["kind"] == "success" for m in seen):
            b.wait_feedback(lambda m: m["ref"] == verdict["id"] and m["kind"] == "success", 60)
        chosen = b.demonstration("select", name="fetch", args=["plate 1"])
        assert chosen["ok"], chosen
        cue = b.wait_feedback(lambda m: m["ref"] == chosen["id"] and m["kind"] in ("success", "error"), 60)
        assert cue["kind"] == "success", cue
        # the robot now holds plate 1 (the subtask's pick up ran on B's world)
        held = b.wait_state(lambda s: s["running"] is None and "gripper" in str(s["state"].get("plate 1")), 10)
        assert held["mode"] == "teach", held
    finally:
        b.demonstration("abort")
    with Library(fleet["lib_b"]) as library:
        record = library.demonstrations("table_setting")[-1]
        assert [s.instruction for s in record.steps if s.parent == "fetch(plate 1)"] == ["pick up plate 1"]


def test_pulled_skill_keeps_provenance_and_a_second_pull_stores_nothing(fleet):
    again = executive("library", "pull", "--from", "pr2a", "fetch", "--connect", fleet["router"].endpoint, "--json",
                      library=fleet["lib_b"])
    assert again.returncode == 0, again.stderr
    assert json_lines(again.stdout)[0]["stored"] is False
    with Library(fleet["lib_b"]) as library, Library(fleet["lib_a"]) as source:
        versions = library.diagram_versions("fetch")
        cooks = sorted({r.instructor for r in source.demonstrations("risotto", complete_only=True)})
        src_version = source.diagram_versions("fetch")[-1]["version"]
    assert len(versions) == 1
    origin = versions[0]["meta"]["origin"]
    assert origin["robot"] == "pr2a" and origin["version"] == src_version and origin["learned_in"] == "risotto"
    assert origin["instructors"] == cooks and cooks


def test_a_killed_robot_leaves_the_list_within_a_second_and_cannot_be_pulled_from(fleet):
    import time
    a = fleet["clients"]["pr2a"]
    fleet["robots"]["pr2a"].kill()
    t0 = time.monotonic()
    assert a.wait_for_daemon_gone(5)
    gone = time.monotonic() - t0
    assert gone < 1.0, gone  # the bound (Zenoh drops the token when the TCP link closes)
    assert set(_robots(fleet)) == {"pr2b"}
    pull = executive("library", "pull", "--from", "pr2a", "fetch_pick", "--connect", fleet["router"].endpoint,
                     library=fleet["lib_b"])
    assert pull.returncode == 2
    assert "robot 'pr2a' is not reachable" in pull.stderr and "live robots: pr2b" in pull.stderr, pull.stderr
    with Library(fleet["lib_b"]) as library:
        assert "fetch_pick" not in library.diagram_names()


def test_store_refuses_a_name_learned_here_and_keeps_first_origin_when_passed_on(fleet, tmp_path):
    from executive.session import fleet as fl
    with Library(fleet["lib_a"]) as a:
        doc = fl.document(a, "pr2a", "subtask", "fetch")
        before = len(a.diagram_versions("fetch"))
        with pytest.raises(fl.FleetError, match="already has a subtask named 'fetch' \\(learned here\\)"):
            fl.store(a, {**doc, "origin": {**doc["origin"], "robot": "elsewhere"}})
        assert len(a.diagram_versions("fetch")) == before  # nothing half-applied
    with Library(fleet["lib_b"]) as b:  # B pulled A's fetch: B passes it on with A's origin, via B
        passed = fl.document(b, "pr2b", "subtask", "fetch")
    assert passed["origin"]["robot"] == "pr2a" and passed["origin"]["via"] == ["pr2b"]
    with Library(tmp_path / "c") as c:
        first = fl.store(c, passed)
        assert first["stored"] and fl.store(c, doc)["stored"] is False  # the same skill, whichever way it came
        policy = fl.imported_policy(c)
        assert policy is not None and policy.subtasks["fetch"].flat == ("move to A", "pick up A")
