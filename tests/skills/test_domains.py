"""The one domain hook: a scenario names its domain; what it uses must be provided, or it is an input error."""

import pytest

from executive.hw import domain as domains
from executive.scenario import Scenario, ScenarioError, load_scenario


def variant(name, **changes):
    data = load_scenario(name).model_dump(mode="json")
    data.update(changes)
    return Scenario.model_validate(data)


def test_the_kitchen_is_found_by_its_name_and_provides_its_groups_and_recipes():
    (kitchen,) = domains.load(load_scenario("risotto"))
    assert kitchen.name == "kitchen" and {"kitchen", "doors"} <= set(kitchen.features)
    assert "mushroom risotto" in kitchen.goal_values["recipe"]
    assert domains.load(load_scenario("hanoi")) == []  # a generic world needs no domain


def test_an_unknown_domain_names_the_built_in_ones():
    with pytest.raises(domains.DomainError, match="unknown domain 'kitchn'; built-in domains: kitchen"):
        domains.load(variant("risotto", domain="kitchn"))


def test_a_feature_group_no_domain_provides_is_refused_by_name():
    with pytest.raises(domains.DomainError, match="feature group 'pantry' is provided by none of its domains \\(kitchen\\)"):
        domains.load(variant("risotto", features=["objects", "kitchen", "pantry"]))


def test_without_a_domain_unknown_groups_and_verbs_fail_at_load():
    with pytest.raises(ValueError, match="unknown feature group 'kitchen'"):
        variant("risotto", domain=[])
    with pytest.raises(ValueError, match="unknown verb 'knead'"):
        variant("hanoi", verbs=["move to", "knead", "done"])


def test_a_recipe_the_domain_does_not_know_is_refused_with_the_known_ones():
    with pytest.raises(domains.DomainError, match="goals.g.recipe: unknown value 'paella'; valid: mushroom risotto"):
        domains.load(variant("risotto", goals={"g": {"recipe": "paella"}}, default_goal="g"))
    with pytest.raises(domains.DomainError, match="goals.g.recipe needs a domain that judges it"):
        domains.load(variant("hanoi", goals={"g": {"recipe": "mushroom risotto"}}, default_goal="g"))


def test_an_unknown_stacking_rule_names_the_rules():
    from executive.hw.world import World
    with pytest.raises(ScenarioError, match="unknown stacking rule 'jenga'; rules: free, hanoi"):
        World(variant("hanoi", rules={"stacking": "jenga"}))
