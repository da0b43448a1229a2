"""`executive secure init DIR`: users, TLS certificates and Zenoh configs for a secure deployment."""

from __future__ import annotations

import sys

from executive.errors import InputError


def register(sub) -> None:
    p = sub.add_parser("secure", help="generate a secure deployment (users, TLS certificates, Zenoh configs)")
    p.add_argument("action", choices=["init"])
    p.add_argument("directory")
    p.add_argument("--instructor", action="append", default=[], help="a user who may command (repeatable)")
    p.add_argument("--observer", action="append", default=[], help="a user who may only watch (repeatable)")
    p.add_argument("--robot", default="pr2")
    p.add_argument("--endpoint", default="tls/127.0.0.1:7447", help="the daemon's TLS endpoint")
    p.add_argument("--host", action="append", default=[], help="another name or address in the certificate")
    p.add_argument("--force", action="store_true", help="replace an existing deployment in DIRECTORY")
    p.set_defaults(func=run)


def run(args) -> int:
    from executive.link.secure import SecureInitError, init
    try:
        dep = init(args.directory, instructors=args.instructor, observers=args.observer, robot=args.robot,
                   endpoint=args.endpoint, hosts=args.host, force=args.force)
    except SecureInitError as exc:
        raise InputError(str(exc)) from exc
    print(f"daemon:  executive run SCENARIO --robot {dep.robot} --zenoh-config {dep.daemon_config}")
    for user in [*dep.instructors, *dep.observers]:
        role = "instructor" if user in dep.instructors else "observer"
        print(f"{role} {user}: --zenoh-config {dep.client_config(user)}"
              + (f" --instructor {user}" if role == "instructor" else ""))
    print(f"secrets (users.txt, tls/*.key, *.json5) are readable by their owner only; see docs/security.md",
          file=sys.stderr)
    return 0
