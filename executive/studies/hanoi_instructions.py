"""Hanoi at the level of the robot's instructions: four instructions per disk move.

A disk move `move blue disk to right peg` is what an instructor means; what they send the robot
is `move to blue disk`, `pick up blue disk`, `move to right peg`, `put blue disk on right peg`
(seed section 6.1). These scripts drive the simulator and the instruction-level learning.
"""

from __future__ import annotations

import json
from collections.abc import Sequence

from executive.studies.hanoi import GOAL, shortest_path, state_from_code, study_demonstrations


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


def solving_script(start: str, goal: str = GOAL) -> list[str]:
    return instructions_for_path(shortest_path(start, goal))


def initial_for(code: str) -> dict[str, str]:
    return state_from_code(code)


def script_line(path: Sequence[str], instructor: str, task: str = "hanoi") -> str:
    """One JSON Lines demonstration for `executive demonstrate hanoi --script`."""
    return json.dumps({"task": task, "instructor": instructor, "initial": initial_for(path[0]),
                       "instructions": instructions_for_path(path)})


def study_script_lines() -> list[str]:
    """The 20 study demonstrations of section 6.1.4 as script lines (instructors p01…p20)."""
    lines = []
    for i, demo in enumerate(study_demonstrations(), start=1):
        path = demo_path(demo)
        lines.append(script_line(path, f"p{i:02d}"))
    return lines


def demo_path(demo) -> list[str]:
    """The sequence of Hanoi codes a disk-level demonstration passes through."""
    from executive.studies.hanoi import code_from_state
    return [code_from_state(state) for state, _option in demo]
