"""Scripts the way first-time users write them (issue 10): Figure 6.10 read literally, in the
canonical language, without knowing which paths the project's own scripts happen to take — light the
stove as soon as the robot is there, put knives and spoons *down* wherever they are, keep the spoon
in hand while pouring broth. Used by tests/body and bench/planning.py."""

from __future__ import annotations


def fetch_pour(src: str, dst: str, amount: str, back: str = "table") -> list[str]:
    return [f"move to {src}", f"pick up {src}", f"move to {dst}", f"pour {src} into {dst} {amount}",
            f"move to {back}", f"put {src} on {back}"]


def chop_and_add(food: str) -> list[str]:
    """How a new user chops: knife, food to the board, chop, knife *down* (where it is: on the board
    or beside it), the food into the pan, the empty cup back to the table."""
    return ["move to knife", "pick up knife", f"move to {food}", f"pick up {food}", "move to cutting board",
            f"put {food} on cutting board", f"chop {food}", "put knife down", f"pick up {food}",
            "move to sauce pan", f"pour {food} into sauce pan all", "move to table", f"put {food} on table"]


def natural_risotto() -> list[str]:
    """Figure 6.10 in the canonical language, the way a first-time instructor reads it: go to the
    stove and light it first, put knives and spoons *down*, stir with a spoon kept in hand."""
    return (["move to stove", "turn on stove"] + fetch_pour("olive oil", "sauce pan", "2 tbsp")
            + chop_and_add("mushrooms") + ["wait 5 min", "move to sauce pan", "pick up sauce pan", "move to bowl",
                                           "pour sauce pan into bowl all", "move to stove", "put sauce pan on stove"]
            + fetch_pour("olive oil", "sauce pan", "1 tbsp") + chop_and_add("shallots")
            + fetch_pour("rice", "sauce pan", "2 cup")
            + ["move to spoon", "pick up spoon", "move to sauce pan", "stir sauce pan", "wait 2 min", "put spoon down"]
            + fetch_pour("white wine", "sauce pan", "1 cup")
            + ["move to spoon", "pick up spoon", "move to chicken broth", "pick up chicken broth", "move to sauce pan"]
            + ["pour chicken broth into sauce pan 1/2 cup", "stir sauce pan"] * 4
            + ["put spoon down", "move to table", "put chicken broth on table"]
            + ["move to stove", "turn off stove", "move to bowl", "pick up bowl", "move to sauce pan",
               "pour bowl into sauce pan all", "move to table", "put bowl on table"]
            + chop_and_add("chives") + fetch_pour("parmesan cheese", "sauce pan", "1/2 cup")
            + ["move to spoon", "pick up spoon", "stir sauce pan", "put spoon down", "done"])
