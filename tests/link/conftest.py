"""Fixtures for the link tests: a free loopback port, the toy daemon as a real process, clients."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
from pathlib import Path

import pytest

from executive.link import LinkClient, make_config

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]


def free_endpoint() -> str:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return f"tcp/127.0.0.1:{s.getsockname()[1]}"


class Daemon:
    """The toy daemon process; `stop()` always leaves no child behind."""

    def __init__(self, robot: str = "pr2") -> None:
        self.robot = robot
        self.endpoint = free_endpoint()
        env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
        self.proc = subprocess.Popen(
            [sys.executable, str(HERE / "echo_daemon.py"), "--listen", self.endpoint, "--robot", robot],
            env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)

    def client(self) -> LinkClient:
        return LinkClient(self.robot, make_config("client", connect=self.endpoint))

    def signal(self, sig: int) -> None:
        self.proc.send_signal(sig)

    def stop(self) -> None:
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGKILL)
        self.proc.communicate(timeout=30)


@pytest.fixture(scope="module")
def daemon():
    d = Daemon()
    yield d
    d.stop()


@pytest.fixture
def fresh_daemon():
    d = Daemon()
    yield d
    d.stop()


@pytest.fixture
def client(daemon):
    c = daemon.client()
    assert c.wait_for_daemon(20), "the toy daemon never declared its liveliness token"
    yield c
    c.close()
