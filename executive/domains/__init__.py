"""Domain extensions: one package per world family, registered through `executive.hw.domain`.

A scenario names its domain (`domain = "kitchen"` imports `executive.domains.kitchen`). The
generic layers (`hw/`, `skills/`) never import anything here; a domain imports them.
"""
