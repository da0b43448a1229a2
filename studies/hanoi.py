"""Towers of Hanoi at the level of disk moves: the study of seed section 6.1.4.

A state maps each disk to its peg; a code such as "LMR" lists the pegs of (red, green, blue).
Blue is the smallest disk and red the largest (the optimal path moves blue first).
A demonstration is built from any path of codes, so the instruction-level variant can reuse
the same paths with four robot instructions per disk move.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

# The codes, moves and shortest paths are the product's (the demo ships them); re-exported here.
from executive.session.hanoi_codes import (  # noqa: F401
    ALL_CODES, BACKTRACK_PATH, DETOUR_PATH, DISKS, DONE, GOAL, OPTIMAL_PATH, PEG_CODE, PEGS, SIZE, START,
    apply_move, code_from_state, legal_moves, move_text, shortest_path, state_from_code, study_paths,
)

Demonstration = list[tuple[dict[str, str], str]]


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
    return [demonstration(p) for p in study_paths()]


def study_rows() -> list[tuple[dict[str, str], str]]:
    return [row for demo in study_demonstrations() for row in demo]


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
