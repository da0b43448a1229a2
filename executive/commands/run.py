"""`executive run SCENARIO`: the daemon, serving the Zenoh interface until SIGINT/SIGTERM."""

from __future__ import annotations

import argparse
import logging
import sys

from executive.commands.common import add_world_options, noise_from, open_library, scenario_arg, scenario_help
from executive.errors import InputError
from executive.link import ConfigError, LinkError, add_arguments, config_from_args
from executive.link.keys import DEFAULT_ROBOT
from executive.scenario import ScenarioError


def register(sub) -> None:
    p = sub.add_parser("run", help="the daemon: load the scenario and serve the Zenoh interface")
    p.add_argument("scenario", metavar="SCENARIO", help=scenario_help("the world the daemon serves"))
    p.add_argument("--robot", default=DEFAULT_ROBOT, metavar="NAME",
                   help=f"the robot's name: the daemon serves the keys l3d/NAME/… and clients pick it with --robot"
                        f" (default {DEFAULT_ROBOT})")
    p.add_argument("--speed", type=float, default=3.0,
                   help="real-time factor for motion, so people can watch and interrupt (default 3; 0 = as fast as possible)")
    p.add_argument("--quiet", action="store_true", help="no log lines on stderr (errors only)")
    p.add_argument("--verbose", "-v", action="store_true",
                   help="developer diagnostics too (slow handlers, link details), with logger names")
    p.add_argument("--gui", dest="page", action="store_true",
                   help="also serve the teaching page (as `executive gui`) at http://--gui-host:--gui-port/")
    p.add_argument("--gui-host", default="127.0.0.1", help="the page's address (default 127.0.0.1)")
    p.add_argument("--gui-port", type=int, default=8080, help="the page's port (default 8080)")
    p.add_argument("--no-camera", action="store_true", help="publish no camera frames (to measure their cost)")
    p.add_argument("--fleet-offers", action=argparse.BooleanOptionalAction, default=None,
                   help="offer the other robots' skills during demonstrations (and pull one when accepted);"
                        " default: on behind a router (--connect), off otherwise")
    add_arguments(p, "daemon")
    add_world_options(p, window_flag="--window")
    p.set_defaults(func=run)


class _Terse(logging.Formatter):
    """'14:57:04 p01 instruction …'; problems say what they are ('14:57:09 warning: library write failed …')."""

    def format(self, record: logging.LogRecord) -> str:
        prefix = "" if record.levelno < logging.WARNING else f"{record.levelname.lower()}: "
        return f"{self.formatTime(record, '%H:%M:%S')} {prefix}{record.getMessage()}" + (
            "\n" + self.formatException(record.exc_info) if record.exc_info else "")


def _logging(args) -> None:
    """By default one line per command received (who, what, verdict) and real problems (a library write
    that fails, a command that could not be carried out); `-v` adds the developer diagnostics (e.g. a
    handler that was slow in Zenoh's callback thread) with logger names. `--quiet`: errors only."""
    if args.verbose:
        logging.basicConfig(level=logging.INFO, stream=sys.stderr,
                            format="%(asctime)s %(name)s %(levelname)s %(message)s")
        logging.getLogger("executive").setLevel(logging.DEBUG)
        return
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(_Terse())
    root = logging.getLogger()
    root.addHandler(handler)
    root.setLevel(logging.ERROR if args.quiet else logging.WARNING)
    logging.getLogger("executive.link").setLevel(logging.ERROR)  # timing diagnostics: behind -v
    if not args.quiet:
        logging.getLogger("executive.daemon.commands").setLevel(logging.INFO)


def run(args) -> int:
    from executive.link import ShutdownSignals
    from executive.session.daemon import Daemon

    # first, before Zenoh starts threads: SIGTERM/SIGINT are then taken synchronously by the loop
    signals = ShutdownSignals()
    if args.speed < 0:
        raise InputError("--speed must be >= 0 (0 = as fast as possible)")
    if args.page and args.zenoh_config:
        raise InputError("--gui with --zenoh-config: start the page yourself with `executive gui --zenoh-config FILE`")
    _logging(args)
    scenario = scenario_arg(args.scenario)
    try:
        config = config_from_args(args, "daemon")
    except ConfigError as exc:
        raise InputError(str(exc)) from exc
    library = open_library(args)
    if library.read_only:
        library.close()
        raise InputError(f"library {str(library.directory)!r} is read-only (its file system or permissions); the"
                         " daemon records every demonstration and run, so give it a writable --library")
    try:
        daemon = Daemon(scenario, library, robot=args.robot, zenoh_config=config, speed=args.speed,
                        seed=args.seed, goal=args.goal, noise=noise_from(args), gui=args.gui,
                        camera=not args.no_camera)
    except (LinkError, ScenarioError) as exc:
        library.close()
        raise InputError(str(exc)) from exc
    daemon.fleet.offer_fleet(args.fleet_offers if args.fleet_offers is not None else bool(args.connect))
    where = (args.zenoh_config or ", ".join(args.listen or ([] if args.connect else ["tcp/127.0.0.1:7447"]))
             + "".join(f" (via {ep})" for ep in args.connect or []))
    if not args.quiet:
        print(f"executive: serving {scenario.name} as l3d/{args.robot} on {where}; library {library.path}",
              file=sys.stderr, flush=True)
    page = None
    if args.page:
        from executive.commands import gui
        page = gui.spawn(robot=args.robot, connect=(args.listen or ["tcp/127.0.0.1:7447"])[0], host=args.gui_host,
                         port=args.gui_port, library=args.library, quiet=args.quiet)
        if not args.quiet:
            print(f"executive: the teaching page is at http://{args.gui_host}:{args.gui_port}/", file=sys.stderr, flush=True)
    try:
        daemon.serve(signals)
    finally:
        if page is not None:
            gui.stop(page)
        daemon.close()
    if not args.quiet:
        print("executive: stopped cleanly", file=sys.stderr, flush=True)
    return 0
