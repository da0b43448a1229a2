"""The generic basis behaviours, one module each; importing this package registers them all.

Domain behaviours (the kitchen's pour, stir, chop, turn on/off, open/close) register with their
domain (`executive/domains/*`), which a scenario names.
"""

from executive.skills.library import done, move_to, pick_up, put, wait  # noqa: F401  (registers)
