"""Issue 16 acceptance 1-3: robots behind one real router (real processes, loopback, real SQLite).

Robot A (`pr2a`, risotto) is taught through its own daemon, as a user would: three scripted cooks
(studies/risotto.py) type their demonstrations into `executive teach` (a real prompt process, over
Zenoh through the router), each ending with `:finish cooking, italian`; A learns on line, and with the
risotto the `fetch` (move to A, pick up A) that table setting reuses (as tests/kitchen/test_transfer.py).
Robot B (`pr2b`, table setting) starts empty and pulls A's fetch; robot C (`pr2c`, table setting) starts
empty too and is offered A's fetch from the fleet during its own demonstration (fleet offers, on behind a
router). An instructor client that only knows the router's address drives them all.
"""

import subprocess
import sys

import pytest

from executive.memory import Library
from executive.session.fleet_serve import zenoh_ask
from fleet_helpers import RobotProcess, Router, executive, json_lines, wait_until

pytestmark = [pytest.mark.daemon, pytest.mark.slow]

KEYWORDS = ":finish cooking, italian"


def teach_over_zenoh(router, robot: str, task: str, lines: list[str], instructor: str) -> str:
    """One demonstration typed into `executive teach` (its prompt reads stdin), through the router."""
    out = subprocess.run([sys.executable, "-m", "executive", "teach", task, "--robot", robot, "--connect",
                          router.endpoint, "--instructor", instructor],
                         input="\n".join([f":start {task}", *lines, KEYWORDS]) + "\n", capture_output=True, text=True,
                         timeout=600)
    assert out.returncode == 0, out.stderr
    assert "refused" not in out.stdout, out.stdout
    assert " finished" in out.stdout and "goal not reached" not in out.stdout, out.stdout[-500:]
    return out.stdout


def index_of(router, robot: str, timeout: float = 10.0) -> dict:
    import zenoh
    from executive.link import make_config
    with zenoh.open(make_config("client", connect=router.endpoint)) as session:
        return zenoh_ask(session, f"l3d/{robot}/library/index", timeout) or {}


@pytest.fixture(scope="module")
def fleet(tmp_path_factory):
    from studies import risotto
    root = tmp_path_factory.mktemp("fleet")
    lib_a, lib_b, lib_c = root / "a", root / "b", root / "c"
    router = Router()
    robots = {"pr2a": RobotProcess(router, "pr2a", "risotto", lib_a),
              "pr2b": RobotProcess(router, "pr2b", "table_setting", lib_b),
              "pr2c": RobotProcess(router, "pr2c", "table_setting", lib_c)}
    clients = {}
    try:
        for name in robots:
            clients[name] = router.client(name, instructor="p09")
        cooks = [f"cook{i + 1}" for i in range(len(risotto.ALLOWED))]
        for cook, script in zip(cooks, risotto.ALLOWED):
            teach_over_zenoh(router, "pr2a", "risotto", risotto.SCRIPTS[script](), cook)

        def learned():  # A relearns on line after each demonstration; wait for the one from all three
            fetch = [s for s in index_of(router, "pr2a").get("subtasks", []) if s["name"] == "fetch"]
            return fetch and fetch[0]["origin"]["instructors"] == cooks and fetch[0]["steps"] == ["move to A", "pick up A"]
        assert wait_until(learned, 120, period=0.5), index_of(router, "pr2a")
        yield {"router": router, "robots": robots, "clients": clients, "lib_a": lib_a, "lib_b": lib_b, "lib_c": lib_c}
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
    assert set(listed) == {"pr2a", "pr2b", "pr2c"}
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


def test_keywords_given_at_finished_are_found_locally_and_across_the_fleet(fleet):
    local = json_lines(executive("library", "search", "italian", "--json", library=fleet["lib_a"]).stdout)
    assert {"risotto", "fetch"} <= {r["name"] for r in local if "italian: keywords" in r["matched"]}, local
    found = json_lines(executive("library", "search", "italian", "cook", "--fleet", "--connect", fleet["router"].endpoint,
                                 "--json", library=fleet["lib_b"]).stdout)
    rows = {(r["robot"], r["name"]): r for r in found}
    assert ("pr2a", "fetch") in rows and rows["pr2a", "fetch"]["keywords"] == ["cooking", "italian"], found
    assert all(r["robot"] == "pr2a" for r in found)  # B's own library has no keywords (nothing taught there)


def test_c_never_taught_is_offered_a_fetch_from_the_fleet_accepts_it_and_completes_it(fleet):
    c = fleet["clients"]["pr2c"]

    seen_status = []

    def c_knows_a_fetch():
        import zenoh
        from executive.link import make_config
        with zenoh.open(make_config("client", connect=fleet["router"].endpoint)) as session:
            st = zenoh_ask(session, "l3d/pr2c/status") or {}
        seen_status[:] = [st]
        return "fetch" in st.get("fleet", {}).get("robots", {}).get("pr2a", {}).get("subtasks", [])
    assert wait_until(c_knows_a_fetch, 30, period=0.3), seen_status
    with Library(fleet["lib_c"]) as library:
        assert "fetch" not in library.diagram_names()  # never taught, never pulled
    assert c.demonstration("start", "table_setting")["ok"]
    try:
        c.feedback().drain()
        verdict = c.instruction("move to plate 1")
        assert verdict["ok"], verdict
        seen = c.feedback().collect(lambda m: m["kind"] == "suggestions"
                                    and any(s["name"] == "fetch" for s in m["data"]["suggestions"]), 60)
        offer = next(s for s in seen[-1]["data"]["suggestions"] if s["name"] == "fetch")
        assert offer["call"] == "fetch(plate 1)" and offer["remote"] is True, offer
        assert "fetch(plate 1) (from pr2a)" in seen[-1]["text"], seen[-1]["text"]  # what a terminal shows
        assert offer["origin"]["robot"] == "pr2a" and offer["origin"]["learned_in"] == "risotto", offer
        assert "risotto@pr2a" in offer["tasks"]  # A's task uses it (Algorithm 4.2 ranks A's risotto too)
        if not any(m["ref"] == verdict["id"] and m["kind"] == "success" for m in seen):
            c.wait_feedback(lambda m: m["ref"] == verdict["id"] and m["kind"] == "success", 60)
        chosen = c.demonstration("select", name="fetch", args=["plate 1"])
        assert chosen["ok"], chosen
        cues = c.feedback().collect(lambda m: m["ref"] == chosen["id"] and m["kind"] in ("success", "error"), 60)
        assert cues[-1]["kind"] == "success", cues[-1]
        pulled = [m for m in cues if m["kind"] == "success" and "pulled" in m["data"]]
        assert pulled and pulled[0]["data"]["pulled"]["origin"]["robot"] == "pr2a", cues
        assert "accepted during the demonstration" in pulled[0]["text"]
        held = c.wait_state(lambda s: s["running"] is None and "gripper" in str(s["state"].get("plate 1")), 10)
        assert held["mode"] == "teach", held
        # the call was one task-level step: Algorithm 4.2 now ranks the fleet's tasks, A's risotto among them
        assert c.instruction("move to plate 2")["ok"]
        seen = c.feedback().collect(lambda m: m["kind"] == "suggestions"
                                    and any(s["call"] == "fetch(plate 2)" for s in m["data"]["suggestions"]), 60)
        ranked = {t["task"]: t for t in seen[-1]["data"]["tasks"]}
        assert ranked["risotto@pr2a"]["robot"] == "pr2a", ranked
        again = next(s for s in seen[-1]["data"]["suggestions"] if s["call"] == "fetch(plate 2)")
        assert again["remote"] is False and again["origin"]["robot"] == "pr2a", again  # pulled: C's own now
    finally:
        c.demonstration("abort")
    with Library(fleet["lib_c"]) as library, Library(fleet["lib_a"]) as source:
        versions = library.diagram_versions("fetch")
        record = library.demonstrations("table_setting")[-1]
        assert len(versions) == 1 and versions[0]["meta"]["origin"]["robot"] == "pr2a"
        assert versions[0]["meta"]["origin"]["version"] == source.diagram_versions("fetch")[-1]["version"]
        assert versions[0]["meta"]["keywords"] == ["cooking", "italian"]  # the keywords travel with the skill
        assert [s.instruction for s in record.steps if s.parent == "fetch(plate 1)"] == ["pick up plate 1"]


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
    assert set(_robots(fleet)) == {"pr2b", "pr2c"}
    pull = executive("library", "pull", "--from", "pr2a", "fetch_pick", "--connect", fleet["router"].endpoint,
                     library=fleet["lib_b"])
    assert pull.returncode == 2
    assert "robot 'pr2a' is not reachable" in pull.stderr and "live robots: pr2b, pr2c" in pull.stderr, pull.stderr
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
