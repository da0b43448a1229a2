"""`executive skills [SCENARIO]`: the basis behaviours' declared roles and conditions."""

from __future__ import annotations

from executive.commands.common import scenario_arg, scenario_help


def register(sub) -> None:
    p = sub.add_parser("skills", help="print the basis behaviours' roles, pre- and postconditions")
    p.add_argument("scenario", nargs="?", metavar="SCENARIO", help="only the verbs this world uses (its domain's"
                   " behaviours included): " + scenario_help("the world").split(": ", 1)[1])
    p.set_defaults(func=run)


def run(args) -> int:
    from executive.skills.catalog import load_all, load_for
    if args.scenario:
        skills = load_for(scenario_arg(args.scenario))
    else:
        skills = list(load_all().values())
    for skill in skills:
        print(skill.spec.table())
        print()
    return 0
