"""Latency of the Zenoh link on loopback, in one run: what the transport costs and what we add.

    python bench/link.py [--n 300] [--daemon "executive run hanoi --listen {endpoint}"] [--no-tls]

Rows: a raw zenoh-python query to a bare queryable in a second process (the floor); LinkServer's
request->verdict round trip (parse + handler + JSON verdict); instruction->ack through a toy server
whose handler enqueues and whose worker thread publishes the ack, as the daemon does; the real daemon
(`executive run`): instruction->ack (also with the client watching the head camera, whose frames
the daemon renders only while someone subscribes) and interrupt->halt. Then the same floor and daemon row again
with the secure deployment `executive secure init` generates (TLS, usrpwd, access control; the
client commands on its instructor key), each TLS row's ratio taken to the TLS floor.
The second floor, "raw query after each daemon step's pause", sends the same raw queries after the
same idle pauses the daemon row's client has (each step's ack -> success, ~9 ms): a query after an
idle pause costs ~3-4x one sent back to back (threads park, cores idle), and every daemon
instruction comes after one, so its "in rhythm" ratio is what the daemon adds over the transport.
The servers are this file run with --serve raw|link. Takes ~1 min at --n 300 on 2 idle cores.
"""

from __future__ import annotations

import argparse
import contextlib
import itertools
import json
import os
import queue
import shlex
import socket
import subprocess
import tempfile
import sys
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402
import zenoh  # noqa: E402

from executive.link import LinkClient, LinkServer, ShutdownSignals, Verdict, make_config  # noqa: E402

RAW_KEY = "bench/raw/q"
RAW_ALIVE = "bench/raw/alive"
ROBOT = "bench"
INSTRUCTOR = "bench"  # the secure deployment's one instructor


def free_endpoint() -> str:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return f"tcp/127.0.0.1:{s.getsockname()[1]}"


# ---- servers (child processes) --------------------------------------------------------------------
def serve_raw(endpoint: str, signals: ShutdownSignals, zenoh_config: str | None = None) -> None:
    """A bare queryable; with a secure deployment's daemon config it serves the instructor's command key
    (the one its access control lets the client query) and the robot's alive token."""
    if zenoh_config:
        session = zenoh.open(make_config("daemon", zenoh_config=zenoh_config))
        key, alive = f"l3d/pr2/instruction/{INSTRUCTOR}", "l3d/pr2/alive"
    else:
        session = zenoh.open(make_config("daemon", listen=endpoint))
        key, alive = RAW_KEY, RAW_ALIVE
    reply = Verdict.accept("c1").to_bytes()

    def on_query(query: zenoh.Query) -> None:
        with query:
            query.reply(query.key_expr, reply)

    queryable = session.declare_queryable(key, on_query)
    token = session.liveliness().declare_token(alive)
    signals.wait()
    token.undeclare()
    queryable.undeclare()
    session.close()


def serve_link(endpoint: str, signals: ShutdownSignals) -> None:
    work: queue.Queue = queue.Queue()
    ids = itertools.count(1)

    def handler(kind, request):
        cid = f"c{next(ids)}"
        work.put(cid)
        return Verdict.accept(cid)

    server = LinkServer(ROBOT, make_config("daemon", listen=endpoint), handler)

    def worker() -> None:  # stands in for the tree thread that takes the queued command
        while (cid := work.get()) is not None:
            server.publish_feedback("ack", cid, "accepted")

    thread = threading.Thread(target=worker, daemon=True)
    thread.start()
    signals.wait()
    work.put(None)
    thread.join(5)
    server.close()


# ---- measurements -----------------------------------------------------------------------------------
def timed(fn, n: int, warmup: int) -> np.ndarray:
    for _ in range(warmup):
        fn()
    out = np.empty(n)
    for i in range(n):
        t0 = time.perf_counter()
        fn()
        out[i] = time.perf_counter() - t0
    return out * 1e3  # ms


def spawn(mode: str, endpoint: str, zenoh_config: str | None = None) -> subprocess.Popen:
    extra = ["--zenoh-config", zenoh_config] if zenoh_config else []
    return subprocess.Popen([sys.executable, __file__, "--serve", mode, "--listen", endpoint, *extra])


def timed_after(fn, n: int, warmup: int, pauses: np.ndarray) -> np.ndarray:
    """`timed`, but each call comes after an idle pause, the next of `pauses` (ms, cycled)."""
    waits = itertools.cycle(pauses / 1e3)
    for _ in range(warmup):
        time.sleep(next(waits))
        fn()
    out = np.empty(n)
    for i in range(n):
        time.sleep(next(waits))
        t0 = time.perf_counter()
        fn()
        out[i] = time.perf_counter() - t0
    return out * 1e3


def bench_floor(n: int, warmup: int, deployment: Path | None = None, runs: int = 3,
                pauses: np.ndarray | None = None) -> tuple[np.ndarray, list[float]]:
    """The floor as `runs` fresh process pairs of n/runs queries each, and each run's median.

    Why several: on a 2-core VM one process pair lands at ~0.08 ms and the next at ~0.2 ms (measured:
    bimodal per pair, stable within it, TLS or not), so one pair makes every ratio a coin toss; the
    floor is the median over all of them."""
    parts = [bench_raw(max(n // runs, 10), warmup, deployment, pauses) for _ in range(runs)]
    return np.concatenate(parts), [float(np.median(p)) for p in parts]


def bench_raw(n: int, warmup: int, deployment: Path | None = None, pauses: np.ndarray | None = None) -> np.ndarray:
    """The floor; with `deployment`, over its TLS + usrpwd + access-control configs; with `pauses` (ms),
    each query comes after the next of those pauses, idle (the daemon rows' rhythm)."""
    ep = free_endpoint()
    if deployment is not None:
        proc = spawn("raw", ep, str(deployment / "daemon.json5"))
        session = zenoh.open(make_config("client", zenoh_config=str(deployment / "clients" / f"{INSTRUCTOR}.json5")))
        key, alive = f"l3d/pr2/instruction/{INSTRUCTOR}", "l3d/pr2/alive"
    else:
        proc = spawn("raw", ep)
        session = zenoh.open(make_config("client", connect=ep))
        key, alive = RAW_KEY, RAW_ALIVE
    try:
        up = threading.Event()
        live = session.liveliness().declare_subscriber(alive, lambda s: up.set(), history=True)
        if not up.wait(30):
            raise SystemExit("the raw queryable process never came up")
        body = json.dumps({"text": "pick up red disk", "instructor": INSTRUCTOR}).encode()

        def once() -> None:
            replies = list(session.get(key, payload=body, timeout=5))
            assert replies and replies[0].ok is not None

        result = timed(once, n, warmup) if pauses is None else timed_after(once, n, warmup, pauses)
        live.undeclare()
        return result
    finally:
        session.close()
        proc.terminate()
        proc.wait(30)


def bench_link(n: int, warmup: int) -> tuple[np.ndarray, np.ndarray]:
    ep = free_endpoint()
    proc = spawn("link", ep)
    client = LinkClient(ROBOT, make_config("client", connect=ep))
    try:
        if not client.wait_for_daemon(30):
            raise SystemExit("the LinkServer process never came up")
        fb = client.feedback()

        def verdict() -> None:
            assert client.instruction("pick up red disk", "bench")["ok"]

        verdicts = timed(verdict, n, warmup)
        fb.drain()

        def ack() -> None:
            cid = client.instruction("pick up red disk", "bench")["id"]
            fb.wait(lambda m: m["ref"] == cid and m["kind"] == "ack", 5)

        acks = timed(ack, n, warmup)
        return verdicts, acks
    finally:
        client.close()
        proc.terminate()
        proc.wait(30)


# ---- the daemon: instruction->ack and interrupt->halt through `executive run` ------------------------
# Start the daemon command (with {endpoint} substituted), start a demonstration, and send instructions
# that are always valid in its world, timing send -> `ack` feedback with the command's id; then time
# `interrupt pause` -> the `state` message with mode "paused". Arrays of milliseconds.
DEFAULT_DAEMON = (f"{sys.executable} -m executive --library {tempfile.mkdtemp(prefix='bench-link-')}"
                  " run hanoi --listen {endpoint} --speed 0 --quiet")


def secure_deployment(directory: Path) -> Path:
    """`executive secure init` (as a user runs it) on a free loopback TLS port, one instructor."""
    endpoint = free_endpoint().replace("tcp/", "tls/")
    subprocess.run([sys.executable, "-m", "executive", "secure", "init", str(directory), "--instructor", INSTRUCTOR,
                    "--endpoint", endpoint], check=True, capture_output=True, timeout=120)
    return directory


@contextlib.contextmanager
def daemon_client(command: str, deployment: Path | None = None):
    """The daemon command running on a free endpoint (or the deployment's), and a client that has seen it
    come up (with a deployment: the instructor's TLS config, commanding on their own key)."""
    if deployment is not None:
        command = command.replace("--listen {endpoint}", f"--zenoh-config {deployment / 'daemon.json5'}")
        config = make_config("client", zenoh_config=str(deployment / "clients" / f"{INSTRUCTOR}.json5"))
    else:
        ep = free_endpoint()
        command = command.format(endpoint=ep)
        config = make_config("client", connect=ep)
    proc = subprocess.Popen(shlex.split(command))
    client = LinkClient("pr2", config, instructor=INSTRUCTOR if deployment is not None else None)
    try:
        if not client.wait_for_daemon(60):
            raise SystemExit(f"the daemon ({command}) never came up")
        yield client
    finally:
        client.close()
        proc.terminate()
        proc.wait(60)


MOVES = ("move to left peg", "move to right peg")  # valid in any Hanoi state


def bench_daemon_ack(command: str | None, n: int, warmup: int, deployment: Path | None = None, *,
                     watch_camera: bool = False, pauses: list | None = None) -> np.ndarray | None:
    """With `watch_camera` the client also subscribes to the head camera, as an open page does: the
    daemon then renders a frame after every step (it renders none while nobody watches). `pauses`
    collects each step's ack -> end (ms): how long the client idles before its next instruction."""
    if not command:
        return None
    with daemon_client(command, deployment) as client:
        if watch_camera:
            client.listen("camera", lambda png, encoding, stamp: None, raw=True)
        assert client.demonstration("start", "hanoi", "bench")["ok"]
        moves = itertools.cycle(MOVES)
        fb = client.feedback()
        out = []
        for i in range(n + warmup):
            t0 = time.perf_counter()
            verdict = client.instruction(next(moves), "bench")
            assert verdict["ok"], verdict
            cid = verdict["id"]
            fb.wait(lambda m: m["ref"] == cid and m["kind"] == "ack", 10)
            if i >= warmup:
                out.append((time.perf_counter() - t0) * 1e3)
            # not timed: let the move finish so the next instruction finds the robot idle
            t1 = time.perf_counter()
            fb.wait(lambda m: m["ref"] == cid and m["kind"] in ("success", "error"), 60)
            if pauses is not None and i >= warmup:
                pauses.append((time.perf_counter() - t1) * 1e3)
        return np.array(out)


def bench_daemon_interrupt(command: str | None, n: int) -> np.ndarray | None:
    """pause sent while a move is in motion -> the `state` message with mode paused and nothing running."""
    if not command:
        return None
    with daemon_client(command.replace("--speed 0", "--speed 1")) as client:
        moves = itertools.cycle(MOVES)
        fb, states = client.feedback(), client.states()
        out = []
        for _ in range(min(n, 40)):
            verdict = client.instruction(next(moves), "bench")
            cid = verdict["id"]
            fb.wait(lambda m: m["ref"] == cid and m["kind"] == "progress", 10)
            states.drain()
            t0 = time.perf_counter()
            assert client.interrupt("pause")["ok"]
            states.wait(lambda m: m["mode"] == "paused" and m["running"] is None, 10)
            out.append((time.perf_counter() - t0) * 1e3)
            assert client.interrupt("resume")["ok"]
            fb.wait(lambda m: m["ref"] == cid and m["kind"] in ("success", "error"), 60)
        return np.array(out)


# ---- report -----------------------------------------------------------------------------------------
def row(name: str, ms: np.ndarray | None, floor: float | None, hint: str = "", paced: float | None = None) -> str:
    """One table line; `paced` (the floor in the daemon rows' rhythm) adds the second ratio."""
    if ms is None:
        return f"{name:<48} {'-':>6} {'not measured':>12}   {hint}"
    med, p99 = float(np.median(ms)), float(np.percentile(ms, 99))
    ratio = f"{med / floor:>7.2f}x" if floor else f"{'-':>8}"
    in_rhythm = f"{med / paced:>9.2f}x" if paced else ""
    return f"{name:<48} {len(ms):>6} {med:>9.3f} ms {p99:>8.3f} ms {ratio}{in_rhythm}"

def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=300, help="round trips per row (default 300)")
    ap.add_argument("--warmup", type=int, default=50)
    ap.add_argument("--daemon", metavar="CMD", default=DEFAULT_DAEMON,
                    help="daemon command line with {endpoint}, for the daemon rows (default: the real `executive run`"
                         " on a temporary library; '' to skip)")
    ap.add_argument("--no-tls", action="store_true", help="skip the rows over the secure deployment (TLS)")
    ap.add_argument("--serve", choices=["raw", "link"], help=argparse.SUPPRESS)
    ap.add_argument("--listen", help=argparse.SUPPRESS)
    ap.add_argument("--zenoh-config", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)

    if args.serve:
        signals = ShutdownSignals()
        if args.serve == "raw":
            serve_raw(args.listen, signals, args.zenoh_config)
        else:
            serve_link(args.listen, signals)
        return 0

    load = os.getloadavg()
    started = time.perf_counter()
    raw, raw_runs = bench_floor(args.n, args.warmup)
    verdicts, acks = bench_link(args.n, args.warmup)
    steps: list[float] = []  # each daemon step's ack -> end: the client's idle pause before its next instruction
    daemon_ack = bench_daemon_ack(args.daemon, args.n, args.warmup, pauses=steps)
    paced = bench_floor(args.n, args.warmup, pauses=np.array(steps))[0] if steps else None
    daemon_watched = bench_daemon_ack(args.daemon, args.n, args.warmup, watch_camera=True)
    daemon_halt = bench_daemon_interrupt(args.daemon, args.n)
    raw_tls = daemon_tls = paced_tls = None
    tls_steps: list[float] = []
    tls_runs: list[float] = []
    if not args.no_tls:
        with tempfile.TemporaryDirectory(prefix="bench-link-tls-") as tmp:
            raw_deployment = secure_deployment(Path(tmp) / "raw")
            raw_tls, tls_runs = bench_floor(args.n, args.warmup, raw_deployment)
            if args.daemon:
                daemon_tls = bench_daemon_ack(args.daemon, args.n, args.warmup, secure_deployment(Path(tmp) / "daemon"),
                                              pauses=tls_steps)
                paced_tls = bench_floor(args.n, args.warmup, raw_deployment, pauses=np.array(tls_steps))[0]
    floor = float(np.median(raw))
    tls_floor = float(np.median(raw_tls)) if raw_tls is not None else None
    rhythm = float(np.median(paced)) if paced is not None else None
    tls_rhythm = float(np.median(paced_tls)) if paced_tls is not None else None
    print(f"Zenoh link latency on loopback ({os.cpu_count()} cores, zenoh-python, peer mode, two processes;"
          f" load average {load[0]:.2f} at the start, {os.getloadavg()[0]:.2f} at the end,"
          f" {time.perf_counter() - started:.0f} s)")
    print(f"{'path':<48} {'n':>6} {'median':>12} {'p99':>11} {'ratio':>8}" + (f" {'in rhythm':>10}" if rhythm else ""))
    print(row("raw zenoh query -> reply (bare queryable)", raw, floor))
    print(row("raw query after each daemon step's pause", paced, floor, "--daemon CMD", rhythm))
    print(row("LinkServer request -> verdict", verdicts, floor))
    print(row("LinkServer instruction -> ack (toy worker)", acks, floor))
    print(row("daemon instruction -> ack", daemon_ack, floor, "--daemon CMD", rhythm))
    print(row("daemon instruction -> ack, camera watched", daemon_watched, floor, "--daemon CMD", rhythm))
    print(row("daemon interrupt -> halt (state paused)", daemon_halt, floor, "--daemon CMD"))
    if not args.no_tls:
        print(row("TLS: raw zenoh query -> reply (secure init)", raw_tls, tls_floor))
        print(row("TLS: raw query after each daemon step's pause", paced_tls, tls_floor, "--daemon CMD", tls_rhythm))
        print(row("TLS: daemon instruction -> ack (secure init)", daemon_tls, tls_floor, "--daemon CMD", tls_rhythm))
    print("raw medians per process pair: " + ", ".join(f"{m:.3f}" for m in raw_runs) + " ms"
          + ("; TLS: " + ", ".join(f"{m:.3f}" for m in tls_runs) + " ms" if tls_runs else ""))
    if steps:
        print(f"daemon step (ack -> success), the client's idle pause before its next instruction: median"
              f" {np.median(steps):.1f} ms" + (f"; TLS {np.median(tls_steps):.1f} ms" if tls_steps else ""))
    print("ratio = median / the raw median over the same transport (TLS rows: the TLS raw median); in rhythm ="
          " median / the raw median of queries sent after the same idle pauses as the daemon's instructions"
          " (a query after an idle pause costs ~3x one sent back to back: threads and cores have gone to sleep);"
          " target: daemon instruction->ack < 2 ms median and <= 3x raw; interrupt->halt < 100 ms median")
    return 0


if __name__ == "__main__":
    sys.exit(main())
