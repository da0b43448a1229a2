"""A tiny symbolic Hanoi world at the robot's instruction level, for the decision-layer tests.

States look like the simulator's perception: each disk → its peg or the gripper holding it,
`left gripper` / `right gripper` → what it holds or `empty`, `robot` → `home` or `at X`.
It applies instructions with the physical preconditions (move to anything; pick up the top disk
the robot stands at with a free gripper; put the held disk on a peg the robot stands at, never
on a smaller disk), so a policy driven through it fails the way the real one would.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Mapping, Sequence
from typing import Any

from executive.decision.policy import Action, resolve
from executive.language import parse
from studies import hanoi as h
from studies.hanoi_instructions import instructions_for_path

from executive.vocabulary import GRASP_ORDER as GRIPPERS  # a free one: right first, as the robot does
HOME = "home"


class Refused(ValueError):
    """An instruction whose precondition fails in the symbolic world."""


def initial_state(code: str, robot: str = HOME) -> dict[str, str]:
    s = dict(h.state_from_code(code))
    s.update({"left gripper": "empty", "right gripper": "empty", "robot": robot})
    return s


def _where(state: Mapping[str, str], thing: str) -> str:
    """The peg a thing is at (a disk: its peg; a peg: itself)."""
    return state.get(thing, thing)


def _top(state: Mapping[str, str], peg: str) -> str | None:
    on = [d for d in h.DISKS if state[d] == peg]
    return min(on, key=h.SIZE.__getitem__) if on else None


def apply(state: Mapping[str, str], text: str) -> dict[str, str]:
    ins = parse(text)
    s = dict(state)
    if ins.verb == "move to":
        s["robot"] = f"at {ins.obj}"
        return s
    if ins.verb == "pick up":
        disk = ins.obj
        if disk not in h.DISKS:
            raise Refused(f"{disk} is not a disk")
        peg = s[disk]
        if s["robot"] not in (f"at {disk}", f"at {peg}"):
            raise Refused(f"the robot is {s['robot']}, not at {disk}")
        if peg not in h.PEG_CODE or _top(s, peg) != disk:
            raise Refused(f"{disk} is not on top of a peg")
        free = [g for g in GRIPPERS if s[g] == "empty"]
        if not free:
            raise Refused("both grippers are full")
        s[free[0]] = disk
        s[disk] = free[0]
        return s
    if ins.verb == "put" and ins.relation == "on":
        disk, peg = ins.obj, ins.ref
        held = [g for g in GRIPPERS if s[g] == disk]
        if not held:
            raise Refused(f"the robot does not hold {disk}")
        if peg not in h.PEG_CODE or s["robot"] != f"at {peg}":
            raise Refused(f"the robot is not at {peg}")
        top = _top(s, peg)
        if top is not None and h.SIZE[top] < h.SIZE[disk]:
            raise Refused(f"{disk} is larger than {top}")
        s[held[0]] = "empty"
        s[disk] = peg
        return s
    raise Refused(f"'{text}' is not a Hanoi instruction")


def demonstration(path: Sequence[str], robot: str = HOME) -> list[tuple[dict[str, str], str]]:
    """The instruction-level demonstration of a path of Hanoi codes, ending with (final, done)."""
    state = initial_state(path[0], robot)
    out = []
    for text in instructions_for_path(path):
        out.append((state, text))
        state = apply(state, text)
    out.append((state, "done"))
    return out


def study_demonstrations() -> list[list[tuple[dict[str, str], str]]]:
    """The 20 demonstrations of section 6.1.4 (18 optimal, the LLM detour, the LLM backtrack)."""
    return [demonstration([h.code_from_state(s) for s, _ in demo]) for demo in h.study_demonstrations()]


def code(state: Mapping[str, Any]) -> str:
    return h.code_from_state(state)


def run_policy(policy, start: str, *, max_steps: int = 200, robot: str = HOME) -> dict:
    """Drive a policy the way the Decide node does (call → push, return → pop), on this world.

    Returns {"outcome": solved | ambiguous | unknown_state | failed | loop, "steps": [texts],
    "options": [...], "path": [codes], "final": code}.
    """
    state = initial_state(start, robot)
    stack = [policy.root()]
    steps: list[str] = []
    path = [start]
    seen_tops = set()

    def result(outcome, options=()):
        return {"outcome": outcome, "steps": steps, "options": list(options), "path": path, "final": code(state)
                if all(state[d] in h.PEG_CODE for d in h.DISKS) else None}

    for _ in range(max_steps * 4):
        choice = resolve(policy, state, stack)
        if not choice.chosen:
            return result(choice.kind, choice.options)
        if choice.action == Action.FINISH:
            return result("solved" if code(state) == h.GOAL else "failed")
        if len(steps) >= max_steps:
            return result("loop")
        try:
            state = apply(state, choice.text)
        except Refused:
            return result("failed")
        steps.append(choice.text)
        if all(state[d] in h.PEG_CODE for d in h.DISKS) and code(state) != path[-1]:
            path.append(code(state))
        key = (tuple(sorted(state.items())), tuple(stack))
        if key in seen_tops:
            return result("loop")
        seen_tops.add(key)
    return result("loop")


def repair_paths(outcomes: Mapping[str, dict]) -> dict[str, list[str]]:
    """One repair demonstration (a path of codes) from each state the policy does not solve.

    The scripted instructor walks the shortest way to a state the robot already solves (or one
    already repaired), then lets it be — i.e. the demonstration continues the way the robot
    would. From an ambiguous state the first move is the first of the tied options, so the
    repair breaks the tie instead of adding a third choice.
    """
    solved = {c: o["path"] for c, o in outcomes.items() if o["outcome"] == "solved"}
    repairs: dict[str, list[str]] = {}
    for start in h.ALL_CODES:
        o = outcomes[start]
        if o["outcome"] == "solved":
            continue
        if start in solved:
            repairs[start] = list(solved[start])
            continue
        first_moves = None
        if o["outcome"] == "ambiguous":
            tied = sorted(o["options"])
            first_moves = [tied[0]]
        path = _walk(start, solved, first_moves)
        repairs[start] = path
        for i, c in enumerate(path):
            solved.setdefault(c, path[i:])
    return repairs


def _walk(start: str, solved: Mapping[str, list[str]], first_calls: list[str] | None) -> list[str]:
    prev: dict[str, str | None] = {start: None}
    queue = deque([start])
    if first_calls is not None:
        nxt = _after_call(start, first_calls[0])
        prev = {start: None, nxt: start}
        queue = deque([nxt])
    while queue:
        c = queue.popleft()
        if c in solved and c != start:
            back = [c]
            while prev[back[-1]] is not None:
                back.append(prev[back[-1]])  # type: ignore[arg-type]
            return back[::-1][:-1] + list(solved[c])
        s = h.state_from_code(c)
        for move in h.legal_moves(s):
            n = h.code_from_state(h.apply_move(s, move))
            if n not in prev:
                prev[n] = c
                queue.append(n)
    raise AssertionError(f"no way from {start} to a solved state")


def _after_call(start: str, call_text: str) -> str:
    """The code after a `fetch_put(disk, peg)`-style call (its first argument onto its second)."""
    inside = call_text[call_text.index("(") + 1:call_text.rindex(")")]
    disk, peg = [a.strip() for a in inside.split(",")]
    s = h.state_from_code(start)
    s[disk] = peg
    return h.code_from_state(s)
