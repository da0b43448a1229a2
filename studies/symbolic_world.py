"""A small symbolic pick-and-place world for decision-layer tests of subtask reuse across tasks.

Feature names and values follow perception: each movable object → the fixture it rests on/in or
the gripper holding it; `left gripper` / `right gripper` → held object or `empty`; `robot` →
`home` or `at X`. Only move / pick up / put (on, in, left of, right of) are modelled, with the
preconditions that matter to a policy: the robot must be at what it picks up or puts onto, and a
put needs the object in hand. Tasks are given as (object → target fixture, relation, reference).
"""

from __future__ import annotations

import random
from collections.abc import Mapping, Sequence

from executive.decision.policy import Action, resolve
from executive.language import parse
from executive.vocabulary import GRASP_ORDER as GRIPPERS



class Refused(ValueError):
    pass


def initial_state(objects: Mapping[str, str], robot: str = "home") -> dict[str, str]:
    s = dict(objects)
    s.update({"left gripper": "empty", "right gripper": "empty", "robot": robot})
    return s


def _place(state: Mapping[str, str], thing: str) -> str:
    """The fixture a thing is at: an object's resting place, a fixture itself."""
    return state.get(thing, thing)


def apply(state: Mapping[str, str], text: str) -> dict[str, str]:
    ins = parse(text)
    s = dict(state)
    if ins.verb == "move to":
        s["robot"] = f"at {ins.obj}"
        return s
    if ins.verb == "pick up":
        x = ins.obj
        if x not in s or s[x] in GRIPPERS:
            raise Refused(f"cannot pick up {x}")
        if s["robot"] not in (f"at {x}", f"at {s[x]}"):
            raise Refused(f"the robot is {s['robot']}, not at {x}")
        free = [g for g in GRIPPERS if s[g] == "empty"]
        if not free:
            raise Refused("both grippers are full")
        s[free[0]], s[x] = x, free[0]
        return s
    if ins.verb == "put":
        x, y = ins.obj, ins.ref
        held = [g for g in GRIPPERS if s[g] == x]
        if not held:
            raise Refused(f"the robot does not hold {x}")
        if ins.relation == "down":
            where = s["robot"][3:] if s["robot"].startswith("at ") else "floor"
            s[held[0]], s[x] = "empty", _place(s, where)
            return s
        if s["robot"] not in (f"at {y}", f"at {_place(s, y)}"):
            raise Refused(f"the robot is not at {y}")
        s[held[0]] = "empty"
        s[x] = y if ins.relation in ("on", "in") else _place(s, y)
        return s
    raise Refused(f"'{text}' is not modelled here")


def fetch_place_steps(obj: str, via: str, relation: str, ref: str) -> list[str]:
    """move to obj, pick up obj, move to via, put obj REL ref."""
    return [f"move to {obj}", f"pick up {obj}", f"move to {via}", f"put {obj} {relation} {ref}"]


def demonstration(start: Mapping[str, str], instructions: Sequence[str]) -> list[tuple[dict, str]]:
    state = initial_state(start)
    out = []
    for text in instructions:
        out.append((state, text))
        state = apply(state, text)
    out.append((state, "done"))
    return out


# -- two tasks that share fetching ---------------------------------------------------------------

KITCHEN_START = {"cup 1": "counter", "cup 2": "counter", "bowl 1": "counter",
                 "pan 1": "counter", "pan 2": "counter", "pot 1": "counter"}
KITCHEN_GOAL = [("cup 1", "sink", "in", "sink"), ("cup 2", "sink", "in", "sink"), ("bowl 1", "sink", "in", "sink"),
                ("pan 1", "stove", "on", "stove"), ("pan 2", "stove", "on", "stove"), ("pot 1", "stove", "on", "stove")]

TABLE_START = {"plate 1": "dining table", "fork 1": "counter", "knife 1": "counter", "cup 3": "counter",
               "plate 2": "dining table", "fork 2": "counter", "knife 2": "counter"}
TABLE_GOAL = [("fork 1", "dining table", "left of", "plate 1"), ("knife 1", "dining table", "right of", "plate 1"),
              ("fork 2", "dining table", "left of", "plate 2"), ("knife 2", "dining table", "right of", "plate 2"),
              ("cup 3", "dining table", "right of", "plate 1")]


def task_demonstrations(start, goal, n: int, seed: int, prefix: str, *, vary: int = 2) -> list[dict]:
    """n scripted instructors: most place things in the goal's order, `vary` of them (seeded)
    swap two placements, as people do when the order does not matter."""
    rng = random.Random(seed)
    out = []
    for i in range(n):
        order = list(goal)
        if i >= n - vary:
            a, b = rng.sample(range(len(order)), 2)
            order[a], order[b] = order[b], order[a]
        steps = [t for obj, via, rel, ref in order for t in fetch_place_steps(obj, via, rel, ref)]
        out.append({"steps": demonstration(start, steps), "instructor": f"{prefix}{i + 1:02d}"})
    return out


def goal_reached(state: Mapping[str, str], goal) -> bool:
    return all(state.get(obj) == (ref if rel in ("on", "in") else via) for obj, via, rel, ref in goal)


def run_policy(policy, start: Mapping[str, str], *, max_steps: int = 200) -> dict:
    """Drive a policy like the Decide node does; {"outcome", "steps", "options", "state"}."""
    state = initial_state(start)
    stack = [policy.root()]
    steps: list[str] = []
    for _ in range(max_steps * 4):
        choice = resolve(policy, state, stack)
        if not choice.chosen:
            return {"outcome": choice.kind, "steps": steps, "options": list(choice.options), "state": state}
        if choice.action == Action.FINISH:
            return {"outcome": "finished", "steps": steps, "options": [], "state": state}
        if len(steps) >= max_steps:
            break
        try:
            state = apply(state, choice.text)
        except Refused:
            return {"outcome": "failed", "steps": steps + [choice.text], "options": [], "state": state}
        steps.append(choice.text)
    return {"outcome": "loop", "steps": steps, "options": [], "state": state}
