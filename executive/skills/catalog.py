"""The basis behaviours a world offers, and their semantics tables (docs/pre_postconditions.md).

`SKILLS` is the registry (`registry.SKILLS`) after the generic behaviours registered; a domain's
behaviours join it when the domain is loaded (`load_for(scenario)`, or a World of that scenario).
"""

from __future__ import annotations

from executive.hw import domain as domains
from executive.scenario import Scenario, ScenarioError
from executive.skills import run
from executive.skills.registry import SKILLS, Skill, spec_for
from executive.skills.spec import Condition, Effect, SkillSpec
from executive.vocabulary import VERBS

__all__ = ["SKILLS", "Skill", "SkillSpec", "spec_for", "load_for", "load_all", "markdown"]


def load_for(scenario: Scenario) -> list[Skill]:
    """The skills behind the scenario's verbs (its domains loaded); a verb without one is an input error."""
    domains.load(scenario)
    missing = [v for v in scenario.verbs if v not in SKILLS]
    if missing:
        raise ScenarioError(f"scenario {scenario.name}: no basis behaviour for verb(s) {', '.join(missing)};"
                            f" registered: {', '.join(SKILLS)} (a domain adds behaviours: see docs/architecture.md)")
    return [SKILLS[v] for v in scenario.verbs]


def load_all() -> dict[str, Skill]:
    """Every built-in domain loaded: the whole catalogue (for `executive skills` without a world),
    in the language's verb order, then any verbs extensions added."""
    for name in domains.builtin_names():
        domains.load_named(name)
    order = {v: i for i, v in enumerate(VERBS)}
    return {v: SKILLS[v] for v in sorted(SKILLS, key=lambda v: (order.get(v, len(order)), v))}


def markdown() -> str:
    """Every skill's semantics table (docs/pre_postconditions.md is this, regenerated)."""
    doc = run.__doc__ or ""
    out = ["# Basis behaviours: roles, preconditions, effects, postconditions", "",
           "Generated from the skill registry (`executive/skills/library/*.py`, `executive/domains/*/skills/*.py`)"
           " by `python -m executive.skills.catalog`; do not edit by hand.",
           "", "## How a skill runs", "", doc.split("Semantics (see docs/pre_postconditions.md):", 1)[1].strip(),
           "", "A condition marked *when move_required* is checked only in worlds whose robot must drive to things "
           "(not box sorting); *when stacking:hanoi* only under the Hanoi rule. \"At X\" means the base stands at X's "
           "station or X lies in the arms' work zone from where it stands. Effects are templates over the roles "
           "(`gripper` and `support` are bound by the planner: the arm chosen, the surface the object will rest on); "
           "an effect on a feature the world does not perceive predicts nothing.", ""]
    for skill in load_all().values():
        spec = skill.spec
        out += [f"## `{spec.verb}`", "", spec.summary + ".", "",
                f"Module: `{skill.module}`. Roles: {spec.roles_text('—')}. Retries: {spec.retries}.", "",
                "| kind | predicate | reads | meaning |", "|---|---|---|---|"]
        for kind, row in spec.rows():
            if isinstance(row, Condition):
                when = f" *(when {row.when})*" if row.when else ""
                out.append(f"| {kind} | `{row.predicate}` | {', '.join(row.roles) or '—'} | {row.text}{when} |")
            else:
                out.append(f"| effect | | | `{row.feature}` := `{row.value}` |" if isinstance(row, Effect)
                           else f"| effect | | | {row} |")
        out.append("")
    return "\n".join(out)


if __name__ == "__main__":
    print(markdown())
