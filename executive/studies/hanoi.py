"""Towers of Hanoi at the level of disk moves: the study of seed section 6.1.4.

A state maps each disk to its peg; a code such as "LMR" lists the pegs of (red, green, blue).
Blue is the smallest disk and red the largest (the optimal path moves blue first).
A demonstration is built from any path of codes, so the instruction-level variant can reuse
the same paths with four robot instructions per disk move.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Mapping, Sequence
from itertools import product
from typing import Any

DISKS: tuple[str, ...] = ("red disk", "green disk", "blue disk")  # code order, largest first
SIZE = {"red disk": 3, "green disk": 2, "blue disk": 1}
PEGS: dict[str, str] = {"L": "left peg", "M": "middle peg", "R": "right peg"}
PEG_CODE = {v: k for k, v in PEGS.items()}
START = "LLL"
GOAL = "RRR"
DONE = "done"

OPTIMAL_PATH: tuple[str, ...] = ("LLL", "LLR", "LMR", "LMM", "RMM", "RML", "RRL", "RRR")
#: Figure 6.4's two deviations through LLM
DETOUR_PATH: tuple[str, ...] = ("LLL", "LLM", "LRM", "LRL", "LML", "LMM", "RMM", "RML", "RRL", "RRR")
BACKTRACK_PATH: tuple[str, ...] = ("LLL", "LLM") + OPTIMAL_PATH

ALL_CODES: tuple[str, ...] = tuple("".join(c) for c in product("LMR", repeat=3))

Demonstration = list[tuple[dict[str, str], str]]


def state_from_code(code: str) -> dict[str, str]:
    if len(code) != 3 or any(c not in PEGS for c in code):
        raise ValueError(f"a Hanoi code is three of L/M/R (red, green, blue), got {code!r}")
    return {disk: PEGS[c] for disk, c in zip(DISKS, code)}


def code_from_state(state: Mapping[str, Any]) -> str:
    try:
        return "".join(PEG_CODE[state[d]] for d in DISKS)
    except KeyError as e:
        raise ValueError(f"not a Hanoi state (needs a peg for each of {DISKS}): {dict(state)!r}") from e


def move_text(disk: str, peg: str) -> str:
    return f"move {disk} to {peg}"


def _top(state: Mapping[str, str], peg: str) -> str | None:
    on = [d for d in DISKS if state[d] == peg]
    return min(on, key=SIZE.__getitem__) if on else None


def legal_moves(state: Mapping[str, str]) -> list[str]:
    """Every legal disk move, smallest disk first, then pegs left to right."""
    out = []
    for disk in sorted(DISKS, key=SIZE.__getitem__):
        if _top(state, state[disk]) != disk:
            continue
        for peg in PEGS.values():
            if peg == state[disk]:
                continue
            top = _top(state, peg)
            if top is None or SIZE[top] > SIZE[disk]:
                out.append(move_text(disk, peg))
    return out


def apply_move(state: Mapping[str, str], option: str) -> dict[str, str]:
    if option not in legal_moves(state):
        raise ValueError(f"{option!r} is not legal at {code_from_state(state)}; legal: {legal_moves(state)}")
    for disk in DISKS:
        for peg in PEGS.values():
            if option == move_text(disk, peg):
                new = dict(state)
                new[disk] = peg
                return new
    raise AssertionError("unreachable")


def move_between(a: str, b: str) -> str:
    """The disk move that turns code a into code b (exactly one disk changes, legally)."""
    sa = state_from_code(a)
    for option in legal_moves(sa):
        if code_from_state(apply_move(sa, option)) == b:
            return option
    raise ValueError(f"no single legal move goes from {a} to {b}")


def demonstration(path: Sequence[str]) -> Demonstration:
    """(state, move) for each step of the path, then (last state, "done")."""
    demo = [(state_from_code(a), move_between(a, b)) for a, b in zip(path, path[1:])]
    demo.append((state_from_code(path[-1]), DONE))
    return demo


def study_demonstrations() -> list[Demonstration]:
    """The 20 demonstrations: 18 optimal, the detour as the 7th, the backtrack as the 14th."""
    paths = [OPTIMAL_PATH] * 20
    paths[6] = DETOUR_PATH
    paths[13] = BACKTRACK_PATH
    return [demonstration(p) for p in paths]


def study_rows() -> list[tuple[dict[str, str], str]]:
    return [row for demo in study_demonstrations() for row in demo]


def shortest_path(start: str, goal: str = GOAL) -> list[str]:
    """Breadth-first shortest path in the 27-state graph (first legal move wins ties)."""
    prev: dict[str, str | None] = {start: None}
    queue = deque([start])
    while queue:
        code = queue.popleft()
        if code == goal:
            break
        s = state_from_code(code)
        for option in legal_moves(s):
            nxt = code_from_state(apply_move(s, option))
            if nxt not in prev:
                prev[nxt] = code
                queue.append(nxt)
    path = [goal]
    while prev[path[-1]] is not None:
        path.append(prev[path[-1]])  # type: ignore[arg-type]
    return path[::-1]


def solve_with(diagram: Any, start: str | Mapping[str, str], max_moves: int = 30) -> tuple[str, list[str]]:
    """Play the diagram's decisions from `start`.

    Returns (outcome, path of codes): "solved" (done at the goal), "ambiguous" or
    "unknown_state" (the diagram asked for help at the path's last state), "loop" (a state
    repeated or max_moves reached) or "failed" (an illegal move, or done away from the goal).
    """
    code = start if isinstance(start, str) else code_from_state(start)
    state = state_from_code(code)
    path = [code]
    for _ in range(max_moves + 1):
        d = diagram.decide(state)
        if d.kind != "choice":
            return d.kind, path
        if d.option == DONE:
            return ("solved" if path[-1] == GOAL else "failed"), path
        if d.option not in legal_moves(state):
            return "failed", path
        state = apply_move(state, d.option)
        code = code_from_state(state)
        if code in path:
            path.append(code)
            return "loop", path
        path.append(code)
    return "loop", path
