"""`done`: the task is complete (nothing moves; the decision layer ends the task or the subtask)."""

from __future__ import annotations

from executive.hw.motion import Motion
from executive.skills.bound import Bound
from executive.skills.library.move_to import empty_motion
from executive.skills.registry import skill
from executive.skills.spec import SkillSpec

DONE = SkillSpec(verb="done", roles=(), summary="the task is complete", preconditions=(), effects=(),
                 postconditions=(), retries=0)


@skill(DONE)
def plan_done(b: Bound) -> Motion:
    return empty_motion(b.world)
