"""Poses in the record: where every movable object and the robot's base were after each step.

A record's States are symbolic (which peg, which gripper); replaying a record re-runs its steps in a
fresh world, and these `pose` events let the replay check the restored world physically too (to 1e-6).
They are events of the record (kind `pose`, data `{"after_step": index or null, "instruction": ...,
"objects": {name: [x, y, z, qx, qy, qz, qw]}, "base": [x, y, yaw]}`), so the library schema is
unchanged and a record written before they existed still replays (symbolic checks only). A step
withdrawn by undo or replaced by a correction leaves its pose event behind; the replay takes the
newest event for a step index whose instruction matches the stored step.
"""

from __future__ import annotations

from typing import Any

POSE_EVENT = "pose"


def pose_data(world) -> dict[str, Any]:
    """The world's object poses and base pose as JSON-friendly lists (full float precision)."""
    objects = {}
    for name in world.objects:
        pos, orn = world.object_pose(name)
        objects[name] = [float(v) for v in (*pos, *orn)]
    return {"objects": objects, "base": [float(v) for v in world.robot.base()]}


def pose_event(world, after_step: int | None, instruction: str | None = None) -> tuple[str, dict[str, Any]]:
    """The `(kind, data)` of the pose event after step `after_step` (None = the initial world)."""
    return POSE_EVENT, {"after_step": after_step, "instruction": instruction, **pose_data(world)}


def record_pose(library, record_id: str | None, world, after_step: int | None, instruction: str | None = None) -> None:
    """Store the world's poses as a `pose` event (after step `after_step`; None = the initial world)."""
    if library is None or record_id is None:
        return
    library.add_event(record_id, *pose_event(world, after_step, instruction))
