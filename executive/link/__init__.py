"""Zenoh link: key expressions, messages, the daemon's server side and the clients' helper.

Knows nothing of the world, the tree or the diagrams; the daemon plugs a handler into LinkServer.
"""

from executive.link.client import LinkClient, NoReply, Subscription
from executive.link.config import DEFAULT_ENDPOINT, ConfigError, add_arguments, config_from_args, make_config
from executive.link.keys import COMMANDS, DEFAULT_ROBOT, QUERIES, Keys, keys
from executive.link.messages import (
    MAX_PAYLOAD, CorrectionRequest, DemonstrationRequest, ExecuteRequest, Feedback, InstructionRequest,
    InterruptRequest, RequestError, StatePublication, Verdict, parse_request)
from executive.link.server import LinkError, LinkServer
from executive.link.shutdown import ShutdownSignals

__all__ = [
    "COMMANDS", "DEFAULT_ENDPOINT", "DEFAULT_ROBOT", "MAX_PAYLOAD", "ConfigError", "CorrectionRequest",
    "DemonstrationRequest", "ExecuteRequest", "Feedback", "InstructionRequest", "InterruptRequest", "Keys",
    "LinkClient", "LinkError", "LinkServer", "NoReply", "QUERIES", "RequestError", "ShutdownSignals", "StatePublication", "Subscription",
    "Verdict", "add_arguments", "config_from_args", "keys", "make_config", "parse_request",
]
