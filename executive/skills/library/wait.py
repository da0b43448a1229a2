"""`wait 5 min`: let simulated time pass (a domain's process — food on a lit stove — advances with it)."""

from __future__ import annotations

from executive.hw.motion import Motion, wait_motion
from executive.language import duration_seconds
import executive.skills.predicates  # noqa: F401  (registers the predicates this spec names)
from executive.skills.bound import Bound
from executive.skills.registry import skill
from executive.skills.spec import Condition as C
from executive.skills.spec import SkillSpec

WAIT = SkillSpec(
    verb="wait", roles=("amount",), summary="let simulated time pass; food on a lit stove cooks",
    preconditions=(), effects=(),
    postconditions=(C("time_passed", ("amount",), "{amount} passed"),), retries=0,
)


@skill(WAIT)
def plan_wait(b: Bound) -> Motion:
    return wait_motion(b.world, duration_seconds(b.quantity))
