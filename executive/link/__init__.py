"""Zenoh link: key expressions, messages, the daemon's server side and the clients' helper.

Knows nothing of the world, the tree or the diagrams; the daemon plugs a handler into LinkServer.
"""

from executive.link.client import LinkClient, NoReply, Subscription
from executive.link.config import DEFAULT_ENDPOINT, ConfigError, add_arguments, config_from_args, make_config
from executive.link.keys import COMMANDS, DEFAULT_ROBOT, QUERIES, Keys, keys

# The messages (pydantic models) and the server are imported on first use: a client command
# (`executive interrupt pause`) needs neither, and it must start quickly (issue 15 item 4).
_LAZY = {
    **dict.fromkeys(("MAX_PAYLOAD", "CorrectionRequest", "DemonstrationRequest", "ExecuteRequest", "Feedback",
                     "InstructionRequest", "InterruptRequest", "RequestError", "StatePublication", "Verdict",
                     "parse_request"), "executive.link.messages"),
    **dict.fromkeys(("LinkError", "LinkServer", "Pending"), "executive.link.server"),
    "ShutdownSignals": "executive.link.shutdown",
}


def __getattr__(name: str):
    if name in _LAZY:
        import importlib
        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'executive.link' has no attribute {name!r}")

__all__ = [
    "COMMANDS", "DEFAULT_ENDPOINT", "DEFAULT_ROBOT", "MAX_PAYLOAD", "ConfigError", "CorrectionRequest",
    "DemonstrationRequest", "ExecuteRequest", "Feedback", "InstructionRequest", "InterruptRequest", "Keys",
    "LinkClient", "LinkError", "LinkServer", "NoReply", "Pending", "QUERIES", "RequestError", "ShutdownSignals", "StatePublication", "Subscription",
    "Verdict", "add_arguments", "config_from_args", "keys", "make_config", "parse_request",
]
