"""The `executive` command line: global options, then one subcommand module per command.

Exit codes (PROTOCOL.md): 0 success, 1 internal error (a bug: please report it), 2 usage or input
error, 3 the robot needs help, 4 the task failed.

Start-up is kept short (people type `interrupt pause` while the robot moves): only the module of the
command being run is imported; every other command is a stub that carries its one-line description,
so `executive --help` imports neither PyBullet nor the decision layer.
"""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import os
import sys

from executive.errors import EXIT_INPUT, EXIT_INTERNAL, ExecutiveError

#: subcommand → one-line description, in the order `--help` lists them. This table is the one place
#: the descriptions live: a command's own module is imported only when that command runs.
COMMANDS: dict[str, str] = {
    "run": "the daemon: load a scenario and serve the Zenoh interface until SIGINT/SIGTERM",
    "demonstrate": "replay instruction scripts in fresh worlds and record each as a demonstration",
    "learn": "learn a task's influence diagram(s) from every stored demonstration and correction",
    "execute": "run a task autonomously with its learned diagram (here, or on a daemon with --connect)",
    "library": "list what the task library holds: demonstrations, executions, diagrams",
    "show": "print a learned diagram (task or subtask): structure and tables, or dot/bifxml/json",
    "log": "print one record's steps, help requests and corrections (any id `library` lists)",
    "snapshot": "write the robot's head-camera view of a scenario as a PNG",
    "skills": "print the basis behaviours' roles, pre- and postconditions",
    "teach": "send instructions to a running daemon (at a prompt, or one instruction)",
    "correct": "send a correction to a daemon's autonomous run and wait for its outcome",
    "interrupt": "pause, resume or stop the robot of a running daemon",
    "watch": "print a running daemon's feedback and state as they arrive",
    "gui": "serve the teaching page: a web client of a running daemon",
    "secure": "generate a secure deployment: users, TLS certificates, the daemon's and clients' Zenoh configs",
    "demo": "the main job: teach, learn, execute and correct a whole study on an embedded daemon",
    "replay": "step through a recorded demonstration or execution in simulation (check, pictures, HTML)",
    "correct-at": "correct an ended execution at step K after the fact, and run on from there",
    "report": "write the studies' HTML report with plots next to the seed's numbers",
    "router": "run a Zenoh router that robots and instructors on other machines connect to (a fleet)",
    "robots": "list the live robots behind a router (or one daemon) with their scenario, mode and task",
}

class _Subparsers:
    """What a command module's `register(sub)` sees: `add_parser` with the description from COMMANDS."""

    def __init__(self, sub) -> None:
        self._sub = sub

    def add_parser(self, name: str, **kwargs):
        kwargs["help"] = COMMANDS.get(name, kwargs.get("help"))
        kwargs.setdefault("description", kwargs["help"])
        parser = self._sub.add_parser(name, **kwargs)
        add_global_options(parser, after=True)
        return parser


def add_global_options(parser: argparse.ArgumentParser, *, after: bool = False) -> None:
    """--library and --seed, before the command (`executive --library DIR demonstrate …`) or after it
    (`executive demonstrate hanoi --script F --library DIR`, as people type them). After the command they
    default to SUPPRESS, so a value given before it is kept when none is given after."""
    default = argparse.SUPPRESS if after else None
    group = parser.add_argument_group("global options (also accepted before the command)") if after else parser
    group.add_argument("--library", metavar="DIR", default=default if after else os.environ.get("EXECUTIVE_LIBRARY"),
                       help="task library directory (default: $EXECUTIVE_LIBRARY or the user's data directory)")
    group.add_argument("--seed", metavar="N", type=int, default=default if after else 0,
                       help="seed for every random choice (default 0)")


def _available(name: str) -> bool:
    return importlib.util.find_spec(f"executive.commands.{name.replace('-', '_')}") is not None


def build_parser(command: str | None = None, *, every: bool = False) -> argparse.ArgumentParser:
    """The parser; only `command`'s module is imported (`every`: all of them, e.g. for tests)."""
    parser = argparse.ArgumentParser(prog="executive", description=__doc__.splitlines()[0],
                                     epilog="`executive COMMAND --help` explains a command's options.")
    add_global_options(parser)
    parser.add_argument("-v", "--verbose", dest="trace", action="store_true",
                        help="print the traceback of an internal error")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    wrapped = _Subparsers(sub)
    for name, description in COMMANDS.items():
        if not _available(name):
            continue  # not built yet
        if every or name == command:
            importlib.import_module(f"executive.commands.{name.replace('-', '_')}").register(wrapped)
        else:
            sub.add_parser(name, help=description, add_help=False)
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


class _QuietBanner:
    """A meta-path finder that imports PyBullet with its C-level banner ("pybullet build time: …",
    written to fd 2 by the extension's init) sent nowhere: nothing prints that the user did not ask for."""

    def find_spec(self, name, path=None, target=None):
        if name != "pybullet":
            return None
        sys.meta_path.remove(self)
        try:
            spec = importlib.util.find_spec(name)
        finally:
            sys.meta_path.insert(0, self)
        if spec is not None and spec.loader is not None:
            spec.loader = _Muted(spec.loader)
        return spec


class _Muted:
    def __init__(self, loader) -> None:
        self._loader = loader

    def create_module(self, spec):
        with _stderr_to_devnull():
            return self._loader.create_module(spec)

    def exec_module(self, module) -> None:
        with _stderr_to_devnull():
            self._loader.exec_module(module)


class _stderr_to_devnull:
    def __enter__(self) -> None:
        sys.stderr.flush()
        self._saved = os.dup(2)
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, 2)
        os.close(null)

    def __exit__(self, *exc: object) -> None:
        os.dup2(self._saved, 2)
        os.close(self._saved)


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if not any(isinstance(f, _QuietBanner) for f in sys.meta_path):
        sys.meta_path.insert(0, _QuietBanner())
    command = _command_name(argv)
    if command == "run":
        # Block SIGTERM/SIGINT before any thread exists (numpy's BLAS pool, Zenoh's runtime): every
        # thread inherits the mask, so the daemon's loop takes them synchronously and never misses one
        # (see executive/link/shutdown.py).
        import signal
        signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGTERM, signal.SIGINT})
    parser = build_parser(command if command in COMMANDS else None)
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help(sys.stderr)
        return EXIT_INPUT
    try:
        return int(args.func(args) or 0)
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:  # `executive show hanoi | head`: the reader had enough
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except ExecutiveError as exc:
        if exc.exit_code == EXIT_INPUT:
            print(f"executive {args.command}: {exc}", file=sys.stderr)
            return EXIT_INPUT
        return _internal(args, exc)
    except Exception as exc:  # a bug: never reported as the user's input error
        return _internal(args, exc)


def _internal(args, exc: BaseException) -> int:
    if args.trace or getattr(args, "verbose", False):
        import traceback
        traceback.print_exception(exc, file=sys.stderr)
    print(f"executive {args.command}: internal error, please report it: {type(exc).__name__}: {exc}"
          + ("" if args.trace else " (run with `executive -v …` for the traceback)"), file=sys.stderr)
    return EXIT_INTERNAL


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
