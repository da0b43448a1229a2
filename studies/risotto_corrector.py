"""A scripted corrector that knows the recipe of Figure 6.10 (seed 6.3.2: the operator who watched
the robot cook and corrected it 21 times).

It reads only the robot's State, like an observer of the kitchen: what is in the sauce pan and
the bowl, what is chopped or cooked, whether the stove is on, what the robot holds and where it
stands. From that it knows what may come next: `options(state)` lists the acceptable next
instructions, the recipe's own order first; freedom the recipe leaves (stove before or after the
oil, the shallots chopped early or late, oil before or after the shallots, the final ingredients
in any order) is accepted, anything else is a wrong step and `answer(state)` is the correction.
Work in progress comes first: while the robot carries an ingredient, only the step that uses it
or puts it back is right.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

PAN, BOWL, BOARD = "sauce pan", "bowl", "cutting board"
TOOLS = ("spoon", "knife")

State = Mapping[str, Any]


def _amt(s: State, container: str, ingredient: str) -> str:
    return str(s.get(f"{container} {ingredient}", "none"))


def _held(s: State) -> list[str]:
    return [s[g] for g in ("right gripper", "left gripper") if s.get(g, "empty") != "empty"]


def _at(s: State, place: str) -> bool:
    return s.get("robot") == f"at {place}"


def _get(s: State, obj: str) -> str:
    """The next step towards holding `obj` (food on the board is reached at the board, the spoon
    on the stove at the sauce pan)."""
    if _at(s, obj) or (s.get(obj) == BOARD and _at(s, BOARD)) or (obj == "spoon" and _at(s, PAN)):
        return f"pick up {obj}"
    return f"move to {obj}"


def _pour(s: State, src: str, dst: str, amount: str) -> str:
    if src not in _held(s):
        return _get(s, src)
    return f"pour {src} into {dst} {amount}" if _at(s, dst) else f"move to {dst}"


def _put_back(s: State, obj: str) -> str:
    if obj == PAN:
        return "put sauce pan on stove" if _at(s, "stove") else "move to stove"
    if obj == "spoon":
        return "put spoon on stove" if (_at(s, PAN) or _at(s, "stove")) else f"move to {PAN}"
    return f"put {obj} on table" if (_at(s, "table") or _at(s, BOARD)) else "move to table"


def _chop(s: State, food: str) -> str | None:
    """Figure 6.12's chop: the food onto the board, the knife, chop; None when it is chopped."""
    if s.get(f"{food} state") != "raw":
        return None
    if s.get(food) != BOARD:
        if food not in _held(s):
            return _get(s, food)
        return f"put {food} on {BOARD}" if _at(s, BOARD) else f"move to {BOARD}"
    if "knife" not in _held(s):
        return _get(s, "knife")
    return f"chop {food}" if _at(s, BOARD) else f"move to {BOARD}"


def _add_chopped(s: State, food: str) -> str:
    """A chopped ingredient (on the board or the table) all into the pan."""
    return _pour(s, food, PAN, "all")


def _board_busy(s: State) -> bool:
    return any(s.get(f) == BOARD for f in ("mushrooms", "shallots", "chives"))


class RecipeCorrector:
    """`options(state)`: acceptable next instructions (preferred first); `answer(state)`: the correction."""

    def answer(self, state: State) -> str:
        return self.options(state)[0]

    def accepts(self, state: State, instruction: str) -> bool:
        return instruction.strip() in self.options(state)

    def options(self, s: State) -> list[str]:
        held = _held(s)
        # work in progress: an ingredient or a utensil in hand decides what comes next
        for obj in held:
            if obj in TOOLS:
                continue
            out = [self._with(s, obj)]
            if obj == "olive oil" and s.get("stove") == "off" and _at(s, PAN):
                out.append("turn on stove")  # the stove after the oil (allowed)
            return out
        if "knife" in held:
            busy = [f for f in ("mushrooms", "shallots", "chives") if s.get(f) == BOARD and s.get(f"{f} state") == "raw"]
            return [_chop(s, busy[0])] if busy else [_put_back(s, "knife")]
        out = self._recipe(s)
        if "move to spoon" in out and s.get("spoon") == "stove":
            out.append(f"move to {PAN}")  # the spoon rests on the stove, by the pan
        return list(dict.fromkeys(x for x in out if x))

    # -- what to do with the thing in hand ----------------------------------------------------
    def _with(self, s: State, obj: str) -> str:
        if obj == PAN:  # setting the mushrooms aside
            if _amt(s, PAN, "mushrooms") != "none" and s.get("stove") == "on":
                return f"pour {PAN} into {BOWL} all" if _at(s, BOWL) else f"move to {BOWL}"
            return _put_back(s, PAN)
        if obj == BOWL:
            if _amt(s, BOWL, "mushrooms") != "none" and s.get("stove") == "off":
                return f"pour {BOWL} into {PAN} all" if _at(s, PAN) else f"move to {PAN}"
            return _put_back(s, BOWL)
        if obj in ("mushrooms", "shallots", "chives"):
            if s.get(f"{obj} state") == "raw":
                return _chop(s, obj) or _put_back(s, obj)
            if _amt(s, PAN, obj) == "none" and self._may_add(s, obj):
                return _add_chopped(s, obj)
            return _put_back(s, obj)
        if obj == "chicken broth":
            return self._broth(s)
        want = self._pour_wanted(s, obj)
        return _pour(s, obj, PAN, want) if want else _put_back(s, obj)

    def _broth(self, s: State) -> str:
        """Broth in one hand, the spoon in the other: pour half a cup, stir, until two cups."""
        broth = _amt(s, PAN, "chicken broth")
        stirred = bool(s.get("stirred since last addition"))
        spoon = "spoon" in _held(s)
        if broth != "none" and not stirred:
            if not spoon:
                return "pick up spoon" if _at(s, PAN) else f"move to {PAN}"
            return "stir sauce pan" if _at(s, PAN) else f"move to {PAN}"
        if broth == "2 cup":
            return _put_back(s, "spoon") if spoon else _put_back(s, "chicken broth")
        if _amt(s, PAN, "white wine") == "none":
            return _put_back(s, "chicken broth")
        return _pour(s, "chicken broth", PAN, "1/2 cup")

    def _may_add(self, s: State, food: str) -> bool:
        if food == "mushrooms":
            return s.get("stove") == "on" and _amt(s, PAN, "olive oil") == "2 tbsp"
        if food == "shallots":
            return _amt(s, BOWL, "mushrooms") != "none" and _amt(s, PAN, "rice") == "none"
        return s.get("stove") == "off" and _amt(s, PAN, "chicken broth") == "2 cup"

    def _pour_wanted(self, s: State, src: str) -> str | None:
        """The amount of `src` the pan needs now, None if none."""
        aside = _amt(s, BOWL, "mushrooms") != "none"
        if src == "olive oil":
            if _amt(s, PAN, "mushrooms") == "none" and not aside and _amt(s, PAN, "olive oil") == "none":
                return "2 tbsp"
            if aside and _amt(s, PAN, "olive oil") == "none" and _amt(s, PAN, "rice") == "none":
                return "1 tbsp"
            return None
        if src == "rice":
            return "2 cup" if aside and _amt(s, PAN, "rice") == "none" and self._step3_done(s) else None
        if src == "white wine":
            ready = s.get("rice state") == "cooked" and _amt(s, PAN, "white wine") == "none"
            return "1 cup" if ready else None
        if src == "chicken broth":
            if _amt(s, PAN, "white wine") == "none" or _amt(s, PAN, "chicken broth") == "2 cup":
                return None
            if _amt(s, PAN, "chicken broth") != "none" and not s.get("stirred since last addition"):
                return None
            return "1/2 cup"
        if src == "parmesan cheese":
            done = s.get("stove") == "off" and _amt(s, PAN, "chicken broth") == "2 cup"
            return "1/2 cup" if done and _amt(s, PAN, "parmesan cheese") == "none" else None
        return None

    def _step3_done(self, s: State) -> bool:
        return _amt(s, PAN, "olive oil") == "1 tbsp" and _amt(s, PAN, "shallots") != "none"

    # -- the recipe, from what the kitchen shows ------------------------------------------------
    def _recipe(self, s: State) -> list[str]:
        pan = lambda i: _amt(s, PAN, i)  # noqa: E731
        on = s.get("stove") == "on"
        aside = _amt(s, BOWL, "mushrooms") != "none"
        ms = s.get("mushrooms state")
        # 1-2: oil warmed, mushrooms chopped, in, cooked
        if pan("mushrooms") == "none" and not aside and pan("rice") == "none":
            out = []
            if not on:
                out.append("move to sauce pan" if not _at(s, PAN) and not _at(s, "stove") else "turn on stove")
            if pan("olive oil") == "none":
                out.append(_get(s, "olive oil"))
            if on and pan("olive oil") == "2 tbsp" and ms == "chopped":
                out.append(_get(s, "mushrooms"))
            if ms == "raw":
                out.append(_chop(s, "mushrooms") if not _board_busy(s) or s.get("mushrooms") == BOARD else None)
            if s.get("shallots state") == "raw" and (not _board_busy(s) or s.get("shallots") == BOARD):
                out.append(_chop(s, "shallots"))
            if s.get("shallots") == BOARD and s.get("shallots state") == "chopped":
                out.append("pick up shallots")
            if s.get("mushrooms") == BOARD and ms == "chopped" and not (on and pan("olive oil") == "2 tbsp"):
                out.insert(0 if out else 0, "pick up mushrooms")
            return out
        if pan("mushrooms") != "none" and on and not aside and pan("rice") == "none":
            if ms == "cooking":
                out = ["wait 5 min"]
                if s.get("shallots state") == "raw" and (not _board_busy(s) or s.get("shallots") == BOARD):
                    out.append(_chop(s, "shallots"))
                if s.get("shallots") == BOARD and s.get("shallots state") == "chopped":
                    out.append("pick up shallots")
                return out
            return [_get(s, PAN)]  # cooked: set them aside
        # 3: 1 tbsp oil and the shallots, either order
        if aside and pan("rice") == "none" and on:
            out = []
            if pan("olive oil") == "none":
                out.append(_get(s, "olive oil"))
            if pan("shallots") == "none":
                if s.get("shallots state") == "raw":
                    out.append(_chop(s, "shallots"))
                else:
                    out.append("pick up shallots" if (_at(s, "shallots") or s.get("shallots") == BOARD and _at(s, BOARD))
                               else "move to shallots")
            if not out:
                out.append(_get(s, "rice"))
            return out
        # 4-5: rice, stir, wait, wine; broth half a cup at a time with stirring
        if on and pan("chicken broth") != "2 cup" or (on and not s.get("stirred since last addition")):
            return [self._cooking(s)]
        if on:
            if "spoon" in _held(s):
                return [_put_back(s, "spoon")]
            return ["turn off stove" if (_at(s, PAN) or _at(s, "stove")) else "move to sauce pan"]
        # 6: off the heat: mushrooms, chives, parmesan (any order), stir
        out = []
        if aside:
            out.append(_get(s, BOWL))
        if pan("chives") == "none":
            if s.get("chives state") == "raw":
                if "spoon" not in _held(s):
                    out.append(_chop(s, "chives"))
            else:
                out.append("pick up chives" if (_at(s, "chives") or s.get("chives") == BOARD and _at(s, BOARD))
                           else "move to chives")
        if pan("parmesan cheese") == "none":
            out.append(_get(s, "parmesan cheese"))
        if out:
            return out if "spoon" not in _held(s) else [_put_back(s, "spoon")]
        if not s.get("stirred since last addition"):
            if "spoon" in _held(s):
                return ["stir sauce pan" if _at(s, PAN) else "move to sauce pan"]
            return [_get(s, "spoon") if not _at(s, PAN) else "pick up spoon"]
        if "spoon" in _held(s):
            return [_put_back(s, "spoon")]
        return ["done"]

    def _cooking(self, s: State) -> str:
        pan = lambda i: _amt(s, PAN, i)  # noqa: E731
        spoon = "spoon" in _held(s)
        if pan("rice") == "none":
            return _put_back(s, "spoon") if spoon else _get(s, "rice")
        stirred = bool(s.get("stirred since last addition"))
        if pan("white wine") == "none":
            if not stirred or s.get("rice state") != "cooked":
                if not stirred:
                    if not spoon:
                        return _get(s, "spoon") if not _at(s, PAN) else "pick up spoon"
                    return "stir sauce pan" if _at(s, PAN) else f"move to {PAN}"
                return "wait 2 min"
            return _put_back(s, "spoon") if spoon else _get(s, "white wine")
        # broth: spoon and broth in hand, then pour / stir in turn
        if not spoon:
            return _get(s, "spoon") if not _at(s, PAN) else "pick up spoon"
        if "chicken broth" not in _held(s):
            if pan("chicken broth") == "2 cup" or (pan("chicken broth") != "none" and not stirred):
                return "stir sauce pan" if _at(s, PAN) else f"move to {PAN}"
            if pan("chicken broth") == "none" and not stirred and _at(s, PAN) and False:
                return "stir sauce pan"
            return _get(s, "chicken broth")
        if not _at(s, PAN):
            return f"move to {PAN}"
        if pan("chicken broth") != "none" and not stirred:
            return "stir sauce pan"
        return "pour chicken broth into sauce pan 1/2 cup"


# -- driving an autonomous run -------------------------------------------------------------------

def corrected_run(session, corrector: RecipeCorrector | None = None, *, max_corrections: int = 60,
                  max_ticks: int = 2_000_000) -> dict:
    """Run an ExecutionSession (built with wait_for_help=True) to its end, answering every help
    request and replacing every step the corrector disagrees with, right after it ends (the
    session backtracks it). Returns {outcome, corrections: [...], steps, goal_reached}."""
    corrector = corrector or RecipeCorrector()
    fixes: list[dict] = []
    checked = 0
    # The state a help request was raised in, as the help feedback carries it (protocol `help` data),
    # not read from the session's internals.
    asked: dict[str, Any] = {}
    notify = session.notify

    def on_feedback(kind: str, text: str, data: dict) -> None:
        if kind == "help":
            asked["state"] = data.get("state") or {}
        notify(kind, text, data)

    session.notify = on_feedback
    if session.record_id is None and getattr(session, "initial_state", None) is None:
        session.start()
    for _ in range(max_ticks):
        outcome = session.tick()
        if session.waiting:
            state = asked.get("state", {})
            answer = corrector.answer(state)
            fixes.append({"kind": "help", "reason": session.decide.help.kind if session.decide.help else None,
                          "answer": answer, "step": len(session.steps)})
            error = session.correct(answer, "corrector")
            if error:
                raise RuntimeError(f"correction '{answer}' refused: {error}")
            checked = len(session.steps)
        elif len(session.steps) > checked:
            step = session.steps[-1]
            checked = len(session.steps)
            if step.result == "success" and step.instruction != "done" \
                    and not corrector.accepts(step.state_before, step.instruction):
                answer = corrector.answer(step.state_before)
                fixes.append({"kind": "wrong step", "wrong": step.instruction, "answer": answer,
                              "by": step.chosen_by, "parent": step.parent, "step": step.index})
                error = session.correct(answer, "corrector")
                if error:
                    raise RuntimeError(f"correction '{answer}' refused: {error}")
                checked = len(session.steps)
        if len(fixes) > max_corrections or (outcome != "running" and not session.waiting):
            break
    session.notify = notify
    return {"outcome": session.result.outcome, "reason": session.result.reason, "corrections": fixes,
            "steps": len(session.steps), "goal_reached": session.world.goal_reached()}
