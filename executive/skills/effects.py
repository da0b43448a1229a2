"""Effects used: predict the State after a step from the skill's effects, compare with perception.

A postcondition says whether the step did what it is for; the effects say what else the State
must show afterwards (`pick up cup` → `cup` = `right gripper`, `right gripper` = `cup`). After a
successful step the executive compares the prediction with what perception reports; a feature
that differs is a *surprise* — the world did something the skill's model did not say (a
misdetection, a pan that slid off the stove, a skill whose declared effects are wrong) — and is
reported with the step.
"""

from __future__ import annotations

from collections.abc import Mapping

from executive.skills.bound import Bound
from executive.skills.registry import Skill
from executive.vocabulary import State, Value


def predict(skill: Skill, bound: Bound, before: State) -> dict[str, Value]:
    """Feature → value the State should show after `skill` ran with `bound`, for features `before` has."""
    out: dict[str, Value] = {}
    bindings = bound.as_dict()
    for effect in skill.spec.effects:
        pair = effect.predict(bindings)
        if pair is not None and pair[0] in before:
            out[pair[0]] = pair[1]
    if skill.predict is not None:
        out.update({k: v for k, v in skill.predict(bound, before).items() if k in before})
    return out


def surprises(predicted: Mapping[str, Value], after: Mapping[str, Value]) -> list[str]:
    """Each predicted feature that perception reports otherwise, as a sentence."""
    return [f"expected {feature} = {value}, perceived {after.get(feature, 'nothing')}"
            for feature, value in sorted(predicted.items()) if after.get(feature) != value]
