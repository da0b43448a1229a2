"""One skill = one place: a spec bound to its planner and predicates, checked for agreement at import."""

import importlib
import sys
import textwrap

import pytest

from executive.skills import catalog
from executive.skills.registry import GUARDS, PREDICATES, SKILLS, SkillDefinitionError
from executive.vocabulary import VERBS

HEADER = """
from executive.skills.registry import skill, predicate
from executive.skills.spec import SkillSpec, Condition as C, Effect as E
from executive.skills.library.move_to import empty_motion
"""


def import_module(tmp_path, name, body):
    (tmp_path / f"{name}.py").write_text(HEADER + textwrap.dedent(body))
    sys.path.insert(0, str(tmp_path))
    try:
        return importlib.import_module(name)
    finally:
        sys.path.remove(str(tmp_path))
        sys.modules.pop(name, None)


def test_every_verb_of_the_language_has_exactly_one_registered_skill():
    skills = catalog.load_all()
    assert set(VERBS) <= set(skills)
    for verb, skill in skills.items():
        assert skill.spec.verb == verb and callable(skill.planner)
        for cond in skill.spec.preconditions + skill.spec.postconditions:
            assert cond.predicate in PREDICATES, (verb, cond.predicate)
            assert cond.when is None or cond.when in GUARDS


def test_generic_layers_know_no_kitchen():
    """hw/ and skills/ never import the domain: the kitchen's behaviours come from its package."""
    catalog.load_all()
    for verb in ("pour", "stir", "chop", "turn on", "turn off", "open", "close"):
        assert SKILLS[verb].module.startswith("executive.domains.kitchen."), (verb, SKILLS[verb].module)
    for verb in ("move to", "pick up", "put", "wait", "done"):
        assert SKILLS[verb].module.startswith("executive.skills.library."), (verb, SKILLS[verb].module)


@pytest.mark.parametrize("body, needles", [
    ("""
     SPEC = SkillSpec(verb="sniff", roles=("object",), preconditions=(C("smells_nice", ("object",), "x"),),
                      effects=(), postconditions=())
     @skill(SPEC)
     def plan(b):
         return empty_motion(b.world)
     """, ["skill 'sniff'", "no predicate 'smells_nice' is registered"]),
    ("""
     SPEC = SkillSpec(verb="sniff", roles=("object",), preconditions=(C("holding", ("object",), "x", when="rainy"),),
                      effects=(), postconditions=())
     @skill(SPEC)
     def plan(b):
         return empty_motion(b.world)
     """, ["unknown guard 'rainy'", "move_required"]),
    ("""
     SPEC = SkillSpec(verb="sniff", roles=("object",), preconditions=(C("holding", ("nose",), "x"),),
                      effects=(), postconditions=())
     @skill(SPEC)
     def plan(b):
         return empty_motion(b.world)
     """, ["reads role 'nose'"]),
    ("""
     SPEC = SkillSpec(verb="sniff", roles=("object",), preconditions=(), postconditions=(),
                      effects=(E("{object} <smell>", "strong"),))
     @skill(SPEC)
     def plan(b):
         return empty_motion(b.world)
     """, ["effect {object} <smell> := strong", "templates fill only from roles"]),
    ("""
     @skill
     def plan(b):
         return empty_motion(b.world)
     """, ["@skill needs the skill's SkillSpec", "plan", "a planner without a spec"]),
    ("""
     SPEC = SkillSpec(verb="sniff", roles=("object", "ref"), preconditions=(), effects=(), postconditions=())
     @skill(SPEC)
     def plan(b):
         return empty_motion(b.world)
     """, ["a new verb reads as 'sniff OBJECT'", "not ref"]),
    ("""
     SPEC = SkillSpec(verb="pick up", roles=("object",), preconditions=(), effects=(), postconditions=())
     @skill(SPEC)
     def plan(b):
         return empty_motion(b.world)
     """, ["skill 'pick up' is registered twice", "executive.skills.library.pick_up"]),
])
def test_a_skill_that_disagrees_fails_at_import_with_what_is_wrong(tmp_path, body, needles):
    catalog.load_all()
    before = dict(SKILLS)
    with pytest.raises(SkillDefinitionError) as err:
        import_module(tmp_path, "bad_skill_module", body)
    for needle in needles:
        assert needle in str(err.value), str(err.value)
    assert SKILLS == before  # nothing half-registered


def test_a_predicate_name_taken_twice_fails(tmp_path):
    with pytest.raises(SkillDefinitionError, match="predicate 'holding' is registered twice"):
        import_module(tmp_path, "dup_predicate", """
            @predicate
            def holding(b):
                return True, ""
            """)


def test_hw_and_skills_never_import_a_domain():
    """The generic layers reach a domain only through the registry the scenario names (hw/domain.py)."""
    import ast
    from pathlib import Path

    import executive
    root = Path(executive.__file__).parent
    offenders = []
    for layer in ("hw", "skills"):
        for path in (root / layer).rglob("*.py"):
            for node in ast.walk(ast.parse(path.read_text())):
                names = [node.module or ""] if isinstance(node, ast.ImportFrom) else \
                    [a.name for a in node.names] if isinstance(node, ast.Import) else []
                offenders += [f"{path.relative_to(root)}: {n}" for n in names if n.startswith("executive.domains")]
    assert offenders == []
