"""Real parts for the page tests: the daemon (`executive run`), the page server (`executive gui`), both
separate processes on free loopback ports, and Debian's Chromium driven by Playwright."""

from __future__ import annotations

import contextlib
import json
import signal
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

from tests.system_packages import ensure_debian

ARTEFACTS = Path(__file__).parent / "artefacts"
CHROMIUM = "/usr/bin/chromium"


def ensure_chromium() -> str:
    """Debian's chromium, installed with apt-get when missing; fails (never skips) saying what to install
    (and that Playwright's own browser download is not used)."""
    return ensure_debian(CHROMIUM, "chromium", "the page tests (Playwright; its own browser download is not used)")


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def health(url: str) -> dict | None:
    """The page server's `/health` at `url`, or None when nothing answers there."""
    try:
        with urllib.request.urlopen(url + "health", timeout=2) as r:
            return json.loads(r.read())
    except OSError:
        return None


class PageServer:
    """`executive gui --connect EP` as a process; `url` once `/health` says the daemon is seen."""

    def __init__(self, endpoint: str, *, robot: str = "pr2") -> None:
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}/"
        self.proc = subprocess.Popen([sys.executable, "-m", "executive", "gui", "--robot", robot, "--connect", endpoint,
                                      "--port", str(self.port), "--quiet"],
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)

    def wait_ready(self, timeout: float = 60.0) -> dict:
        deadline = time.monotonic() + timeout
        last = None
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                raise AssertionError(f"executive gui exited {self.proc.returncode}: {self.proc.stderr.read()}")
            try:
                with urllib.request.urlopen(self.url + "health", timeout=2) as r:
                    last = json.loads(r.read())
                if last["alive"]:
                    return last
            except OSError:
                pass
            time.sleep(0.1)
        raise AssertionError(f"the page server did not see the daemon within {timeout} s (last health: {last})")

    def close(self) -> None:
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                self.proc.kill()
        self.proc.communicate(timeout=15)


@contextlib.contextmanager
def robot_and_page(library: Path, scenario: str = "hanoi", speed: float = 0.0):
    """A daemon of `scenario` on `library` (a real `executive run` process) and, started after it as
    `run --gui` starts one, its page server: yields (daemon, server), both stopped after."""
    from daemon_helpers import DaemonProcess  # tests/daemon, put on sys.path by this folder's conftest
    daemon = DaemonProcess(library, scenario, speed=speed)
    server = None
    try:
        daemon.client(60)
        server = PageServer(daemon.endpoint)
        server.wait_ready(90)
        yield daemon, server
    finally:
        if server is not None:
            server.close()
        daemon.close()


def new_page(browser, url: str, *, width: int = 1280, height: int = 800, tutorial_seen: bool = True):
    """A page in a fresh browser context (its own localStorage); the tutorial marked as seen unless asked."""
    context = browser.new_context(viewport={"width": width, "height": height})
    if tutorial_seen:
        context.add_init_script("localStorage.setItem('executive.tutorial.done', '1');")
    context.add_init_script("localStorage.setItem('executive.mute', '1');")  # no audio device in CI
    page = context.new_page()
    page.goto(url)
    return page


def log_texts(page) -> list[str]:
    return page.get_by_role("log").locator("li").all_inner_texts()


def wait_log(page, predicate, timeout: float = 60.0, after: int = 0) -> str:
    """The first log entry (from index `after`) satisfying `predicate`; fails with the log's tail."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        for text in log_texts(page)[after:]:
            if predicate(text):
                return text
        page.wait_for_timeout(100)
    raise AssertionError(f"no matching log entry within {timeout} s; last entries: {log_texts(page)[-6:]}")


def click_instruction(page, verb: str, *words: str) -> None:
    """Build an instruction with the buttons (verb, then each word as it is offered) and press Send."""
    page.get_by_role("button", name=verb, exact=True).click()
    for word in words:
        page.get_by_role("group", name="Choices").get_by_role("button", name=word, exact=True).click()
    built = " ".join((verb, *words))
    page.wait_for_function("t => document.getElementById('built').textContent.trim() === t", arg=built)
    page.get_by_role("button", name="Send", exact=True).click()


def send_and_wait(page, verb: str, *words: str, timeout: float = 90.0) -> str:
    """Click an instruction and wait for its success (or error) entry in the log."""
    n = len(log_texts(page))
    click_instruction(page, verb, *words)
    text = " ".join((verb, *words))
    return wait_log(page, lambda t: text in t and (t.startswith("SUCCESS") or t.startswith("ERROR")
                                                   or t.startswith("REFUSED")), timeout, after=n)
