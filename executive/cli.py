"""The `executive` command line: global options, then one subcommand module per command.

Exit codes (PROTOCOL.md): 0 success, 2 usage or input error, 3 the robot needs help, 4 the task failed.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

from executive.errors import EXIT_INPUT, InputError

#: subcommand modules under executive.commands, in the order `--help` lists them
COMMANDS = ("run", "demonstrate", "learn", "execute", "library", "show", "log", "snapshot", "skills",
            "teach", "correct", "interrupt", "watch", "demo")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="executive", description=__doc__.splitlines()[0])
    parser.add_argument("--library", default=os.environ.get("EXECUTIVE_LIBRARY"),
                        help="task library directory (default: $EXECUTIVE_LIBRARY or the user's data directory)")
    parser.add_argument("--seed", type=int, default=0, help="seed for every random choice (default 0)")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        try:
            module = importlib.import_module(f"executive.commands.{name}")
        except ModuleNotFoundError as exc:
            if exc.name == f"executive.commands.{name}":
                continue  # not built yet
            raise
        module.register(sub)
    return parser


def _command_name(argv: list[str]) -> str | None:
    """The subcommand, found before anything heavy is imported (global options take one value)."""
    it = iter(argv)
    for token in it:
        if token in ("--library", "--seed"):
            next(it, None)
        elif not token.startswith("-"):
            return token
    return None


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if _command_name(argv) == "run":
        # Block SIGTERM/SIGINT before any thread exists (numpy's BLAS pool, Zenoh's runtime): every
        # thread inherits the mask, so the daemon's loop takes them synchronously and never misses one
        # (see executive/link/shutdown.py).
        import signal
        signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGTERM, signal.SIGINT})
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help(sys.stderr)
        return EXIT_INPUT
    try:
        return int(args.func(args) or 0)
    except InputError as exc:
        print(f"executive {args.command}: {exc}", file=sys.stderr)
        return EXIT_INPUT
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
