"""'stir it' after 'pour the oil into the pan' stirs the pan (it stirred the oil: refused).

"it" stood for what was named last, the poured thing; for stir it is what was last poured or put
into, stirred or moved to. Real risotto kitchen, with the spoon: the stir then succeeds.
"""

import pytest

from tests.teaching_helpers import teaching

POUR = ["pour the olive oil into the sauce pan 2 tbsp", "pour 2 tbsp of olive oil into the pan",
        "add two tablespoons of olive oil to the sauce pan"]


@pytest.mark.parametrize("pour", POUR)
@pytest.mark.parametrize("stir", ["stir it", "mix it", "Stir it please.", "stir"])
def test_stir_it_after_a_pour_is_the_pan(pour, stir):
    with teaching("risotto") as (s, world):
        for text in ("move to spoon", "pick up spoon", "move to olive oil", "pick up olive oil", "move to sauce pan", pour):
            result = s.command(text)
            assert result.status == "success", (text, result.reason)
        stirred = s.command(stir)
        assert (stirred.text, stirred.status) == ("stir sauce pan", "success"), (stirred.text, stirred.reason)


def test_stir_it_at_another_container_is_that_one():
    with teaching("risotto") as (s, world):
        for text in ("move to olive oil", "pick up olive oil", "move to sauce pan", "pour olive oil into sauce pan 2 tbsp",
                     "move to bowl"):
            assert s.command(text).status == "success", text
        assert s.command("stir it").text == "stir bowl"
