"""`executive router [--listen EP …] [--zenoh-config FILE]`: the fleet's Zenoh router.

Robots (`executive run … --connect EP`) and instructors (every client command's `--connect EP`) on
other machines connect to it and reach each other through it: Zenoh routes queries, publications
and liveliness by key (`l3d/<robot>/…`), so no robot needs to know where another one runs. It is the
same zenoh package in router mode (a deployment with zenohd may run that instead, with the same
file). The `--zenoh-config` file is the one the secure deployment uses (TLS, users, access control);
only its mode is set to router.
"""

from __future__ import annotations

import sys

from executive.errors import InputError

DEFAULT_LISTEN = "tcp/127.0.0.1:7447"


def register(sub) -> None:
    p = sub.add_parser("router")
    p.add_argument("--listen", action="append", metavar="EP",
                   help=f"endpoint to listen on (repeatable; default {DEFAULT_LISTEN})")
    p.add_argument("--connect", action="append", metavar="EP",
                   help="another router to connect to (a router mesh; repeatable)")
    p.add_argument("--zenoh-config", metavar="FILE", help="Zenoh JSON5 config file; replaces every other Zenoh option")
    p.add_argument("--quiet", action="store_true", help="no start/stop lines on stderr")
    p.set_defaults(func=run)


def router_config(listen=None, connect=None, zenoh_config=None):
    """The router's zenoh.Config: the daemon's defaults (scouting off) in router mode."""
    from executive.link import ConfigError, make_config
    try:
        if zenoh_config is not None:
            cfg = make_config("daemon", listen=listen, connect=connect, zenoh_config=zenoh_config)
            cfg.insert_json5("mode", '"router"')
            return cfg
        return make_config("daemon", listen=listen or [DEFAULT_LISTEN], connect=connect, mode="router")
    except ConfigError as exc:
        raise InputError(str(exc)) from exc


def run(args) -> int:
    from executive.link import ShutdownSignals
    signals = ShutdownSignals()  # before zenoh starts its threads (see executive/link/shutdown.py)
    import zenoh
    cfg = router_config(args.listen, args.connect, args.zenoh_config)
    try:
        session = zenoh.open(cfg)
    except Exception as exc:  # e.g. the port is taken
        raise InputError(f"the router could not start on {', '.join(args.listen or [DEFAULT_LISTEN])}: {exc}") from None
    where = args.zenoh_config or ", ".join(args.listen or [DEFAULT_LISTEN])
    if not args.quiet:
        print(f"executive: router on {where}; robots connect with `executive run SCENARIO --robot NAME --connect EP`",
              file=sys.stderr, flush=True)
    try:
        signals.wait()
    finally:
        session.close()
    if not args.quiet:
        print("executive: router stopped", file=sys.stderr, flush=True)
    return 0
