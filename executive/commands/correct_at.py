"""`executive correct-at ID K "instruction"`: correct an ended execution at step K, after the fact."""

from __future__ import annotations

from executive.commands.common import emit, library_open
from executive.errors import EXIT_FAILED, EXIT_HELP, InputError


def register(sub) -> None:
    p = sub.add_parser("correct-at", help="insert a correction at step K of an ended execution and run on from there",
                       description="Restore the world before step K of an execution (numbered as `executive log`"
                                   " numbers them), check the instruction there (it must parse, its preconditions"
                                   " must hold, and it must differ from what the robot did; otherwise nothing is"
                                   " stored), store it as a correction of that execution, update the task's"
                                   " diagram (Algorithm 4.1; a new version) and run autonomously from that"
                                   " step's world to show the effect.")
    p.add_argument("id", help="execution id (exec-…)")
    p.add_argument("step", type=int, metavar="K", help="the step that should have been different (1-based)")
    p.add_argument("instruction", help="what the robot should have done there, e.g. \"move to right peg\" or a"
                                       " subtask call such as \"fetch_put(blue disk, right peg)\"")
    p.add_argument("--instructor", help="who gives the correction (recorded with it)")
    p.add_argument("--no-run", action="store_true", help="store and learn only; do not run on from that step")
    p.add_argument("--max-steps", type=int, default=200, help="step limit of the run that follows (default 200)")
    p.add_argument("--json", action="store_true", help="one JSON document: the correction and the run that followed")
    p.set_defaults(func=run)


def run(args) -> int:
    from executive.session.replay import ReplayError, correct_at

    if args.max_steps < 1:
        raise InputError("--max-steps must be at least 1")
    with library_open(args, ReplayError, prefix="correction refused, nothing stored: ") as library:
        result = correct_at(library, args.id, args.step, args.instruction, instructor=args.instructor,
                            run=not args.no_run, max_steps=args.max_steps)
    out = result.run
    if args.json:
        emit({"record": result.record, "step": result.step, "text": result.text, "replaces": result.replaces,
              "changed": result.changed, "versions": result.versions, "diagram": result.diagram,
              "run": out})
    else:
        print(f"correction stored: {result.record} step {result.step}: '{result.text}' instead of '{result.replaces}';"
              f" updated {', '.join(result.changed)} (stored as {result.diagram})")
        if out is not None:
            print(f"run {out['record']} from the world before step {result.step}:")
            for i, s in enumerate(out["steps"], result.step):
                print(f"{i:3d}. [{s['chosen_by']}] {s['instruction']}: {s['result']}")
            extra = f" ({out['reason']}{': ' + ', '.join(out['options']) if out['options'] else ''})" if out["reason"] else ""
            print(f"outcome: {out['outcome']}{extra}; goal {'reached' if out['goal_reached'] else 'not reached'}")
    if out is None:
        return 0
    return {"success": 0, "needs_help": EXIT_HELP}.get(out["outcome"], EXIT_FAILED)
