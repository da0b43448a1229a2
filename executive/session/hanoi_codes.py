"""The Towers of Hanoi facts that `executive demo hanoi` ships with: state codes, shortest paths and
the 20 study demonstrations of seed section 6.1.4 as instruction scripts.

A state maps each disk to its peg; a code such as "LMR" lists the pegs (L = left, M = middle,
R = right) of the red, green and blue disk, in that order: "LLL" has every disk on the left peg
(the start), "RRR" every disk on the right peg (the goal). Red is the largest disk, blue the
smallest (the optimal path moves blue first).

This is the product's copy; the study generators at the repository root (`studies/hanoi.py`,
`studies/hanoi_instructions.py`) import it rather than repeat it.
"""

from __future__ import annotations

import json
from collections import deque
from collections.abc import Mapping, Sequence
from itertools import product
from typing import Any

from executive.vocabulary import DONE  # noqa: F401  (re-exported: studies.hanoi)

DISKS: tuple[str, ...] = ("red disk", "green disk", "blue disk")  # code order, largest first
SIZE = {"red disk": 3, "green disk": 2, "blue disk": 1}
PEGS: dict[str, str] = {"L": "left peg", "M": "middle peg", "R": "right peg"}
PEG_CODE = {v: k for k, v in PEGS.items()}
START = "LLL"
GOAL = "RRR"

OPTIMAL_PATH: tuple[str, ...] = ("LLL", "LLR", "LMR", "LMM", "RMM", "RML", "RRL", "RRR")
#: Figure 6.4's two deviations through LLM
DETOUR_PATH: tuple[str, ...] = ("LLL", "LLM", "LRM", "LRL", "LML", "LMM", "RMM", "RML", "RRL", "RRR")
BACKTRACK_PATH: tuple[str, ...] = ("LLL", "LLM") + OPTIMAL_PATH

ALL_CODES: tuple[str, ...] = tuple("".join(c) for c in product("LMR", repeat=3))

#: One line a person reads before the demo's tables of codes.
CODE_LEGEND = ("state codes: one letter per disk, in the order red (largest), green, blue (smallest); "
               "L/M/R = left/middle/right peg. LLL = all disks on the left peg (the start), "
               "RRR = all on the right peg (the goal), LMR = red left, green middle, blue right.")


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
    while (before := prev[path[-1]]) is not None:
        path.append(before)
    return path[::-1]


def study_paths() -> list[tuple[str, ...]]:
    """The 20 demonstrations' paths: 18 optimal, the detour as the 7th, the backtrack as the 14th."""
    paths = [OPTIMAL_PATH] * 20
    paths[6] = DETOUR_PATH
    paths[13] = BACKTRACK_PATH
    return paths


# -- the robot's instructions: four per disk move (seed section 6.1) ------------------------------

def disk_move(before: str, after: str) -> tuple[str, str]:
    """(disk, peg) of the single move between two Hanoi codes."""
    a, b = state_from_code(before), state_from_code(after)
    moved = [d for d in a if a[d] != b[d]]
    if len(moved) != 1:
        raise ValueError(f"{before} → {after} is not a single disk move")
    return moved[0], b[moved[0]]


def instructions_for_move(disk: str, peg: str) -> list[str]:
    return [f"move to {disk}", f"pick up {disk}", f"move to {peg}", f"put {disk} on {peg}"]


def instructions_for_path(path: Sequence[str]) -> list[str]:
    out: list[str] = []
    for before, after in zip(path, path[1:]):
        out += instructions_for_move(*disk_move(before, after))
    return out


def initial_for(code: str) -> dict[str, str]:
    return state_from_code(code)


def script_line(path: Sequence[str], instructor: str, task: str = "hanoi") -> str:
    """One JSON Lines demonstration for `executive demonstrate hanoi --script`."""
    return json.dumps({"task": task, "instructor": instructor, "initial": initial_for(path[0]),
                       "instructions": instructions_for_path(path)})


def study_script_lines() -> list[str]:
    """The 20 study demonstrations of section 6.1.4 as script lines (instructors p01…p20)."""
    return [script_line(path, f"p{i:02d}") for i, path in enumerate(study_paths(), start=1)]
