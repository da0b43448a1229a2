"""`executive skills [SCENARIO]`: the basis behaviours' declared roles and conditions."""

from __future__ import annotations

from executive.commands.common import scenario_arg
from executive.skills.catalog import SKILLS


def register(sub) -> None:
    p = sub.add_parser("skills", help="print the basis behaviours' roles, pre- and postconditions")
    p.add_argument("scenario", nargs="?", help="only the verbs this scenario uses")
    p.set_defaults(func=run)


def run(args) -> int:
    verbs = scenario_arg(args.scenario).verbs if args.scenario else tuple(SKILLS)
    for verb in verbs:
        if verb in SKILLS:
            print(SKILLS[verb].table())
            print()
    return 0
