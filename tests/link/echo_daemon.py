"""A tiny real daemon for the link tests: LinkServer with a toy handler, run as its own process.

It accepts instructions that start with "pick up" and plays the seed's cues for them (ack, two
progress, success) from a worker thread, as the real daemon's tree would; everything else is refused
with a reason and an `error` cue. The instruction "crash" makes the handler raise, to show that a
failing handler still yields one verdict. `execute` of task "burst" publishes from four threads at once. SIGTERM/SIGINT close the server and exit 0 (taken with
ShutdownSignals: a Python signal handler can miss them once Zenoh's threads run).
"""

from __future__ import annotations

import argparse
import itertools
import queue
import sys
import threading
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from executive.link import LinkServer, ShutdownSignals, Verdict, make_config  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--listen", required=True)
    ap.add_argument("--robot", default="pr2")
    args = ap.parse_args(argv)

    signals = ShutdownSignals()  # before zenoh.open starts threads, or SIGTERM can get lost
    work: queue.Queue = queue.Queue()
    ids = itertools.count(1)

    def handler(kind, request):
        if kind == "instruction" and request.text == "crash":
            raise RuntimeError("the toy handler crashed on purpose")
        if kind == "instruction" and not request.text.startswith("pick up"):
            work.put(("refuse", None, request.text))
            return Verdict.reject(f"cannot {request.text!r}: this toy daemon only does 'pick up X'")
        cid = f"c{next(ids)}"
        if kind == "execute" and request.task == "burst":
            threads = [threading.Thread(target=burst, args=(cid, t, request.max_steps or 50)) for t in range(4)]
            for t in threads:
                t.start()
            return Verdict.accept(cid)
        work.put((kind, cid, getattr(request, "text", kind)))
        return Verdict.accept(cid)

    def burst(cid, thread, count):
        """Four threads publishing at once: seq must still be gapless and in order on the wire."""
        for i in range(count):
            server.publish_feedback("progress", cid, f"burst {thread}.{i}", {"thread": thread, "i": i})

    server = LinkServer(args.robot, make_config("daemon", listen=args.listen), handler)

    def worker():
        while True:
            item = work.get()
            if item is None:
                return
            kind, cid, text = item
            if kind == "refuse":
                server.publish_feedback("error", None, f"refused: {text}", {"reason": "unknown verb"})
                continue
            server.publish_feedback("ack", cid, f"ok: {text}")
            server.publish_state({"robot": "busy"}, "teach", text)
            for i in range(2):
                server.publish_feedback("progress", cid, f"{text}: {i + 1}/2", {"fraction": (i + 1) / 2})
            server.publish_feedback("success", cid, f"done: {text}")
            server.publish_state({"robot": "idle"}, "idle", None)

    thread = threading.Thread(target=worker, daemon=True)
    thread.start()
    print("ready", flush=True)
    signals.wait()
    work.put(None)
    thread.join(timeout=5)
    server.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
