"""`executive demonstrate SCENARIO --script FILE`: replay instruction scripts, record demonstrations."""

from __future__ import annotations

import sys

from executive.errors import EXIT_INPUT, InputError
from executive.commands.common import add_world_options, emit, make_world, open_library, scenario_arg, scenario_help
from executive.session.script import ScriptError, read_script
from executive.session.teaching import TeachingSession


def register(sub) -> None:
    p = sub.add_parser("demonstrate", help="replay instruction scripts in fresh worlds and record them")
    p.add_argument("scenario", metavar="SCENARIO", help=scenario_help("the world the scripts run in"))
    p.add_argument("--script", required=True, metavar="FILE",
                   help='JSON Lines file, one demonstration per line: {"task", "instructor", "initial",'
                        ' "instructions": [...]} (see README); blank lines and # comments are skipped, and a'
                        ' demonstration may go on over several lines')
    p.add_argument("--json", action="store_true", help="one JSON object per demonstration: {task, instructor, instructions, valid, bad,"
                        " undo, goal_reached, id, ...} instead of a summary line")
    p.add_argument("--show-tree", action="store_true", help="print the behaviour tree before running")
    p.add_argument("--verbose", "-v", action="store_true", help="print every instruction's outcome")
    add_world_options(p)
    p.set_defaults(func=run)


def run(args) -> int:
    scenario = scenario_arg(args.scenario)
    library = open_library(args)
    try:
        lines = read_script(args.script)
        shown = False
        for number, line in lines:
            if isinstance(line, ScriptError):
                print(f"executive demonstrate: {line}", file=sys.stderr)
                return EXIT_INPUT
            try:
                world = make_world(scenario, args, initial=line.initial, goal=line.goal or args.goal)
            except InputError as exc:  # an unknown object, fixture or goal: say which line named it
                raise InputError(f"{args.script}:{number}: {exc}") from exc
            try:
                session = TeachingSession(world, library, task=line.task or scenario.name,
                                          instructor=line.instructor, scenario=scenario.name,
                                          meta={"script": str(args.script), "line": number, "seed": args.seed})
                if args.show_tree and not shown:
                    print(session.runner.show())
                    shown = True
                session.start()
                for text in line.instructions:
                    result = session.command(text)
                    if args.verbose:
                        extra = f" ({result.reason})" if result.reason else ""
                        print(f"  {result.text}: {result.status}{extra}", file=sys.stderr)
                if line.finish:
                    summary = session.finish(keywords=line.keywords)
                else:
                    summary = session.summary()
                m = session.measures
                if args.json:
                    emit({**summary, "id": session.record_id, "sim_time": round(m.sim_time, 3),
                          "wall_time": round(m.wall_time, 3), "retries": m.retries, "complete": line.finish})
                else:
                    goal = "goal reached" if summary["goal_reached"] else "goal NOT reached"
                    print(f"{session.record_id} {summary['task']} {summary['instructor']}: "
                          f"{m.instructions} instructions, {m.valid} valid, {m.bad} bad, {m.undo} undo, "
                          f"{m.retries} retries, {goal}, sim {m.sim_time:.1f} s, wall {m.wall_time:.2f} s")
            finally:
                world.close()
    except ScriptError as exc:
        raise InputError(str(exc)) from exc
    finally:
        library.close()
    return 0
