"""`executive library [--task TASK] [--json]`: what the task library holds."""

from __future__ import annotations

from executive.commands.common import emit, open_library
from executive.commands.terminal import say
from executive.errors import InputError


def register(sub) -> None:
    p = sub.add_parser("library", help="list the library; `library stats TASK`; `library rename OLD NEW`;"
                                       " `library withdraw ID`",
                       description="With no action: list records. `stats TASK`: instances per action-series length in"
                                   " the task's demonstrations (seed Figure 4.3). `rename OLD NEW`: rename a subtask"
                                   " everywhere (its diagram versions and every task that calls it). `withdraw ID`:"
                                   " take a correction back (ids from `library --kind correction`); it is kept,"
                                   " marked withdrawn, and the task is relearned without it.")
    p.add_argument("action", nargs="*", metavar="ACTION",
                   help="stats TASK | rename OLD NEW | withdraw ID | pull --from ROBOT NAME | search WORDS [--fleet]")
    p.add_argument("--task", help="only this task's records")
    p.add_argument("--kind", choices=("demonstration", "execution", "diagram", "correction"),
                   help="only records of this kind")
    p.add_argument("--json", action="store_true", help="one JSON object per record; its fields: README.md, section JSON outputs")
    from executive.commands import fleet_library  # `library pull --from ROBOT NAME`, `library search WORDS [--fleet]`
    fleet_library.add_options(p)
    p.set_defaults(func=run)


def run(args) -> int:
    if args.action:
        verb, rest = args.action[0], args.action[1:]
        if verb in ("pull", "search"):
            from executive.commands import fleet_library
            return fleet_library.run(args)
        if verb == "stats" and len(rest) == 1:
            return stats(args, rest[0])
        if verb == "rename" and len(rest) == 2:
            return rename(args, *rest)
        if verb == "withdraw" and len(rest) == 1:
            return withdraw(args, rest[0])
        raise InputError(f"unknown library action {' '.join(args.action)!r}; valid: `library stats TASK`,"
                         " `library rename OLD NEW`, `library withdraw ID`, `library pull --from ROBOT NAME`,"
                         " `library search WORDS [--fleet]`, or no action to list records")
    library = open_library(args)
    try:
        infos = library.records(task=args.task, kind=args.kind)
    finally:
        library.close()
    for info in infos:
        if args.json:
            emit(info.protocol_json())
        else:
            state = "complete" if info.complete else "INCOMPLETE"
            extra = ""
            if info.kind == "demonstration":
                s = info.summary
                extra = f"  bad {info.bad}, undo {info.undo}" + (
                    f", goal {'reached' if s.get('goal_reached') else 'not reached'}" if "goal_reached" in s else "")
                if info.failed:
                    state = "FAILED (not learned from)"
            elif info.kind == "correction":
                s = info.summary
                state = "WITHDRAWN" if s.get("withdrawn") else "in force"
                extra = f"  {s.get('text')!r}" + (f" instead of {s.get('replaces')!r}" if s.get("replaces") else
                                                  " (answered help)") + f" in {s.get('execution')}"
            elif info.kind == "execution":
                extra = f"  outcome {info.summary.get('outcome', '?')}"
            elif info.kind == "diagram":
                extra = f"  version {info.summary.get('version')}"
            say(f"{info.id:<24} {info.kind:<13} {info.task:<14} {info.instructor or '-':<10} "
                  f"{info.steps:>4} steps  {state}{extra}")
    if not infos and not args.json:
        say("the library is empty" + (f" for task {args.task}" if args.task else ""))
    return 0


def stats(args, task: str) -> int:
    from executive.decision import histogram
    from executive.session.learning import demonstrations

    library = open_library(args)
    try:
        demos = demonstrations(library, task)
    finally:
        library.close()
    if not demos:
        raise InputError(f"no complete demonstrations of task '{task}'")
    rows = histogram(demos)
    if args.json:
        for r in rows:
            emit(r.to_json())
        return 0
    say(f"{task}: {len(demos)} demonstrations, {sum(len(d['steps']) for d in demos)} steps")
    say("length  instances  series  recurring  most frequent")
    width = max((r.instances for r in rows), default=1) or 1
    for r in rows:
        j = r.to_json()
        bar = "#" * max(0, round(30 * r.instances / width))
        say(f"{j['length']:>6}  {j['instances']:>9}  {j['series']:>6}  {j['recurring']:>9}  {j.get('top_pattern') or '-'}  {bar}")
    return 0


def rename(args, old: str, new: str) -> int:
    from executive.decision import policy_from_json

    library = open_library(args)
    try:
        touched = []
        for task in library.diagram_names(kind="task"):
            instructors = sorted({v["instructor"] for v in library.diagram_versions(task)}, key=lambda x: x or "")
            for who in instructors:
                newest = [v["version"] for v in library.diagram_versions(task) if v["instructor"] == who]
                blob = library.load_diagram(task, version=max(newest), instructor=who)[1]
                policy = policy_from_json(blob, task)
                if old not in policy.subtasks:
                    continue
                try:
                    policy.rename(old, new)
                except ValueError as exc:
                    raise InputError(str(exc)) from exc
                library.save_diagram(task, policy.to_json(), instructor=who,
                                     meta={"format": policy.kind, "source": f"rename {old} -> {new}"})
                touched.append(task if who is None else f"{task} ({who})")
        if old in library.diagram_names(kind="subtask"):
            try:
                library.rename_diagram(old, new)
            except ValueError as exc:
                raise InputError(str(exc)) from exc
        elif not touched:
            known = ", ".join(library.diagram_names(kind="subtask")) or "none"
            raise InputError(f"no subtask named '{old}'; known subtasks: {known}")
    finally:
        library.close()
    say(f"renamed {old} to {new}" + (f" in {', '.join(sorted(set(touched)))}" if touched else ""))
    return 0


def withdraw(args, cid: str) -> int:
    """Take a correction back, then relearn its task without it, so the next run no longer follows it."""
    from executive.session.learning import NothingToLearn, learn_task

    library = open_library(args)
    try:
        try:
            found = library.withdraw_correction(cid)
        except ValueError as exc:
            raise InputError(str(exc)) from exc
        try:
            report = learn_task(library, found.task)
            relearned = f"; relearned {found.task} v{report.version} without it"
            version = report.version
        except NothingToLearn:
            relearned, version = f"; {found.task} has no demonstrations to relearn from", None
    finally:
        library.close()
    if args.json:
        emit({"id": found.id, "task": found.task, "text": found.text, "withdrawn": True, "version": version})
    else:
        say(f"withdrew {found.id} ({found.text!r}, {found.task}){relearned}")
    return 0
