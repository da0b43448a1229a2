"""The real daemon (`executive run`) as a separate process, and a client talking to it over Zenoh."""

from __future__ import annotations

import json
import signal
import socket
import subprocess
import sys
import time

from executive.link import LinkClient, make_config


def free_endpoint() -> str:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return f"tcp/127.0.0.1:{s.getsockname()[1]}"


class DaemonProcess:
    def __init__(self, library, scenario: str = "hanoi", *, speed: float = 0.0, extra: list[str] | None = None) -> None:
        self.library = library
        self.endpoint = free_endpoint()
        cmd = [sys.executable, "-m", "executive", "--library", str(library), "run", scenario,
               "--listen", self.endpoint, "--speed", str(speed), "--quiet", *(extra or [])]
        self.proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.clients: list[LinkClient] = []

    def client(self, timeout: float = 30.0) -> LinkClient:
        c = LinkClient("pr2", make_config("client", connect=self.endpoint))
        self.clients.append(c)
        if not c.wait_for_daemon(timeout):
            raise AssertionError(f"daemon not alive after {timeout} s: {self.proc.poll()} {self.stderr()}")
        return c

    def stderr(self) -> str:
        if self.proc.poll() is None:
            return ""
        return self.proc.stderr.read()

    def kill(self) -> None:
        self.proc.send_signal(signal.SIGKILL)
        self.proc.wait(timeout=30)

    def terminate(self, timeout: float = 30.0) -> int:
        self.proc.send_signal(signal.SIGTERM)
        return self.proc.wait(timeout=timeout)

    def close(self) -> None:
        for c in self.clients:
            c.close()
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGKILL)
        self.proc.communicate(timeout=30)


def get(sub, timeout):
    """The next message, or None after `timeout` seconds."""
    try:
        return sub.get(max(timeout, 0.0))
    except TimeoutError:
        return None


def instruct(client: LinkClient, text: str, instructor: str = "p01", timeout: float = 60.0) -> tuple[dict, list[dict]]:
    """Send one instruction; return the verdict and every feedback message about it up to its result."""
    fb = client.feedback()
    verdict = client.instruction(text, instructor, timeout=10)
    if not verdict["ok"]:
        return verdict, []
    msgs = []
    deadline = time.time() + timeout
    while time.time() < deadline:
        msg = get(fb, deadline - time.time())
        if msg is None:
            break
        if msg.get("ref") == verdict["id"]:
            msgs.append(msg)
            if msg["kind"] in ("success", "error"):
                break
    return verdict, msgs


def control(client: LinkClient, action: str, task: str | None = None, instructor: str | None = None) -> dict:
    return client.demonstration(action, task, instructor, timeout=30)


def library_json(library) -> list[dict]:
    proc = subprocess.run([sys.executable, "-m", "executive", "--library", str(library), "library", "--json"],
                          capture_output=True, text=True, timeout=120, check=True)
    return [json.loads(line) for line in proc.stdout.splitlines() if line.strip()]
