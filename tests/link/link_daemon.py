"""The toy daemon as a process for the link tests (a uniquely named module: conftest names collide)."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
from pathlib import Path

from executive.link import LinkClient, make_config

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]


def free_endpoint() -> str:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return f"tcp/127.0.0.1:{s.getsockname()[1]}"


class Daemon:
    """The toy daemon process; `stop()` always leaves no child behind."""

    def __init__(self, robot: str = "pr2", endpoint: str | None = None) -> None:
        self.robot = robot
        self.endpoint = endpoint or free_endpoint()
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
