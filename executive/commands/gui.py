"""`executive gui`: the teaching page, a client of a running daemon (and `run --gui` starts it)."""

from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import threading
import time

from executive.errors import InputError
from executive.link import ConfigError, add_arguments, config_from_args
from executive.link.keys import DEFAULT_ROBOT, check_robot


def register(sub) -> None:
    p = sub.add_parser("gui", help="serve the teaching page (a browser client of a running daemon)",
                       description="Serves http://HOST:PORT/: teach, watch, correct and stop the robot from a"
                                   " browser. Any number of pages at once; the server is a Zenoh client of the"
                                   " daemon (`executive run`), so it may run on another machine.")
    p.add_argument("--robot", default=DEFAULT_ROBOT, help=f"robot name in the key prefix l3d/<robot> (default {DEFAULT_ROBOT})")
    p.add_argument("--host", default="127.0.0.1", help="address to serve the page on (default 127.0.0.1)")
    p.add_argument("--port", type=int, default=8080, help="port to serve the page on (default 8080)")
    p.add_argument("--quiet", action="store_true", help="no log lines on stderr")
    p.add_argument("--exit-with", type=int, metavar="PID", help=argparse.SUPPRESS)  # `run --gui`: the daemon's pid
    add_arguments(p, "client")
    p.set_defaults(func=run)


#: s between looks at whether the daemon that started this page server is still there
PARENT_POLL = 0.5


def exit_with(parent: int) -> None:
    """Stop (as on SIGTERM) once `parent` is gone: a daemon killed with SIGKILL cannot stop its page
    server, which would otherwise keep the port and show a page for a robot that is not there."""
    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(PARENT_POLL)
        os.kill(os.getpid(), signal.SIGTERM)  # uvicorn's own graceful shutdown
        time.sleep(10)
        os._exit(1)  # it did not stop: do not outlive the daemon anyway

    threading.Thread(target=watch, name="exit-with-daemon", daemon=True).start()


def run(args) -> int:
    # `run --gui` starts this command as a child of the daemon, whose signal mask blocks SIGTERM/SIGINT
    # (executive/cli.py); the mask is inherited, so take the signals back for uvicorn's own handling
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGTERM, signal.SIGINT})
    try:
        check_robot(args.robot)
    except ValueError as exc:
        raise InputError(str(exc)) from exc
    if not 0 < args.port < 65536:
        raise InputError(f"--port must be 1..65535, got {args.port}")
    try:
        config = config_from_args(args, "client")
    except ConfigError as exc:
        raise InputError(str(exc)) from exc
    from executive.gui.server import serve

    if args.exit_with is not None:
        exit_with(args.exit_with)

    if not args.quiet:
        print(f"executive gui: the teaching page for l3d/{args.robot} is at http://{args.host}:{args.port}/",
              file=sys.stderr, flush=True)
    serve(args.robot, config, args.host, args.port, quiet=args.quiet)
    return 0


def spawn(*, robot: str, connect: str, host: str, port: int, library: str | None, quiet: bool) -> subprocess.Popen:
    """`executive gui` as a child process of `executive run --gui` (the same code path as on its own)."""
    cmd = [sys.executable, "-m", "executive"]
    if library:
        cmd += ["--library", library]
    cmd += ["gui", "--robot", robot, "--connect", connect, "--host", host, "--port", str(port),
            "--exit-with", str(os.getpid())]
    if quiet:
        cmd.append("--quiet")
    return subprocess.Popen(cmd)


def stop(child: subprocess.Popen | None) -> None:
    if child is None or child.poll() is not None:
        return
    child.send_signal(signal.SIGTERM)
    try:
        child.wait(timeout=10)
    except subprocess.TimeoutExpired:
        child.kill()
        child.wait(timeout=10)
