"""A fleet on one machine: N daemons and M instructor clients through one router, against peer-to-peer.

    python bench/fleet.py [--robots 4] [--clients 20] [--n 30]

Every daemon (`executive run hanoi --speed 0 --no-camera`) both connects to the router and listens on
its own port, so the same daemons serve both rows of a run: through the router (each client a Zenoh
*client* session on the router: a router forwards to peers only for its clients) and peer-to-peer
(each client a peer connected straight to its robot's port). The M clients are spread over the N
robots and send instructions concurrently; a robot busy with another client's instruction refuses
at once (counted `busy`), so the verdict latency covers every instruction and the ack latency the
accepted ones. The pull row times `executive library pull`'s work (liveliness, the document query,
the SQLite write) in-process, from a robot whose library holds a learned Hanoi; `pull by daemon` is the
page's pull (one daemon fetches from another and stores); `index query` is a robot's library index
asked through the router (memoised on the daemon) beside `index computed`, the same index built from
the same file in-process. One table, all numbers from this run. The daemons run with fleet offers on
(the default behind a router): each asks the others' indexes every 2 s in the background.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests" / "fleet"))

import zenoh  # noqa: E402

from executive.link import LinkClient, make_config  # noqa: E402
from fleet_helpers import Router, free_endpoint  # noqa: E402

TARGETS = ("left peg", "middle peg", "right peg")


def teach_hanoi(library: Path) -> None:
    """A learned Hanoi (fetch_put) in `library`: the study's 20 demonstrations, as tests/cli does."""
    from executive.session.hanoi_codes import study_script_lines
    script = library.parent / "study.jsonl"
    script.write_text("\n".join(study_script_lines()) + "\n")
    for args in (["demonstrate", "hanoi", "--script", str(script)], ["learn", "hanoi"]):
        subprocess.run([sys.executable, "-m", "executive", "--library", str(library), *args], check=True,
                       capture_output=True, timeout=900)


def start_robot(router: Router, name: str, library: Path) -> tuple[subprocess.Popen, str]:
    ep = free_endpoint()
    cmd = [sys.executable, "-m", "executive", "--library", str(library), "run", "hanoi", "--robot", name,
           "--connect", router.endpoint, "--listen", ep, "--speed", "0", "--no-camera", "--quiet"]
    return subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True), ep


def drive(client: LinkClient, n: int, offset: int, out: dict, lock: threading.Lock) -> None:
    verdicts, acks, busy = [], [], 0
    feed = client.feedback()
    for i in range(n):
        text = f"move to {TARGETS[(i + offset) % len(TARGETS)]}"
        t0 = time.perf_counter()
        v = client.instruction(text, f"bench{offset}", timeout=10)
        verdicts.append(time.perf_counter() - t0)
        if not v["ok"]:
            if "busy" not in (v["error"] or ""):
                raise SystemExit(f"instruction {text!r} refused: {v['error']}")
            busy += 1
            continue
        ack = feed.wait(lambda m, ref=v["id"]: m["ref"] == ref and m["kind"] == "ack", 10)
        acks.append(time.perf_counter() - t0)
        feed.wait(lambda m, ref=v["id"]: m["ref"] == ref and m["kind"] in ("success", "error"), 30)
        del ack
    with lock:
        out["verdict"] += verdicts
        out["ack"] += acks
        out["busy"] += busy


def round_trips(clients: list[LinkClient], n: int) -> dict:
    out = {"verdict": [], "ack": [], "busy": 0}
    lock = threading.Lock()
    threads = [threading.Thread(target=drive, args=(c, n, i, out, lock)) for i, c in enumerate(clients)]
    t0 = time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    out["seconds"] = time.perf_counter() - t0
    return out


def ms(xs: list[float], q: float) -> str:
    if not xs:
        return "-"
    xs = sorted(xs)
    return f"{xs[min(len(xs) - 1, int(q * len(xs)))] * 1e3:.2f}"


def time_pulls(router: Router, robot: str, name: str, times: int, workdir: Path) -> list[float]:
    from executive.commands.fleet_library import fetch
    from executive.commands.robots import connected
    from executive.memory import Library
    from executive.session.fleet import store
    out = []
    for i in range(times):
        with Library(workdir / f"pull{i}", durable=True) as library:
            t0 = time.perf_counter()
            session = connected(zenoh.open(make_config("client", connect=router.endpoint, mode="client")))
            t1 = time.perf_counter()
            doc = fetch(session, robot, name, 5.0, router.endpoint)
            store(library, doc)
            out.append(time.perf_counter() - t1)
            session.close()
            del t0
    return out


def time_index(router: Router, robot: str, library: Path, times: int) -> tuple[list[float], list[float]]:
    """`l3d/<robot>/library/index` asked through the router (the daemon answers it off its main thread,
    memoised by the library's signature), beside the same index computed in-process from the same file
    (what every query would cost the robot without the memo)."""
    from executive.link.fleet import ask_json
    from executive.memory import Library
    from executive.session import fleet
    queried, computed = [], []
    with zenoh.open(make_config("client", connect=router.endpoint, mode="client")) as session:
        for _ in range(times):
            t0 = time.perf_counter()
            ask_json(session, f"l3d/{robot}/library/index", 10.0)
            queried.append(time.perf_counter() - t0)
    with Library(library) as lib:
        for _ in range(max(1, times // 5)):
            t0 = time.perf_counter()
            fleet.index(lib, robot)
            computed.append(time.perf_counter() - t0)
    return queried, computed


def time_daemon_pulls(router: Router, robot: str, source: str, name: str, times: int) -> list[float]:
    """The page's pull: robot `robot`'s daemon fetches `name` from `source` and stores it (the first
    stores, the others find it already there: the same fetch and checks, no write)."""
    out = []
    with LinkClient(robot, make_config("client", connect=router.endpoint, mode="client")) as c:
        c.wait_for_daemon(60)
        for _ in range(times):
            t0 = time.perf_counter()
            answer = c.ask("library", {"action": "pull", "from": source, "name": name}, 15.0)
            out.append(time.perf_counter() - t0)
            assert answer.get("ok"), answer
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robots", type=int, default=4, help="daemons (1-4)")
    ap.add_argument("--clients", type=int, default=20, help="instructor clients (1-20)")
    ap.add_argument("--n", type=int, default=30, help="instructions per client")
    args = ap.parse_args()
    if not 1 <= args.robots <= 4 or not 1 <= args.clients <= 20:
        ap.error("--robots must be 1..4 and --clients 1..20 (this machine's bench)")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        t0 = time.perf_counter()
        teach_hanoi(tmp / "lib0")
        teach_s = time.perf_counter() - t0
        router = Router()
        procs = []
        try:
            for i in range(args.robots):
                lib = tmp / ("lib0" if i == 0 else f"lib{i}")
                procs.append(start_robot(router, f"pr2{chr(ord('a') + i)}", lib))
            names = [f"pr2{chr(ord('a') + i)}" for i in range(args.robots)]
            rows = []
            for label, factory in (
                    ("router", lambda r, _ep: LinkClient(r, make_config("client", connect=router.endpoint,
                                                                        mode="client"))),
                    ("peer-to-peer", lambda r, ep: LinkClient(r, make_config("client", connect=ep)))):
                for m in sorted({1, args.clients}):
                    clients = [factory(names[j % args.robots], procs[j % args.robots][1]) for j in range(m)]
                    try:
                        for c in clients:
                            if not c.wait_for_daemon(120):
                                raise SystemExit(f"robot {c.keys.robot if hasattr(c, 'keys') else '?'} not alive")
                        res = round_trips(clients, args.n)
                    finally:
                        for c in clients:
                            c.close()
                    rows.append((label, m, res))
            pulls = time_pulls(router, "pr2a", "fetch_put", 10, tmp)
            queried, computed = time_index(router, "pr2a", tmp / "lib0", 20)
            page_pulls = time_daemon_pulls(router, names[-1], "pr2a", "fetch_put", 10) if args.robots > 1 else []
        finally:
            for p, _ep in procs:
                p.terminate()
            for p, _ep in procs:
                p.wait(timeout=60)
            router.close()
    print(f"fleet bench: {args.robots} daemons (hanoi, speed 0, no camera), one router, loopback; "
          f"{args.n} instructions per client; teaching robot A took {teach_s:.0f} s")
    print(f"{'path':<14} {'clients':>7} {'sent':>6} {'busy':>6} {'verdict p50 ms':>15} {'p95':>8} "
          f"{'ack p50 ms':>11} {'p95':>8} {'instr/s':>8}")
    for label, m, r in rows:
        sent = len(r["verdict"])
        print(f"{label:<14} {m:>7} {sent:>6} {r['busy']:>6} {ms(r['verdict'], .5):>15} {ms(r['verdict'], .95):>8} "
              f"{ms(r['ack'], .5):>11} {ms(r['ack'], .95):>8} {sent / r['seconds']:>8.0f}")
    print(f"{'pull fetch_put':<14} {'1':>7} {len(pulls):>6} {'':>6} {'':>15} {'':>8} "
          f"{statistics.median(pulls) * 1e3:>11.2f} {max(pulls) * 1e3:>8.2f}   (ms: liveliness + query + SQLite write; p50, max)")
    if page_pulls:
        print(f"{'pull by daemon':<14} {'1':>7} {len(page_pulls):>6} {'':>6} {'':>15} {'':>8} "
              f"{statistics.median(page_pulls) * 1e3:>11.2f} {max(page_pulls) * 1e3:>8.2f}   (ms: the page's pull, the"
              f" daemon of {names[-1]} fetches from pr2a and stores; p50, max)")
    print(f"{'index query':<14} {'1':>7} {len(queried):>6} {'':>6} {'':>15} {'':>8} "
          f"{statistics.median(queried) * 1e3:>11.2f} {max(queried) * 1e3:>8.2f}   (ms: l3d/pr2a/library/index through"
          f" the router, memoised; p50, max)")
    print(f"{'index computed':<14} {'-':>7} {len(computed):>6} {'':>6} {'':>15} {'':>8} "
          f"{statistics.median(computed) * 1e3:>11.2f} {max(computed) * 1e3:>8.2f}   (ms: the same index built"
          f" in-process, its peer: what each query cost before the memo)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
