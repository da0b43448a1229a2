"""Zenoh session configuration for the daemon and its clients.

Defaults fit one machine: the daemon listens on loopback TCP, clients connect to it, and multicast
scouting is off (on these machines it adds seconds of start-up and finds nothing). Anything else —
routers, TLS, other hosts — goes into a Zenoh JSON5 file given with `--zenoh-config`, which then
replaces these defaults entirely so that what the file says is what runs.
"""

from __future__ import annotations

import argparse
import json
import os
import re
from collections.abc import Sequence
from typing import Literal

import zenoh

DEFAULT_ENDPOINT = "tcp/127.0.0.1:7447"
Role = Literal["daemon", "client"]


class ConfigError(ValueError):
    """A configuration a user gave that cannot work; the message names the option."""


#: the IP transports whose locator is HOST:PORT (the ones a newcomer types; others pass to Zenoh as given)
_IP_PROTOCOLS = ("tcp", "udp", "tls", "quic", "ws")
_HOST_PORT = re.compile(r"^(?P<host>\[[0-9A-Fa-f:.]+\]|[^\s:/\[\]]+):(?P<port>[0-9]+)$")


def check_endpoint(endpoint: str, option: str) -> str:
    """`endpoint` as Zenoh expects it (PROTOCOL/ADDRESS), else a ConfigError naming it and the valid form.

    Checked here because Zenoh's own refusal names a Rust source file, and two mistakes it accepts make a
    client wait its whole time-out for a daemon it can never reach: an IP endpoint without a port
    (`tcp/127.0.0.1`) and one with a port beyond 65535."""
    example = f"e.g. {option} {DEFAULT_ENDPOINT}"
    if not isinstance(endpoint, str) or not endpoint.strip():
        raise ConfigError(f"{option} needs an endpoint PROTOCOL/ADDRESS, {example}; got {endpoint!r}")
    if endpoint != endpoint.strip() or any(c.isspace() for c in endpoint):
        raise ConfigError(f"{option} {endpoint!r} contains white space; an endpoint is PROTOCOL/ADDRESS, {example}")
    protocol, slash, address = endpoint.partition("/")
    if not slash:
        hint = f" (did you mean {option} tcp/{endpoint}?)" if _HOST_PORT.match(endpoint) else ""
        raise ConfigError(f"{option} {endpoint!r} has no protocol; an endpoint is PROTOCOL/ADDRESS, {example}{hint}")
    if protocol.lower() in _IP_PROTOCOLS:
        locator = address.split("?", 1)[0].split("#", 1)[0]
        found = _HOST_PORT.match(locator)
        if found is None:
            raise ConfigError(f"{option} {endpoint!r}: a {protocol} endpoint is {protocol}/HOST:PORT, {example}")
        lowest = 0 if option == "--listen" else 1  # listening on port 0 takes any free port
        if not lowest <= int(found["port"]) <= 65535:
            raise ConfigError(f"{option} {endpoint!r}: port {found['port']} is not in {lowest}..65535, {example}")
    return endpoint


def _endpoints(value: str | Sequence[str] | None, option: str = "endpoint") -> list[str]:
    if value is None:
        return []
    return [check_endpoint(ep, option) for ep in ([value] if isinstance(value, str) else list(value))]


def make_config(role: Role = "client", *, listen: str | Sequence[str] | None = None,
                connect: str | Sequence[str] | None = None, zenoh_config: str | os.PathLike | None = None,
                mode: str = "peer") -> zenoh.Config:
    """A zenoh.Config for `role`; `zenoh_config` (a file) wins over everything and excludes listen/connect."""
    if role not in ("daemon", "client"):
        raise ConfigError(f"role must be 'daemon' or 'client', not {role!r}")
    if zenoh_config is not None:
        if listen is not None or connect is not None:
            raise ConfigError("--zenoh-config replaces every other Zenoh option; put the endpoints in the file"
                              " instead of also giving --listen/--connect")
        if not os.path.isfile(zenoh_config):
            raise ConfigError(f"--zenoh-config {os.fspath(zenoh_config)!r}: no such file")
        try:
            return zenoh.Config.from_file(os.fspath(zenoh_config))
        except Exception as exc:  # zenoh raises its own error type with the JSON5 position
            raise ConfigError(f"--zenoh-config {os.fspath(zenoh_config)!r}: {exc}") from None
    if role == "daemon":
        connect_eps = _endpoints(connect, "--connect")
        # a daemon that connects to a router needs no port of its own (two of them would fight for 7447)
        listen_eps = _endpoints(listen, "--listen") or ([] if connect_eps else [DEFAULT_ENDPOINT])
        if connect_eps and not listen_eps and mode == "peer":
            mode = "client"  # measured: a router forwards between its clients and peers, not peer to peer
    else:
        listen_eps = _endpoints(listen, "--listen")  # a client needs no open port
        connect_eps = _endpoints(connect, "--connect") or [DEFAULT_ENDPOINT]
    cfg = zenoh.Config()
    _insert(cfg, "mode", mode, "--mode")
    _insert(cfg, "listen/endpoints", listen_eps, "--listen")
    _insert(cfg, "connect/endpoints", connect_eps, "--connect")
    _insert(cfg, "scouting/multicast/enabled", False, "scouting")
    _insert(cfg, "scouting/delay", 0, "scouting")
    # Zenoh's shared memory (on by default) maps a 16 MiB pool per peer session once a payload over a
    # few KB arrives, and keeps it after the session closes: the daemon grew ≈16 MB per client that
    # ever sent a large request (measured; a soak of reconnecting clients grew without bound). The
    # payloads here are small JSON and a camera frame; loopback TCP carries them well.
    _insert(cfg, "transport/shared_memory/enabled", False, "shared memory")
    if role == "client":
        # a client started before its daemon retries quickly, so waiting on liveliness is not slowed
        # by Zenoh's default 1-4 s reconnection period
        _insert(cfg, "connect/retry", {"period_init_ms": 50, "period_max_ms": 500,
                                       "period_increase_factor": 2}, "connect retry")
    return cfg


def _insert(cfg: zenoh.Config, key: str, value: object, option: str) -> None:
    try:
        cfg.insert_json5(key, json.dumps(value))
    except Exception as exc:
        found = re.search(r'msg: "(.*?)"', str(exc))
        reason = (found.group(1) if found else str(exc)).split(" at /")[0]
        raise ConfigError(f"{option} {value!r}: {reason}") from None


def add_arguments(parser: argparse.ArgumentParser, role: Role) -> None:
    """The Zenoh options every command line of this role takes."""
    group = parser.add_argument_group("zenoh")
    if role == "daemon":
        group.add_argument("--listen", action="append", metavar="EP",
                           help=f"endpoint to listen on (repeatable; default {DEFAULT_ENDPOINT})")
    group.add_argument("--connect", action="append", metavar="EP",
                       help="endpoint to connect to (repeatable)"
                       + ("" if role == "daemon" else f"; default {DEFAULT_ENDPOINT}"))
    group.add_argument("--zenoh-config", metavar="FILE",
                       help="Zenoh JSON5 config file; replaces every other Zenoh option")


def config_from_args(args: argparse.Namespace, role: Role) -> zenoh.Config:
    return make_config(role, listen=getattr(args, "listen", None), connect=getattr(args, "connect", None),
                       zenoh_config=getattr(args, "zenoh_config", None))
