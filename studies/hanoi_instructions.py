"""Hanoi at the level of the robot's instructions: four instructions per disk move.

A disk move `move blue disk to right peg` is what an instructor means; what they send the robot
is `move to blue disk`, `pick up blue disk`, `move to right peg`, `put blue disk on right peg`
(seed section 6.1). These scripts drive the simulator and the instruction-level learning.
The per-move instructions and the 20 study scripts are the product's (`executive demo hanoi` sends
them); this module re-exports them and adds what only tests and benches use.
"""

from __future__ import annotations

from executive.session.hanoi_codes import (  # noqa: F401
    GOAL, code_from_state, disk_move, initial_for, instructions_for_move, instructions_for_path, script_line,
    shortest_path, study_script_lines,
)


def solving_script(start: str, goal: str = GOAL) -> list[str]:
    return instructions_for_path(shortest_path(start, goal))


def demo_path(demo) -> list[str]:
    """The sequence of Hanoi codes a disk-level demonstration passes through."""
    return [code_from_state(state) for state, _option in demo]
