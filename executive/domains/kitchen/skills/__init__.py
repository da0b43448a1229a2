"""The kitchen's basis behaviours; importing this package registers them."""

from executive.domains.kitchen.skills import chop, door, pour, stir, switch  # noqa: F401  (registers)
