"""Bounded everything, against the real daemon: memory stays flat under refused and unrecorded
commands, a selected call that repeats itself ends, demonstrations are rationed, and a soak of ten
clients sending random valid and invalid commands leaves every query answered and RSS flat."""

from __future__ import annotations

import json
import os
import random
import subprocess
import sys
import threading
import time

import pytest

from daemon_helpers import DaemonProcess, instruct
from executive.link import COMMANDS, LinkClient, NoReply, make_config

pytestmark = [pytest.mark.daemon, pytest.mark.slow]


def rss_kb(pid: int) -> int:
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise AssertionError("no VmRSS")


@pytest.fixture
def daemon(tmp_path):
    d = DaemonProcess(tmp_path / "lib")
    d.client()
    yield d
    d.close()


def test_refused_60_kb_instructions_leave_memory_flat(daemon):
    c = daemon.client()
    big = "move to " + "x" * 60_000
    for _ in range(100):  # warm-up: allocator pools, pydantic caches, Zenoh buffers
        assert not c.instruction(big, "p01", timeout=30)["ok"]
    before = rss_kb(daemon.proc.pid)
    for _ in range(1000):
        v = c.instruction(big, "p01", timeout=30)
        assert not v["ok"] and "at most 1000" in v["error"], v
    growth = rss_kb(daemon.proc.pid) - before
    assert growth < 8 * 1024, f"RSS grew by {growth} kB over 1,000 refused 60 KB instructions"  # issue 13: +164 MB


def test_instructions_outside_a_demonstration_are_not_kept(daemon):
    c = daemon.client()
    texts = ["move to red disk", "move to blue disk"]
    for i in range(60):
        v, cues = instruct(c, texts[i % 2])
        assert v["ok"] and cues[-1]["kind"] == "success", (v, cues)
    before = rss_kb(daemon.proc.pid)
    for i in range(400):
        v, cues = instruct(c, texts[i % 2])
        assert v["ok"] and cues[-1]["kind"] == "success", (v, cues)
    growth = rss_kb(daemon.proc.pid) - before
    # each kept step held its states and a world snapshot: 4–5 KB a command before (issue 13)
    assert growth < 600, f"RSS grew by {growth} kB over 400 unrecorded instructions"


def test_demonstrations_are_rationed_per_instructor(daemon):
    from executive.session.daemon import DEMONSTRATION_QUOTA
    c = daemon.client()
    for _ in range(DEMONSTRATION_QUOTA):
        assert c.demonstration("start", "hanoi", "p01", timeout=30)["ok"]
        assert c.demonstration("abort", "hanoi", "p01", timeout=30)["ok"]
    v = c.demonstration("start", "hanoi", "p01", timeout=30)
    assert not v["ok"] and "quota" in v["error"] and "p01" in v["error"], v
    other = c.demonstration("start", "hanoi", "p02", timeout=30)
    assert other["ok"], other
    assert c.demonstration("abort", "hanoi", "p02", timeout=30)["ok"]


@pytest.fixture(scope="module")
def taught(tmp_path_factory):
    from studies.hanoi_instructions import study_script_lines
    lib = tmp_path_factory.mktemp("taught") / "lib"
    script = lib.parent / "study.jsonl"
    script.write_text("\n".join(study_script_lines()[:6]) + "\n")
    for args in (["demonstrate", "hanoi", "--script", str(script)], ["learn", "hanoi"]):
        subprocess.run([sys.executable, "-m", "executive", "--library", str(lib), *args],
                       check=True, capture_output=True, text=True, timeout=600)
    return lib


def test_a_selected_call_that_repeats_itself_ends(taught):
    from executive.memory import Library
    from executive.session.teaching import SELECT_STEP_BUDGET
    d = DaemonProcess(taught)
    try:
        c = d.client()
        fb = c.feedback()
        start = c.demonstration("start", "hanoi", "p01", timeout=30)
        assert start["ok"], start
        v = c.demonstration("select", "hanoi", "p01", name="fetch_put", args=["red disk", "red disk"], timeout=30)
        if v["ok"]:  # it ran: it must end by itself (step budget, or loop detection) with an error
            end = fb.wait(lambda m: m.get("ref") == v["id"] and m["kind"] in ("success", "error"), 120)
            assert end["kind"] == "error", end
        else:
            assert v["error"], v
        assert c.demonstration("abort", "hanoi", "p01", timeout=30)["ok"]
    finally:
        d.close()
    with Library(taught) as lib:
        steps = lib.record(start["id"]).steps
    assert len(steps) <= SELECT_STEP_BUDGET + 1, len(steps)  # issue 13: 5,297 steps in 5 s, until stop


# ---- the soak ------------------------------------------------------------------------------------
SOAK_SECONDS = float(os.environ.get("EXECUTIVE_SOAK_SECONDS", "90"))  # 600 for the ten minutes
VALID = {
    "instruction": [{"text": t, "instructor": "{who}"} for t in
                    ("move to red disk", "move to blue disk", "move to right peg", "pick up red disk",
                     "undo", "done")],
    "correction": [{"text": "move to red disk", "instructor": "{who}"}],
    "interrupt": [{"action": a, "instructor": "{who}"} for a in ("pause", "resume", "stop")],
    "demonstration": [{"action": a, "task": "hanoi", "instructor": "{who}"} for a in
                      ("start", "undo", "finish", "abort")],
    "execute": [{"task": "hanoi", "instructor": "{who}"}],
}
INVALID = [b"", b"{", b"[]", b'{"text": 5}', b"\xff\xfe", b'{"action": "jump"}', b"[" * 2000,
           b'{"text": "move to red disk", "instructor": "\\ud800"}', b'{"text": "a", "instructor": "a/b"}',
           json.dumps({"text": "x" * 60_000, "instructor": "p01"}).encode()]


def soak_client(endpoint: str, who: str, seed: int, until: float, out: dict) -> None:
    rng = random.Random(seed)
    c = LinkClient("pr2", make_config("client", connect=endpoint), instructor=who, subscribe=rng.random() < 0.5)
    try:
        assert c.wait_for_daemon(30)
        while time.monotonic() < until:
            kind = rng.choice(COMMANDS)
            if rng.random() < 0.5:
                body = json.dumps(rng.choice(VALID[kind])).replace("{who}", who).encode()
            else:
                body = rng.choice(INVALID)
            try:
                verdict = c.send(kind, body, timeout=30)
            except NoReply as exc:
                out["unanswered"].append(f"{who} {kind} {body[:60]!r}: {exc}")
                continue
            out["answered"] += 1
            if not verdict["ok"] and "internal error" in (verdict["error"] or ""):
                out["internal"].append(verdict["error"])
            c.feedback().drain() if c._feedback is not None else None
            time.sleep(rng.random() * 0.05)
    finally:
        c.close()


def warm_up_every_path(client, library) -> None:
    """Once through what loads code and caches on first use (learning, an autonomous run), so that
    the soak measures growth, not first-use allocations (+40 MB once, measured)."""
    for who in ("w1", "w2"):
        assert client.demonstration("start", "hanoi", who, timeout=30)["ok"]
        for text in ("move to blue disk", "pick up blue disk", "move to right peg", "put blue disk on right peg"):
            instruct(client, text, who)
        assert client.demonstration("finish", "hanoi", who, timeout=60)["ok"]
    # the warm-up demonstrations stop short of the goal (so they are marked failed): learn them anyway
    subprocess.run([sys.executable, "-m", "executive", "--library", str(library), "learn", "hanoi", "--include-failed"],
                   check=True, capture_output=True, text=True, timeout=600)
    v = client.execute("hanoi", timeout=30)
    if v["ok"]:
        client.wait_feedback(lambda m: m.get("ref") == v["id"] and m["kind"] in ("help", "done"), 120)
        client.interrupt("stop", timeout=30)


def test_soak_ten_clients_random_commands(daemon):
    warm_up_every_path(daemon.client(), daemon.library)
    warm = time.monotonic() + max(30.0, SOAK_SECONDS / 3)
    out = {"answered": 0, "unanswered": [], "internal": []}
    threads = [threading.Thread(target=soak_client, args=(daemon.endpoint, f"s{i:02d}", i, warm, out))
               for i in range(10)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    before = rss_kb(daemon.proc.pid)
    until = time.monotonic() + SOAK_SECONDS
    threads = [threading.Thread(target=soak_client, args=(daemon.endpoint, f"s{i:02d}", 100 + i, until, out))
               for i in range(10)]
    for t in threads:
        t.start()
    curve = []  # (seconds, RSS kB, commands answered): where growth happens, if it does
    while any(t.is_alive() for t in threads):
        time.sleep(5)
        curve.append((round(SOAK_SECONDS - (until - time.monotonic())), rss_kb(daemon.proc.pid), out["answered"]))
    for t in threads:
        t.join()
    after = rss_kb(daemon.proc.pid)
    # one line for the record (docs/security.md quotes the ten-minute run): run with -s to see it
    print(f"\nsoak {SOAK_SECONDS:.0f} s, 10 clients: {out['answered']} queries answered, {len(out['unanswered'])}"
          f" unanswered, {len(out['internal'])} internal errors; RSS {before} kB -> {after} kB"
          f" ({100 * (after - before) / before:+.1f} %)", flush=True)
    assert not out["unanswered"], out["unanswered"][:5]
    assert not out["internal"], out["internal"][:5]
    assert out["answered"] > 100 and daemon.proc.poll() is None
    assert after - before < before * 0.10, f"RSS {before} kB -> {after} kB over a {SOAK_SECONDS:.0f} s soak: {curve}"
