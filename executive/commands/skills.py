"""`executive skills [SCENARIO]`: the basis behaviours' declared roles and conditions."""

from __future__ import annotations

from executive.commands.common import scenario_arg, scenario_help


def register(sub) -> None:
    p = sub.add_parser("skills", help="print the basis behaviours' roles, pre- and postconditions")
    p.add_argument("scenario", nargs="?", metavar="SCENARIO", help="only the verbs this world uses: "
                   + scenario_help("the world").split(": ", 1)[1])
    p.set_defaults(func=run)


def run(args) -> int:
    from executive.skills.catalog import SKILLS
    verbs = scenario_arg(args.scenario).verbs if args.scenario else tuple(SKILLS)
    for verb in verbs:
        if verb in SKILLS:
            print(SKILLS[verb].table())
            print()
    return 0
