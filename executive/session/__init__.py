"""The application layer: wires hw, bt, decision and memory into sessions the CLI and daemon run.

It is the only layer that sees all the others; each of them stays usable without it.
"""
