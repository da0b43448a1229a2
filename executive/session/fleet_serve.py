"""The daemon's fleet queryables: `l3d/<robot>/library/**` (read-only library) and `l3d/<robot>/status`.

Declared on the daemon's own Zenoh session (the LinkServer's), so a router reaches them as it reaches
the commands. Each query is handed to the daemon's main thread (`ask`, the daemon's `_asker`), which
owns SQLite; the reply is `{"ok": true, ...}` or `{"ok": false, "error": ...}`, exactly once.
"""

from __future__ import annotations

import json
import logging
from collections.abc import Callable
from typing import Any

import zenoh

log = logging.getLogger("executive.fleet")
_JSON = zenoh.Encoding.APPLICATION_JSON


class FleetQueryables:
    def __init__(self, session: zenoh.Session, robot: str, ask: Callable[[dict], Any]) -> None:
        self.prefix = f"l3d/{robot}"
        self._ask = ask
        # `library/*/**` leaves the bare `library` key (the page's list/rename query) to its own queryable
        self._queryables = [
            session.declare_queryable(f"{self.prefix}/library/*/**", self._on_library, complete=True),
            session.declare_queryable(f"{self.prefix}/status", self._on_status, complete=True)]

    def _reply(self, query: zenoh.Query, request: dict) -> None:
        try:
            with query:
                try:
                    reply = self._ask(request)
                except Exception as exc:
                    log.exception("fleet query %r failed", request)
                    reply = {"ok": False, "error": f"internal error while answering {request.get('path')}: {exc}"}
                query.reply(str(query.key_expr) if "*" not in str(query.key_expr) else f"{self.prefix}/{request['path']}",
                            json.dumps(reply).encode(), encoding=_JSON)
        except Exception:
            log.exception("replying to a fleet query failed")

    def _on_library(self, query: zenoh.Query) -> None:
        key = str(query.key_expr)
        path = key.removeprefix(f"{self.prefix}/library/")
        if any(c in path for c in "*$"):
            with query:
                query.reply(f"{self.prefix}/library/index", json.dumps(
                    {"ok": False, "error": f"{key!r}: ask one concrete key: {self.prefix}/library/index,"
                                           f" .../library/task/<name> or .../library/subtask/<name>"}).encode(),
                            encoding=_JSON)
            return
        self._reply(query, {"path": f"library/{path}"})

    def _on_status(self, query: zenoh.Query) -> None:
        self._reply(query, {"path": "status"})

    def close(self) -> None:
        for q in self._queryables:
            try:
                q.undeclare()
            except Exception:
                pass
        self._queryables = []
