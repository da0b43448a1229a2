"""The teaching page's latency and the camera's cost, measured side by side in one run (issue 9, acceptance 8).

    python bench/gui.py [--n 30] [--moves 6] [--seconds 8]

One daemon (speed 0) and its page server; four clients take turns, one instruction each per round,
every instruction a real move, SETTLE s of quiet before each:
- raw Zenoh client: LinkClient in this process, from sending the instruction to its ack;
- page, quiet: one real click on Send in headless Chromium (mouse down/up through Chromium's input
  pipeline, nothing else from Playwright until the outcome is in), timed by the page's own clocks:
  from the click event's timeStamp (when the browser took the input) to the ack entry in the DOM (a
  MutationObserver) and to the start of the frame that paints it (the next requestAnimationFrame).
  This is the acceptance figure: what a person's click costs;
- a plain WebSocket client of the page server (no browser): what the server's hop costs alone;
- Playwright-driven: `page.click('#send')` then `wait_for_function` (polling every animation frame)
  until the ack is in the log, timed in this process, and the same clicks by the page's clocks: what
  driving and watching the page with Playwright adds, to the figure and to the page itself.
Camera rows: frame age from the daemon's render (the frame's attachment) to the image shown by the
page (onload) and to a raw Zenoh subscriber, while the robot moves at 1x; render + PNG per frame; the
same motion script's wall time with the camera on and off (`run --no-camera`) at speed 0 and 3.
Targets: page ack <= 3x the raw client's (medians), frames <= 500 ms old.
"""

from __future__ import annotations

import argparse
import contextlib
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
#: s the pointer rests on Send before the press, and s the button is held down: a hand's click has
#: both (Playwright's `mouse.click` moves, presses and releases within a millisecond, so the frames the
#: hover and the press start were still being drawn when the release came, and it waited for them)
HOVER = 0.05
PRESS = 0.08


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


#: installed in the page before its own script: when each click on Send happened (the event's own
#: timeStamp, i.e. when the browser took the input, before any page code ran), when each ack entry
#: entered the log (a MutationObserver: the entry is in the DOM), and when the frame that paints it
#: began (the next requestAnimationFrame). Read once per round, after the page was left alone.
PROBE = """
localStorage.setItem('executive.tutorial.done', '1');
window.benchProbe = { clicks: [], acks: [], mark: null };
// the log entries after the mark (set before each action; the log drops its oldest entries past 500)
benchProbe.after = (kind, text) => {
  const out = [];
  for (let li = benchProbe.mark ? benchProbe.mark.nextElementSibling : document.getElementById('log').firstElementChild;
       li; li = li.nextElementSibling) if (li.classList.contains(kind) && li.textContent.includes(text)) out.push(li);
  return out.length > 0;
};
document.addEventListener('click', (e) => {
  if (e.target && e.target.id === 'send') benchProbe.clicks.push({ at: e.timeStamp, text: document.getElementById('instruction').value });
}, true);
new MutationObserver((records) => {
  const now = performance.now();
  for (const r of records) for (const n of r.addedNodes) {
    if (n.nodeType !== 1 || !n.classList.contains('ack')) continue;
    const entry = { text: n.textContent, dom: now, frame: null };
    benchProbe.acks.push(entry);
    requestAnimationFrame((t) => { entry.frame = performance.now(); });
  }
}).observe(document, { childList: true, subtree: true });
"""

#: one instruction per client in turn, each a real move (never to where the robot already is)
CYCLE = ("move to left peg", "move to middle peg", "move to right peg", "move to middle peg")


def mark(page) -> None:
    page.evaluate("benchProbe.mark = document.getElementById('log').lastElementChild")


def wait_success(page, text: str, timeout: float = 60.0) -> None:
    """Until the page's log shows `text: success` after the mark; polled, after the timed part."""
    page.wait_for_function("t => benchProbe.after('success', t + ': success')", arg=text,
                           timeout=timeout * 1000, polling=50)


def page_quiet(page, send_box: dict, text: str) -> tuple[float, float]:
    """A click as a person makes it, the page left alone while it is answered.

    One real click through Chromium's input pipeline (the pointer moved onto Send's centre, rests HOVER s,
    the button pressed PRESS s, via CDP Input.dispatchMouseEvent: no actionability checks, scrolling or
    waits), then nothing from
    Playwright until the outcome is in: the page's own clocks say when the click happened and when
    its ack was in the DOM and in a frame. Returns (click -> ack in the DOM, click -> ack's frame) in s."""
    mark(page)
    page.fill("#instruction", text)
    clicks = page.evaluate("benchProbe.clicks.length")
    page.mouse.move(send_box["x"] + send_box["width"] / 2, send_box["y"] + send_box["height"] / 2)
    time.sleep(HOVER)
    page.mouse.down()
    time.sleep(PRESS)
    page.mouse.up()  # the click: its event's timeStamp is this release
    time.sleep(0.15)  # quiet: no CDP traffic while the ack travels
    wait_success(page, text)
    return page_clocks(page, clicks, text)


def page_clocks(page, clicks: int, text: str) -> tuple[float, float]:
    """The page's own clocks for click number `clicks`: (click -> ack in the DOM, -> ack's frame), s."""
    click, ack = page.wait_for_function(  # once the ack's frame has begun too (after the timed part)
        """([k, t]) => { const a = benchProbe.acks.filter(a => a.text.includes(t)).pop();
                        return a && a.frame !== null && [benchProbe.clicks[k], a]; }""", arg=[clicks, text],
        polling=20, timeout=30_000).json_value()
    assert click is not None and click["text"] == text, click
    assert ack is not None and ack["dom"] > click["at"] and ack["frame"] is not None, (click, ack)
    return (ack["dom"] - click["at"]) / 1e3, (ack["frame"] - click["at"]) / 1e3


def page_driven(page, text: str) -> tuple[float, float]:
    """Playwright's own figure: from calling `page.click('#send')` (actionability checks, scrolling into
    view, the input events, its waits) until `wait_for_function` (polling in the page every animation
    frame) sees the ack in the log, timed in this process; and the page's own click -> ack in the DOM
    for the same click, which shows what Playwright's activity meanwhile costs the page (s, s)."""
    mark(page)
    page.fill("#instruction", text)
    clicks = page.evaluate("benchProbe.clicks.length")
    t0 = time.perf_counter()
    page.click("#send")
    page.wait_for_function("t => benchProbe.after('ack', t)", arg=text, polling="raf")
    took = time.perf_counter() - t0
    wait_success(page, text)
    return took, page_clocks(page, clicks, text)[0]


class WsClient:
    """A plain WebSocket client of the page server (no browser): what the server's hop costs alone."""

    def __init__(self, ws) -> None:
        self.ws = ws
        self.rid = 0

    def instruct(self, text: str) -> float:
        self.rid += 1
        t0, acks, done, ref = time.perf_counter(), {}, set(), None
        self.ws.send(json.dumps({"op": "send", "kind": "instruction", "rid": self.rid,
                                 "body": {"text": text, "instructor": "bench"}}))
        deadline = t0 + 60
        while time.perf_counter() < deadline:
            raw = self.ws.recv(timeout=60)
            if isinstance(raw, bytes):  # a camera frame
                continue
            m = json.loads(raw)
            if m["type"] == "feedback" and m["msg"]["kind"] == "ack":
                acks.setdefault(m["msg"]["ref"], time.perf_counter() - t0)
            elif m["type"] == "feedback" and m["msg"]["kind"] in ("success", "error"):
                done.add(m["msg"]["ref"])  # may come before the verdict's reply: the robot is fast at speed 0
            elif m["type"] == "reply" and m["rid"] == self.rid:
                assert m["reply"]["ok"], m["reply"]
                ref = m["reply"]["id"]
            if ref is not None and ref in done:
                return acks[ref]
        raise TimeoutError(f"no outcome of {text!r} through the page server within 60 s")


def latency(n: int, browser, speed: float = 0.0) -> dict[str, list[float]]:
    """Four clients of one daemon, interleaved round by round (same daemon state, load and moves)."""
    lib = tempfile.mkdtemp(prefix="bench-gui-")
    robot = Robot(lib, speed=speed)
    out: dict[str, list[float]] = {"dom": [], "frame": [], "driven": [], "driven_dom": [], "raw": [], "ws": []}
    from websockets.sync.client import connect

    stack = contextlib.ExitStack()
    try:
        page = browser.new_context().new_page()  # sound on, as a person has it (the cues are part of the cost)
        page.add_init_script(PROBE)
        page.goto(robot.url)
        page.wait_for_function("document.getElementById('conn').classList.contains('up')")
        page.fill("#instructor", "bench")
        send_box = page.locator("#send").bounding_box()
        ws = WsClient(stack.enter_context(connect(robot.url.replace("http", "ws") + "ws", max_size=None,
                                                  compression=None)))
        k = 0
        for _ in range(n):
            for client in ("page", "raw", "ws", "driven"):
                text = CYCLE[k % len(CYCLE)]
                k += 1
                time.sleep(SETTLE)
                if client == "page":
                    dom, frame = page_quiet(page, send_box, text)
                    out["dom"].append(dom)
                    out["frame"].append(frame)
                elif client == "raw":
                    out["raw"].append(robot.instruct(text))
                elif client == "ws":
                    out["ws"].append(ws.instruct(text))
                else:
                    took, dom = page_driven(page, text)
                    out["driven"].append(took)
                    out["driven_dom"].append(dom)
        return out
    finally:
        stack.close()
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
        loaded = time.monotonic()
        page.goto(robot.url)
        page.wait_for_function("executivePage.frames.length > 0")
        render_first = time.monotonic() - loaded  # acceptance 4: the camera view within 2 s of loading
        start = page.evaluate("executivePage.frames.length")
        raw_ages.clear()
        deadline = time.monotonic() + seconds
        i = 0
        while time.monotonic() < deadline:
            robot.instruct(PAIR[i % 2])
            i += 1
        ages = page.evaluate(f"executivePage.frames.slice({start}).map(f => f.age)")
        render = robot.client.ask("view", {})["render"]
        render["first_image_s"] = render_first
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
    ap.add_argument("--n", type=int, default=30, help="instructions per client (default 30)")
    ap.add_argument("--moves", type=int, default=6, help="moves in the camera-cost script (default 6)")
    ap.add_argument("--seconds", type=float, default=8.0, help="seconds of motion for frame ages (default 8)")
    args = ap.parse_args()
    if not os.path.exists(CHROMIUM):
        sys.exit(f"{CHROMIUM} is missing: apt-get install -y chromium")
    from playwright.sync_api import sync_playwright

    load0 = os.getloadavg()[0]
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
        try:
            lat = latency(args.n, browser)
            ages, raw_ages, render = frame_ages(args.seconds, browser)
        finally:
            browser.close()
    load1 = os.getloadavg()[0]
    print(f"load average {load0:.1f} at the start, {load1:.1f} after the latency and camera rows, on {os.cpu_count()} cores"
          " (other work on the machine shows in p99)")
    print(f"{'row':<52} {'median':>8} {'p99':>8} {'max':>8} {'n':>5}   (ms)")
    rows = [("raw Zenoh client: instruction -> ack", lat["raw"], ""),
            ("page: click -> ack in the DOM (Chromium)", lat["dom"], "the acceptance figure"),
            ("page: click -> ack's frame (Chromium)", lat["frame"], "+ the next animation frame"),
            ("WebSocket client via the page server -> ack", lat["ws"], "the server's hop, no browser"),
            ("Playwright click() -> wait_for_function sees ack", lat["driven"], "Playwright's own overhead included"),
            ("  same clicks, page clocks: click -> ack in DOM", lat["driven_dom"], "while Playwright polls the page")]
    for name, values, note in rows:
        print(f"{name:<52} {stats(values)}   {note}")
    ratio = np.median(lat["dom"]) / np.median(lat["raw"])
    print(f"{'  page (DOM) / raw, medians':<52} {ratio:8.2f}   target <= 3  {'ok' if ratio <= 3 else 'MISSED'}")
    print(f"{'camera frame age, shown in the page':<52} {stats(ages)}   target <= 500 ms "
          f"{'ok' if ages and max(ages) <= 0.5 else 'MISSED (max)'}")
    print(f"{'camera frame age, raw Zenoh subscriber':<52} {stats(raw_ages)}")
    print(f"{'frames per second while moving (page)':<52} {len(ages) / args.seconds:8.2f}")
    first = render["first_image_s"]
    print(f"{'first camera image after page.goto (s)':<52} {first:8.2f}   target <= 2 s  {'ok' if first <= 2 else 'MISSED'}")
    print(f"daemon render + PNG per frame: median {render['median_ms']} ms, max {render['max_ms']} ms"
          f" over the last {render['frames']} frames")
    print(f"\n{'motion script (' + str(args.moves) + ' moves)':<34} {'camera on':>10} {'camera off':>11} {'slower':>8}")
    for speed in (0.0, 3.0):
        on = motion_time(args.moves, speed, True)
        off = motion_time(args.moves, speed, False)
        print(f"{'speed ' + str(speed):<34} {on:9.2f}s {off:10.2f}s {100 * (on / off - 1):7.1f}%")


if __name__ == "__main__":
    main()
