"""What the teaching page asks the daemon besides commands: the vocabulary, which words can fill the
next slot of an instruction *now*, and the library of learned subtasks (list, rename).

The seed's second-generation interface (5.4.1) offers verb-dependent lists: after "put", only what the
robot holds; after "put blue disk on", only the places that take it. We get those lists from the skills'
own preconditions, evaluated on the live world: for the slot being filled, every precondition whose roles
are all bound by then (the words already chosen plus the candidate) must hold. A precondition that
needs a later slot is left to that slot, so a choice offered here can still be refused later only by a
rule that depends on words not yet chosen — and then the daemon's refusal names it, as for typed text.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

from executive.hw.world import World
from executive.scenario import Scenario
from executive.skills.catalog import spec_for
from executive.skills.bound import Bound
from executive.skills.run import failed_conditions
from executive.vocabulary import GRIPPERS, PUT_RELATIONS

log = logging.getLogger("executive.page")

AMOUNTS = ("1 tbsp", "2 tbsp", "1/4 cup", "1/2 cup", "1 cup", "all")
DURATIONS = ("30 s", "1 min", "2 min", "5 min", "10 min")


@dataclass(frozen=True)
class Slot:
    """One word position of a verb's sentence: which role it binds, what pool it draws from, and the
    fixed words printed before it ("into" in pour X into Y)."""

    role: str  # object | relation | ref | amount | gripper
    pool: str  # names | movable | relations | amounts | durations | grippers
    before: str = ""
    optional: bool = False


#: the sentence shape of each verb, in the order the language writes it (PROTOCOL.md's table)
SHAPES: dict[str, tuple[Slot, ...]] = {
    "move to": (Slot("object", "names"),),
    "pick up": (Slot("object", "movable"), Slot("gripper", "grippers", "with", optional=True)),
    "put": (Slot("object", "movable"), Slot("relation", "relations"), Slot("ref", "names")),
    "pour": (Slot("object", "movable"), Slot("ref", "names", "into"), Slot("amount", "amounts")),
    "stir": (Slot("object", "names"),),
    "chop": (Slot("object", "names"),),
    "wait": (Slot("amount", "durations"),),
    "turn on": (Slot("object", "names"),),
    "turn off": (Slot("object", "names"),),
    "open": (Slot("object", "names"),),
    "close": (Slot("object", "names"),),
    "done": (),
}


def shape_of(verb: str) -> tuple[Slot, ...]:
    """A verb's sentence shape; a verb a domain added reads `VERB OBJECT` or `VERB` (its skill's roles)."""
    if verb in SHAPES:
        return SHAPES[verb]
    return (Slot("object", "names"),) if "object" in spec_for(verb).roles else ()


class ChoiceError(ValueError):
    """A partial instruction the page cannot have built; the message says what would be valid."""


def vocabulary(scenario: Scenario, *, tasks: list[str], subtasks: list[str]) -> dict:
    """Everything the builder's buttons can ever show for this scenario (independent of the world)."""
    verbs = [v for v in scenario.lexicon().verbs]
    return {
        "ok": True, "scenario": scenario.name, "description": scenario.description,
        "verbs": verbs, "objects": list(scenario.object_names), "fixtures": list(scenario.fixture_names),
        "grippers": list(GRIPPERS), "relations": list(PUT_RELATIONS), "amounts": list(AMOUNTS),
        "durations": list(DURATIONS),
        "shapes": {v: [{"role": s.role, "before": s.before, "optional": s.optional} for s in shape_of(v)]
                   for v in verbs},
        "tasks": tasks, "subtasks": subtasks,
    }


def _pool(slot: Slot, scenario: Scenario) -> list[str]:
    return {
        "names": list(scenario.object_names) + list(scenario.fixture_names),
        "movable": list(scenario.object_names),
        "relations": list(PUT_RELATIONS),
        "amounts": list(AMOUNTS),
        "durations": list(DURATIONS),
        "grippers": list(GRIPPERS),
    }[slot.pool]


def _bind(world: World, roles: dict[str, str]) -> Bound:
    return Bound(world, object=roles.get("object"), ref=roles.get("ref"), relation=roles.get("relation"),
                 gripper=roles.get("gripper"), amount=roles.get("amount"))


def _holds(world: World, verb: str, roles: dict[str, str]) -> tuple[bool, str]:
    """Do the verb's preconditions over the bound roles hold? (reason of the first that does not)"""
    spec = spec_for(verb)
    # optional roles left out mean "any" (pick up X: a free gripper), so their conditions apply at once
    bound = set(roles) | set(spec.optional_roles)
    conds = [c for c in spec.preconditions if set(c.roles) <= bound]
    try:
        reasons = failed_conditions(conds, _bind(world, roles))
    except Exception:  # a predicate that cannot judge a partial binding: leave it to the daemon's check
        log.debug("precondition check of %s %s failed", verb, roles, exc_info=True)
        return True, ""
    return (not reasons), (reasons[0] if reasons else "")


def choices(world: World, scenario: Scenario, verb: str | None, words: list[str]) -> dict:
    """The words that can fill the next slot of `verb words...` now, and whether the sentence is complete.

    Answer: `{"ok", "text", "slot": role or null, "before": fixed word, "choices": [...],
    "refused": {word: reason} (the pool's words left out, with why), "complete": bool, "optional": bool}`.
    """
    verbs = list(scenario.lexicon().verbs)
    if verb is None:
        return {"ok": True, "text": "", "slot": "verb", "before": "", "choices": verbs, "refused": {},
                "complete": False, "optional": False}
    if verb not in verbs:
        raise ChoiceError(f"unknown verb {verb!r} for {scenario.name}; valid verbs: {', '.join(verbs)}")
    shape = shape_of(verb)
    if len(words) > len(shape):
        raise ChoiceError(f"'{verb}' takes at most {len(shape)} words after it, got {len(words)}: {words}")
    world.advance()  # a domain's process state (cooking) up to now
    roles: dict[str, str] = {}
    text = [verb]
    for slot, word in zip(shape, words):
        pool = _pool(slot, scenario)
        if word not in pool:
            raise ChoiceError(f"'{word}' cannot be the {slot.role} of '{verb}'; valid: {', '.join(pool)}")
        roles[slot.role] = word
        if slot.before:
            text.append(slot.before)
        text.append(word)
    rest = shape[len(words):]
    if verb == "put" and roles.get("relation") == "down":
        rest = ()  # put X down takes no reference
    complete = all(s.optional for s in rest)
    if not rest:
        return {"ok": True, "text": " ".join(text), "slot": None, "before": "", "choices": [], "refused": {},
                "complete": True, "optional": False}
    slot = rest[0]
    offered: list[str] = []
    refused: dict[str, str] = {}
    ok0, why0 = _holds(world, verb, {})
    for word in _pool(slot, scenario):
        if not ok0:
            refused[word] = why0
            continue
        if slot.role == "ref" and word == roles.get("object"):
            refused[word] = f"{word} is the object itself"
            continue
        ok, why = _holds(world, verb, {**roles, slot.role: word})
        if ok and slot.role == "relation" and word != "down":
            ok, why = _any_ref(world, scenario, verb, {**roles, "relation": word})
        if ok:
            offered.append(word)
        else:
            refused[word] = why
    return {"ok": True, "text": " ".join(text), "slot": slot.role, "before": slot.before, "choices": offered,
            "refused": refused, "complete": complete, "optional": slot.optional}


def _any_ref(world: World, scenario: Scenario, verb: str, roles: dict[str, str]) -> tuple[bool, str]:
    """A relation is offered only if some reference can follow it now."""
    why = ""
    for ref in list(scenario.object_names) + list(scenario.fixture_names):
        if ref == roles.get("object"):
            continue
        ok, reason = _holds(world, verb, {**roles, "ref": ref})
        if ok:
            return True, ""
        why = why or reason
    return False, why or f"nothing can be put {roles['relation']} anything now"


# -- the library panel -----------------------------------------------------------------------------
def library_listing(library) -> dict:
    """Learned tasks and subtasks (name, parameters, what it does), for the page's library panel."""
    from executive.session.learning import task_policies

    subtasks: dict[str, dict] = {}
    tasks = []
    for policy in task_policies(library):
        tasks.append(policy.task)
        for name, (sub, _diagram) in policy.library().items():
            entry = subtasks.setdefault(name, {"name": name, "parameters": list(sub.params),
                                               "steps": list(sub.template), "tasks": []})
            entry["tasks"].append(policy.task)
    from executive.session.fleet import imported_policy  # pulled from other robots: listed with their origin
    pulled = imported_policy(library, exclude=subtasks)
    for name, (sub, _diagram) in (pulled.library() if pulled else {}).items():
        origin = (library.diagram_versions(name)[-1].get("meta") or {}).get("origin") or {}
        subtasks[name] = {"name": name, "parameters": list(sub.params), "steps": list(sub.template), "tasks": [],
                          "origin": origin}
    demos = {}
    for info in library.records(kind="demonstration"):
        demos[info.task] = demos.get(info.task, 0) + 1
    return {"ok": True, "tasks": sorted(set(tasks)), "subtasks": [subtasks[n] for n in sorted(subtasks)],
            "demonstrations": demos}


def rename_subtask(library, old: str, new: str) -> list[str]:
    """Rename a subtask everywhere (each task policy that calls it, and its own diagram); the tasks touched.
    Raises ValueError naming the known subtasks or why the new name cannot be used."""
    from executive.decision import policy_from_json

    touched = []
    pending = []
    for task in library.diagram_names(kind="task"):
        versions = library.diagram_versions(task)
        for who in sorted({v["instructor"] for v in versions}, key=lambda x: x or ""):
            newest = max(v["version"] for v in versions if v["instructor"] == who)
            policy = policy_from_json(library.load_diagram(task, version=newest, instructor=who)[1], task)
            if old not in getattr(policy, "subtasks", {}):
                continue
            policy.rename(old, new)  # ValueError when the name is taken or malformed: nothing stored yet
            pending.append((task, who, policy))
    own = old in library.diagram_names(kind="subtask")
    if not pending and not own:
        known = sorted({n for p in _policies(library) for n in p.subtasks} | set(library.diagram_names(kind="subtask")))
        raise ValueError(f"no subtask named '{old}'; known subtasks: {', '.join(known) or 'none'}")
    for task, who, policy in pending:
        library.save_diagram(task, policy.to_json(), instructor=who,
                             meta={"format": policy.kind, "source": f"rename {old} -> {new}"})
        touched.append(task if who is None else f"{task} ({who})")
    if own:
        library.rename_diagram(old, new)
    return touched


def _policies(library):
    from executive.session.learning import task_policies
    return task_policies(library)
