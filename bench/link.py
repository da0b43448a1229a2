"""Latency of the Zenoh link on loopback, in one run: what the transport costs and what we add.

    python bench/link.py [--n 2000] [--daemon "executive run hanoi --listen {endpoint}"]

Rows: a raw zenoh-python query to a bare queryable in a second process (the floor); LinkServer's
request->verdict round trip (parse + handler + JSON verdict); instruction->ack through a toy server
whose handler enqueues and whose worker thread publishes the ack, as the daemon does. The daemon rows
(instruction->ack, interrupt->halt) are the HOOK below, filled in once `executive run` exists.
The servers are this file run with --serve raw|link.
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


def free_endpoint() -> str:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return f"tcp/127.0.0.1:{s.getsockname()[1]}"


# ---- servers (child processes) --------------------------------------------------------------------
def serve_raw(endpoint: str, signals: ShutdownSignals) -> None:
    session = zenoh.open(make_config("daemon", listen=endpoint))
    reply = Verdict.accept("c1").to_bytes()

    def on_query(query: zenoh.Query) -> None:
        with query:
            query.reply(query.key_expr, reply)

    queryable = session.declare_queryable(RAW_KEY, on_query)
    token = session.liveliness().declare_token(RAW_ALIVE)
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


def spawn(mode: str, endpoint: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, __file__, "--serve", mode, "--listen", endpoint])


def bench_raw(n: int, warmup: int) -> np.ndarray:
    ep = free_endpoint()
    proc = spawn("raw", ep)
    session = zenoh.open(make_config("client", connect=ep))
    try:
        up = threading.Event()
        live = session.liveliness().declare_subscriber(RAW_ALIVE, lambda s: up.set(), history=True)
        if not up.wait(30):
            raise SystemExit("the raw queryable process never came up")
        body = json.dumps({"text": "pick up red disk", "instructor": "bench"}).encode()

        def once() -> None:
            replies = list(session.get(RAW_KEY, payload=body, timeout=5))
            assert replies and replies[0].ok is not None

        result = timed(once, n, warmup)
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


# ---- HOOK(daemon): instruction->ack and interrupt->halt through `executive run` ---------------------
# Filled in by the daemon's author: start the daemon command (with {endpoint} substituted), start a
# demonstration, and send instructions that are always valid in its world, timing send -> `ack`
# feedback with the command's id; then time `interrupt pause` -> the `state` message with mode
# "paused". Return arrays of milliseconds, or None while not implemented.
DEFAULT_DAEMON = (f"{sys.executable} -m executive --library {tempfile.mkdtemp(prefix='bench-link-')}"
                  " run hanoi --listen {endpoint} --speed 0 --quiet")


@contextlib.contextmanager
def daemon_client(command: str):
    """The daemon command running on a free endpoint, and a client that has seen it come up."""
    ep = free_endpoint()
    proc = subprocess.Popen(shlex.split(command.format(endpoint=ep)))
    client = LinkClient("pr2", make_config("client", connect=ep))
    try:
        if not client.wait_for_daemon(60):
            raise SystemExit(f"the daemon ({command}) never came up")
        yield client
    finally:
        client.close()
        proc.terminate()
        proc.wait(60)


MOVES = ("move to left peg", "move to right peg")  # valid in any Hanoi state


def bench_daemon_ack(command: str | None, n: int, warmup: int) -> np.ndarray | None:
    if not command:
        return None
    with daemon_client(command) as client:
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
            fb.wait(lambda m: m["ref"] == cid and m["kind"] in ("success", "error"), 60)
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
def row(name: str, ms: np.ndarray | None, floor: float, hint: str = "") -> str:
    if ms is None:
        return f"{name:<44} {'-':>6} {'not measured':>12}   {hint}"
    med, p99 = float(np.median(ms)), float(np.percentile(ms, 99))
    return f"{name:<44} {len(ms):>6} {med:>9.3f} ms {p99:>8.3f} ms {med / floor:>7.2f}x"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=2000, help="round trips per row (default 2000)")
    ap.add_argument("--warmup", type=int, default=200)
    ap.add_argument("--daemon", metavar="CMD", default=DEFAULT_DAEMON,
                    help="daemon command line with {endpoint}, for the daemon rows (default: the real `executive run`"
                         " on a temporary library; '' to skip)")
    ap.add_argument("--serve", choices=["raw", "link"], help=argparse.SUPPRESS)
    ap.add_argument("--listen", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)

    if args.serve:
        signals = ShutdownSignals()
        (serve_raw if args.serve == "raw" else serve_link)(args.listen, signals)
        return 0

    raw = bench_raw(args.n, args.warmup)
    verdicts, acks = bench_link(args.n, args.warmup)
    daemon_ack = bench_daemon_ack(args.daemon, args.n, args.warmup)
    daemon_halt = bench_daemon_interrupt(args.daemon, args.n)
    floor = float(np.median(raw))
    print(f"Zenoh link latency on loopback ({os.cpu_count()} cores, zenoh-python, peer mode, two processes)")
    print(f"{'path':<44} {'n':>6} {'median':>12} {'p99':>11} {'ratio':>8}")
    print(row("raw zenoh query -> reply (bare queryable)", raw, floor))
    print(row("LinkServer request -> verdict", verdicts, floor))
    print(row("LinkServer instruction -> ack (toy worker)", acks, floor))
    print(row("daemon instruction -> ack", daemon_ack, floor, "--daemon CMD"))
    print(row("daemon interrupt -> halt (state paused)", daemon_halt, floor, "--daemon CMD"))
    print("ratio = median / raw median; target: daemon instruction->ack < 2 ms median and <= 3x raw;"
          " interrupt->halt < 100 ms median")
    return 0


if __name__ == "__main__":
    sys.exit(main())
