"""`executive execute SCENARIO`: run the task autonomously in simulation with its learned diagram."""

from __future__ import annotations

from executive.commands.common import add_world_options, emit, make_world, open_library, parse_initial, scenario_arg
from executive.errors import EXIT_FAILED, EXIT_HELP, InputError
from executive.session.execution import ExecutionSession
from executive.session.learning import NothingToLearn, load_policy, saver


def register(sub) -> None:
    p = sub.add_parser("execute", help="run the task autonomously, deciding with the learned diagram")
    p.add_argument("scenario")
    p.add_argument("--task", help="task name (default: the scenario's name)")
    p.add_argument("--initial", help="JSON object: movable object → fixture it starts on")
    p.add_argument("--max-steps", type=int, default=200)
    p.add_argument("--json", action="store_true")
    p.add_argument("--instructor", help="use this instructor's diagram")
    add_world_options(p)
    p.set_defaults(func=run)


def run(args) -> int:
    if args.max_steps < 1:
        raise InputError("--max-steps must be at least 1")
    scenario = scenario_arg(args.scenario)
    task = args.task or scenario.name
    initial = parse_initial(args.initial)
    library = open_library(args)
    try:
        try:
            policy = load_policy(library, task, instructor=args.instructor)
        except NothingToLearn as exc:
            raise InputError(str(exc)) from exc
        world = make_world(scenario, args, initial=initial)
        try:
            session = ExecutionSession(world, policy, library, task=task, scenario=scenario.name,
                                       instructor=args.instructor, max_steps=args.max_steps,
                                       on_diagram_update=saver(library, task, policy, args.instructor),
                                       meta={"initial": initial, "seed": args.seed})
            session.start()
            session.run()
            out = session.to_json()
        finally:
            world.close()
    finally:
        library.close()
    if args.json:
        emit(out)
    else:
        for i, s in enumerate(out["steps"], 1):
            print(f"{i:3d}. [{s['chosen_by']}] {s['instruction']}: {s['result']}")
        extra = f" ({out['reason']}{': ' + ', '.join(out['options']) if out['options'] else ''})" if out["reason"] else ""
        print(f"outcome: {out['outcome']}{extra}; goal {'reached' if out['goal_reached'] else 'not reached'}")
    return {"success": 0, "needs_help": EXIT_HELP}.get(out["outcome"], EXIT_FAILED)
