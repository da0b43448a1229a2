"""The teaching page's latency and the camera's cost, measured side by side in one run (issue 9, acceptance 8).

    python bench/gui.py [--n 40] [--moves 6]

Rows:
- page click -> ack shown: from the Send click handler in a real headless Chromium to the ack entry in
  the page's log (WebSocket -> page server -> Zenoh -> daemon -> feedback -> server -> page);
- raw Zenoh client instruction -> ack: LinkClient in this process, same daemon, same instructions,
  interleaved with the page's;
- a plain WebSocket client of the page server (no browser) -> ack: what the server's hop costs alone;
- camera frame age: from the daemon's render (the frame's attachment) to the image shown by the page
  (onload) and to a raw Zenoh subscriber, while the robot moves at 1x real time;
- camera cost: the daemon's render + PNG time per frame, and the same motion script's wall time with
  the camera on and off (`run --no-camera`), at speed 0 (as fast as possible: the camera's whole cost
  shows) and at the default speed 3 (paced: what a person sees).
Targets: page ack <= 3x the raw client's, frames <= 500 ms old.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import time
import urllib.request
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

from executive.link import LinkClient, make_config  # noqa: E402

CHROMIUM = "/usr/bin/chromium"
PAIR = ("move to left peg", "move to right peg")
#: s of quiet before each timed instruction, for both clients alike: a person clicks when the last step's
#: state, camera frame and log lines have arrived, not in the same millisecond
SETTLE = 0.25


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Robot:
    """`executive run hanoi` and (optionally) `executive gui`, as child processes on free loopback ports."""

    def __init__(self, lib: str, *, speed: float, camera: bool = True, page: bool = True) -> None:
        self.endpoint = f"tcp/127.0.0.1:{free_port()}"
        cmd = [sys.executable, "-m", "executive", "--library", lib, "run", "hanoi", "--listen", self.endpoint,
               "--speed", str(speed), "--quiet"] + ([] if camera else ["--no-camera"])
        self.daemon = subprocess.Popen(cmd, stderr=subprocess.DEVNULL)
        self.client = LinkClient("pr2", make_config("client", connect=self.endpoint))
        assert self.client.wait_for_daemon(60), "the daemon did not start"
        self.gui = None
        if page:
            self.port = free_port()
            self.url = f"http://127.0.0.1:{self.port}/"
            self.gui = subprocess.Popen([sys.executable, "-m", "executive", "gui", "--connect", self.endpoint,
                                         "--port", str(self.port), "--quiet"], stderr=subprocess.DEVNULL)
            deadline = time.monotonic() + 60
            while time.monotonic() < deadline:
                try:
                    with urllib.request.urlopen(self.url + "health", timeout=2) as r:
                        if json.loads(r.read())["alive"]:
                            break
                except OSError:
                    pass
                time.sleep(0.1)

    def instruct(self, text: str) -> float:
        """Raw client: seconds from sending the instruction to its ack; waits for its success."""
        fb = self.client.feedback()
        fb.drain()
        t0 = time.perf_counter()
        verdict = self.client.instruction(text, "bench", timeout=10)
        assert verdict["ok"], verdict
        ack = None
        while True:
            msg = fb.get(60)
            if msg.get("ref") == verdict["id"] and msg["kind"] == "ack" and ack is None:
                ack = time.perf_counter() - t0
            if msg.get("ref") == verdict["id"] and msg["kind"] in ("success", "error"):
                return ack

    def close(self) -> None:
        self.client.close()
        for proc in (self.gui, self.daemon):
            if proc is not None and proc.poll() is None:
                proc.send_signal(signal.SIGTERM)
                try:
                    proc.wait(timeout=20)
                except subprocess.TimeoutExpired:
                    proc.kill()


def stats(values) -> str:
    a = np.asarray(values, float) * 1e3
    return f"{np.median(a):8.2f} {np.percentile(a, 99):8.2f} {a.max():8.2f} {len(a):5d}"


def page_send(page, text: str, timeout: float = 60.0) -> None:
    """Type an instruction, click Send, wait until its success is in the page's log."""
    n = page.evaluate("document.querySelectorAll('#log li').length")
    page.fill("#instruction", text)
    page.click("#send")
    page.wait_for_function(
        "([n, t]) => [...document.querySelectorAll('#log li')].slice(n).some(li => li.textContent.includes(t + ': success'))",
        arg=[n, text], timeout=timeout * 1000)


def latency(n: int, browser) -> tuple[list[float], list[float]]:
    lib = tempfile.mkdtemp(prefix="bench-gui-")
    robot = Robot(lib, speed=0.0)
    try:
        page = browser.new_context().new_page()
        page.add_init_script("localStorage.setItem('executive.tutorial.done','1'); localStorage.setItem('executive.mute','1');")
        page.goto(robot.url)
        page.wait_for_function("document.getElementById('conn').classList.contains('up')")
        page.fill("#instructor", "bench")
        raw = []
        for i in range(n):  # interleaved: the same daemon state, load and instructions for both
            time.sleep(SETTLE)
            page_send(page, PAIR[i % 2])
            time.sleep(SETTLE)
            raw.append(robot.instruct("move to middle peg"))  # another text: the page waits on its own
        shown = [t / 1e3 for t in page.evaluate("executivePage.ackTimes")]
        return shown, raw
    finally:
        robot.close()


def ws_client(n: int) -> list[float]:
    """A plain WebSocket client of the page server (no browser): what the server's hop costs alone."""
    import asyncio

    import websockets

    lib = tempfile.mkdtemp(prefix="bench-gui-")
    robot = Robot(lib, speed=0.0)

    async def run() -> list[float]:
        out = []
        async with websockets.connect(robot.url.replace("http", "ws") + "ws", max_size=None) as ws:
            for i in range(n):
                await asyncio.sleep(SETTLE)
                t0, acks, ref = time.perf_counter(), {}, None
                await ws.send(json.dumps({"op": "send", "kind": "instruction", "rid": i,
                                          "body": {"text": PAIR[i % 2], "instructor": "bench"}}))
                while True:
                    raw = await ws.recv()
                    if isinstance(raw, bytes):
                        continue
                    m = json.loads(raw)
                    if m["type"] == "feedback" and m["msg"]["kind"] == "ack":
                        acks[m["msg"]["ref"]] = time.perf_counter() - t0
                    elif m["type"] == "reply" and m["rid"] == i:
                        ref = m["reply"]["id"]
                    if m["type"] == "feedback" and m["msg"]["kind"] == "success" and m["msg"]["ref"] == ref:
                        out.append(acks[ref])
                        break
        return out

    try:
        return asyncio.run(run())
    finally:
        robot.close()


def frame_ages(seconds: float, browser) -> tuple[list[float], list[float], dict]:
    lib = tempfile.mkdtemp(prefix="bench-gui-")
    robot = Robot(lib, speed=1.0)
    raw_ages: list[float] = []
    robot.client.listen("camera", lambda data, enc, att: raw_ages.append(time.time() - struct.unpack(">d", att)[0]),
                        raw=True)
    try:
        page = browser.new_context().new_page()
        page.add_init_script("localStorage.setItem('executive.tutorial.done','1'); localStorage.setItem('executive.mute','1');")
        page.goto(robot.url)
        page.wait_for_function("executivePage.frames.length > 0")
        start = page.evaluate("executivePage.frames.length")
        raw_ages.clear()
        deadline = time.monotonic() + seconds
        i = 0
        while time.monotonic() < deadline:
            robot.instruct(PAIR[i % 2])
            i += 1
        ages = page.evaluate(f"executivePage.frames.slice({start}).map(f => f.age)")
        render = robot.client.ask("view", {})["render"]
        return ages, list(raw_ages), render
    finally:
        robot.close()


def motion_time(moves: int, speed: float, camera: bool) -> float:
    lib = tempfile.mkdtemp(prefix="bench-gui-")
    robot = Robot(lib, speed=speed, camera=camera, page=False)
    try:
        robot.instruct("move to middle peg")
        t0 = time.perf_counter()
        for i in range(moves):
            robot.instruct(PAIR[i % 2])
        return time.perf_counter() - t0
    finally:
        robot.close()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=40, help="instructions per client (default 40)")
    ap.add_argument("--moves", type=int, default=6, help="moves in the camera-cost script (default 6)")
    ap.add_argument("--seconds", type=float, default=8.0, help="seconds of motion for frame ages (default 8)")
    args = ap.parse_args()
    if not os.path.exists(CHROMIUM):
        sys.exit(f"{CHROMIUM} is missing: apt-get install -y chromium")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
        try:
            shown, raw = latency(args.n, browser)
            ages, raw_ages, render = frame_ages(args.seconds, browser)
        finally:
            browser.close()
    via_server = ws_client(args.n)  # outside Playwright's event loop
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores (other work on the machine shows in p99)")
    print(f"{'row':<44} {'median':>8} {'p99':>8} {'max':>8} {'n':>5}   (ms)")
    print(f"{'page click -> ack shown (Chromium)':<44} {stats(shown)}")
    print(f"{'raw Zenoh client instruction -> ack':<44} {stats(raw)}")
    print(f"{'WebSocket client via the page server -> ack':<44} {stats(via_server)}   (the server's hop, no browser)")
    ratio = np.median(shown) / np.median(raw)
    print(f"{'  page / raw (median)':<44} {ratio:8.2f}   target <= 3  {'ok' if ratio <= 3 else 'MISSED'}")
    print(f"{'camera frame age, shown in the page':<44} {stats(ages)}   target <= 500 ms "
          f"{'ok' if ages and max(ages) <= 0.5 else 'MISSED (max)'}")
    print(f"{'camera frame age, raw Zenoh subscriber':<44} {stats(raw_ages)}")
    print(f"{'frames per second while moving (page)':<44} {len(ages) / args.seconds:8.2f}")
    print(f"daemon render + PNG per frame: median {render['median_ms']} ms, max {render['max_ms']} ms"
          f" over the last {render['frames']} frames")
    print(f"\n{'motion script (' + str(args.moves) + ' moves)':<34} {'camera on':>10} {'camera off':>11} {'slower':>8}")
    for speed in (0.0, 3.0):
        on = motion_time(args.moves, speed, True)
        off = motion_time(args.moves, speed, False)
        print(f"{'speed ' + str(speed):<34} {on:9.2f}s {off:10.2f}s {100 * (on / off - 1):7.1f}%")


if __name__ == "__main__":
    main()
