"""`executive execute SCENARIO`: run the task autonomously with its learned diagram.

Two places to run it: here, in a simulation of this process's own (`execute SCENARIO`), or on a
running daemon (`execute --connect EP`, the daemon's world and library), where this command is a
client that follows the run to its end, prints each help request as it comes and reads the
instructor's correction at a prompt. Both exit 0 (success, the goal reached), 3 (the robot needs help) or 4
(failed, or ended short of the goal).
"""

from __future__ import annotations

import sys

from executive.commands.common import (
    add_world_options, canonical_initial, emit, make_world, open_library, parse_initial, scenario_arg, scenario_help)
from executive.errors import EXIT_FAILED, EXIT_HELP, EXIT_INPUT, InputError


def register(sub) -> None:
    p = sub.add_parser("execute", epilog="On a daemon: `executive execute --connect tcp/127.0.0.1:7447 --task hanoi`"
                       " (the daemon's scenario; SCENARIO may be left out). Exit codes: 0 success, 2 bad input or a"
                       " refused start, 3 the robot needs help (left waiting for a correction), 4 the task failed (or the run"
                       " ended without reaching the goal).")
    p.add_argument("scenario", nargs="?", metavar="SCENARIO",
                   help=scenario_help("the world to simulate here") + "; not needed with --connect")
    p.add_argument("--task", help="task name (default: the scenario's name)")
    p.add_argument("--initial", metavar="JSON",
                   help='the start state: a JSON object movable object → fixture, e.g. {"blue disk": "middle peg"}'
                        " (objects not named keep the scenario's default)")
    p.add_argument("--max-steps", type=int, default=200, metavar="N",
                   help="stop as failed (reason max_steps) after this many steps (default 200)")
    p.add_argument("--json", action="store_true",
                   help="print one JSON object {outcome, goal_reached, reason, options, steps, final_state}"
                        " instead of the step list")
    p.add_argument("--instructor", help="decide with this instructor's own diagram (their order and layout);"
                                        " with --connect also the name corrections are recorded under")
    add_world_options(p)
    link = p.add_argument_group("on a running daemon (a client; the world options above do not apply)")
    from executive.link.keys import DEFAULT_ROBOT
    link.add_argument("--connect", action="append", metavar="EP",
                      help="run on the daemon at this Zenoh endpoint (repeatable), e.g. tcp/127.0.0.1:7447")
    link.add_argument("--zenoh-config", metavar="FILE", help="run on a daemon reached with this Zenoh JSON5 config")
    link.add_argument("--robot", default=DEFAULT_ROBOT, metavar="NAME",
                      help=f"the daemon's robot name, key prefix l3d/NAME (default {DEFAULT_ROBOT})")
    link.add_argument("--timeout", type=float, default=10.0, metavar="S",
                      help="seconds to wait for the daemon to appear and to answer (default 10)")
    link.add_argument("--no-prompt", action="store_true",
                      help="at a help request, print it and exit 3 instead of asking for a correction")
    p.set_defaults(func=run)


def run(args) -> int:
    if args.max_steps < 1:
        raise InputError(f"--max-steps must be at least 1, got {args.max_steps}")
    if args.connect or args.zenoh_config:
        return _on_daemon(args)
    if not args.scenario:
        raise InputError("give SCENARIO to run here (" + ", ".join(_known()) + "), or --connect EP to run on a daemon")
    return _here(args)


def _known() -> list[str]:
    from executive.commands.common import known_scenarios
    return known_scenarios()


def _on_daemon(args) -> int:
    from executive.commands.clients import connect, follow_run, send
    given = [f"--{name.replace('_', '-')}" for name in ("gui", "goal") if getattr(args, name)]
    given += [f"--{name.replace('_', '-')}" for name in ("grasp_failure", "misdetection") if getattr(args, name)]
    if given:
        raise InputError(f"{', '.join(given)} set(s) up a world here; with --connect the daemon's world is used"
                         " (give them to `executive run`)")
    initial = parse_initial(args.initial)
    client = connect(args)
    try:
        task = args.task or args.scenario
        if task is None:
            raise InputError("give --task (or SCENARIO, whose name is the task's) for the run on the daemon")
        if initial:  # names as the daemon's world spells them (case-insensitive, as in the language)
            from executive.link import NoReply
            try:
                vocab = client.ask("vocabulary", {}, args.timeout)
            except NoReply:
                vocab = {}
            if vocab.get("ok"):
                initial = canonical_initial(initial, vocab.get("objects", []), vocab.get("fixtures", []))
        payload = {"task": task, "initial": initial, "max_steps": args.max_steps}
        if args.instructor:
            payload["instructor"] = args.instructor
        verdict = send(client, "execute", payload, args.timeout)
        if not verdict["ok"]:
            print(f"executive execute: refused: {verdict['error']}", file=sys.stderr)
            return EXIT_INPUT
        if not args.json:
            print(f"autonomous run {verdict['id']} of {task} started on l3d/{args.robot}", flush=True)
        return follow_run(client, verdict["id"], instructor=args.instructor or "operator", timeout=args.timeout,
                          prompt=not args.no_prompt, as_json=args.json)
    finally:
        client.close()


def _here(args) -> int:
    from executive.session.execution import ExecutionSession
    from executive.session.learning import NothingToLearn, load_policy, saver
    if args.no_prompt:
        raise InputError("--no-prompt is for a run on a daemon (--connect); a run here ends at a help request")
    scenario = scenario_arg(args.scenario)
    task = args.task or scenario.name
    initial = canonical_initial(parse_initial(args.initial), scenario.object_names, scenario.fixture_names)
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
        from executive.commands.clients import outcome_line
        for i, s in enumerate(out["steps"], 1):
            print(f"{i:3d}. [{s['chosen_by']}] {s['instruction']}: {s['result']}")
        print(outcome_line(out))
    from executive.commands.clients import run_exit
    return run_exit(out)
