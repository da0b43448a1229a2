"""A real router and real daemons behind it, as separate processes on loopback (tests and bench/fleet.py)."""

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


def _stop(proc: subprocess.Popen, sig=signal.SIGTERM) -> None:
    if proc.poll() is None:
        proc.send_signal(sig)
    try:
        proc.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()


class Router:
    def __init__(self) -> None:
        self.endpoint = free_endpoint()
        self.proc = subprocess.Popen([sys.executable, "-m", "executive", "router", "--listen", self.endpoint, "--quiet"],
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.wait_ready()

    def wait_ready(self, timeout: float = 60.0) -> None:
        """Until the router accepts TCP (a Zenoh *client* session, unlike a peer, fails at once without it)."""
        host, port = self.endpoint.removeprefix("tcp/").rsplit(":", 1)
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if self.proc.poll() is not None:
                raise AssertionError(f"the router exited {self.proc.returncode}: {self.proc.stderr.read()}")
            with socket.socket() as s:
                if s.connect_ex((host, int(port))) == 0:
                    return
            time.sleep(0.05)
        raise AssertionError(f"the router did not listen on {self.endpoint} within {timeout} s")

    def client(self, robot: str, timeout: float = 60.0, **kw) -> LinkClient:
        c = LinkClient(robot, make_config("client", connect=self.endpoint), **kw)
        if not c.wait_for_daemon(timeout):
            c.close()
            raise AssertionError(f"robot {robot!r} not alive behind the router after {timeout} s")
        return c

    def close(self) -> None:
        _stop(self.proc)


class RobotProcess:
    """`executive run SCENARIO --robot NAME --connect ROUTER` (no port of its own)."""

    def __init__(self, router: Router, robot: str, scenario: str, library, *, listen: str | None = None) -> None:
        self.robot, self.library = robot, library
        cmd = [sys.executable, "-m", "executive", "--library", str(library), "run", scenario, "--robot", robot,
               "--connect", router.endpoint, "--speed", "0", "--no-camera", "--quiet"]
        if listen:
            cmd += ["--listen", listen]
        self.proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)

    def kill(self) -> None:
        self.proc.send_signal(signal.SIGKILL)
        self.proc.wait(timeout=30)

    def close(self) -> None:
        _stop(self.proc)


def executive(*args, library=None, timeout=300):
    cmd = [sys.executable, "-m", "executive"] + (["--library", str(library)] if library is not None else [])
    return subprocess.run(cmd + [str(a) for a in args], capture_output=True, text=True, timeout=timeout)


def json_lines(text: str) -> list[dict]:
    return [json.loads(line) for line in text.splitlines() if line.strip()]


def wait_until(predicate, timeout: float, period: float = 0.02):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        value = predicate()
        if value:
            return value
        time.sleep(period)
    return predicate()
