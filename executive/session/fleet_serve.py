"""The daemon's fleet side: `l3d/<robot>/library/**` and `l3d/<robot>/status` served, and, with fleet
offers on, the other robots' skills fetched and kept (read-only) for the matcher and for pulls.

Declared on the daemon's own Zenoh session (the LinkServer's), so a router reaches them as it reaches
the commands.

Serving `library/**`: a library index costs ~0.1-1 s to compute (every task's demonstrations are read
to find the objects and instructors), far too long for the daemon's main thread, which paces the
robot. So those queries are answered on this module's own worker thread (the Library is safe to share
between threads; its lock is held per call, so the robot's step writes interleave), and each answer
is memoised by the library's signature (`fleet.signature`: what changed since) — asking again, as every
other robot's cache does, costs two small SQL reads. `status` reads the live daemon and is answered
on the main thread (`ask`, the daemon's `_asker`).

Fleet offers (`FleetCache`): a background thread follows the liveliness tokens `l3d/*/alive`, asks
every other robot for its `library/index` every REFRESH seconds (at once when a robot appears), and
fetches each subtask and task whose version it has not seen. The main thread only ever reads a
snapshot (`remote()`), so a demonstration start never waits on the network; what a robot that went
away offered is dropped as soon as its token goes.
"""

from __future__ import annotations

import json
import logging
import threading
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import zenoh

from executive.link.keys import ALIVE_ANY, Keys, robot_of_alive

log = logging.getLogger("executive.fleet")
_JSON = zenoh.Encoding.APPLICATION_JSON

#: s between two index requests to each other robot (a robot that appears is asked at once)
REFRESH = 2.0
#: s a fleet query waits for a robot's answer
QUERY_TIMEOUT = 3.0


def zenoh_ask(session: zenoh.Session, key: str, timeout: float = QUERY_TIMEOUT) -> dict | None:
    """The first JSON reply to a query on `key`, or None when nobody answered in time."""
    from executive.link.fleet import ask_json
    return ask_json(session, key, timeout)


class FleetCache:
    """Other robots' skills, as their daemons serve them: robot -> {"subtasks": {name: doc}, "tasks": {...}}.

    Written by its own thread, read by the daemon's main thread through `remote()` (a snapshot)."""

    def __init__(self, session: zenoh.Session, robot: str, *, period: float = REFRESH) -> None:
        self._session, self.robot, self.period = session, robot, period
        self._lock = threading.Lock()
        self._robots: dict[str, dict] = {}  # robot -> {"subtasks": {name: doc}, "tasks": {name: doc}, "index": {...}}
        self._alive: set[str] = set()
        self._wake = threading.Event()
        self._stop = threading.Event()
        self.refreshed = 0  # completed refresh rounds (tests and status wait on it)
        self._token = session.liveliness().declare_subscriber(ALIVE_ANY, self._on_alive, history=True)
        self._thread = threading.Thread(target=self._loop, name="fleet-cache", daemon=True)
        self._thread.start()

    def _on_alive(self, sample: zenoh.Sample) -> None:  # Zenoh's thread: note it, wake the worker
        robot = robot_of_alive(sample.key_expr)
        if robot is None or robot == self.robot:
            return
        with self._lock:
            if sample.kind == zenoh.SampleKind.PUT:
                self._alive.add(robot)
            else:
                self._alive.discard(robot)
                self._robots.pop(robot, None)  # a robot that went away offers nothing any more
        self._wake.set()

    def _loop(self) -> None:
        while not self._stop.is_set():
            try:
                self._refresh()
            except Exception:  # the network or a robot's odd answer must not end the cache
                if not self._stop.is_set():
                    log.warning("refreshing the fleet's skills failed", exc_info=True)
            self._wake.wait(self.period)
            self._wake.clear()

    def _refresh(self) -> None:
        with self._lock:
            robots = sorted(self._alive)
        for robot in robots:
            if self._stop.is_set():
                return
            idx = zenoh_ask(self._session, Keys(robot).library_index)
            if not idx or not idx.get("ok"):
                continue
            with self._lock:
                known = self._robots.get(robot, {"subtasks": {}, "tasks": {}})
            fresh: dict[str, Any] = {"index": idx, "subtasks": {}, "tasks": {}}
            for kind, entries in (("subtask", idx.get("subtasks", [])), ("task", idx.get("tasks", []))):
                for entry in entries:
                    old = known[f"{kind}s"].get(entry["name"])
                    if old is not None and old.get("version") == entry.get("version"):
                        fresh[f"{kind}s"][entry["name"]] = old
                        continue
                    doc = zenoh_ask(self._session, Keys(robot).library_doc(kind, entry['name']))
                    if doc and doc.get("ok"):
                        fresh[f"{kind}s"][entry["name"]] = doc
            with self._lock:
                if robot in self._alive:
                    self._robots[robot] = fresh
        with self._lock:
            self.refreshed += 1

    def remote(self) -> dict[str, dict]:
        """robot -> {"subtasks": {name: doc}, "tasks": {name: doc}} of every live robot (not this one)."""
        with self._lock:
            return {r: {"subtasks": dict(v["subtasks"]), "tasks": dict(v["tasks"])} for r, v in self._robots.items()}

    def summary(self) -> dict:
        with self._lock:
            return {"refreshed": self.refreshed,
                    "robots": {r: {"subtasks": sorted(v["subtasks"]), "tasks": sorted(v["tasks"])}
                               for r, v in sorted(self._robots.items())}}

    def close(self) -> None:
        self._stop.set()
        self._wake.set()
        try:
            self._token.undeclare()
        except Exception:
            pass
        self._thread.join(timeout=QUERY_TIMEOUT + 1)


class FleetQueryables:
    """`l3d/<robot>/library/**` and `status`; with `offer_fleet(True)`, the FleetCache too."""

    def __init__(self, session: zenoh.Session, robot: str, ask: Callable[[dict], Any], *, library=None,
                 scenario: str | None = None, feedback: Callable[..., None] | None = None) -> None:
        self.keys = Keys(robot)
        self.prefix = self.keys.prefix
        self.robot = robot
        self._session = session
        self._ask = ask
        self.library, self.scenario = library, scenario
        #: the daemon's feedback(kind, ref, text, data): a pull on acceptance is announced with it
        self.feedback = feedback or (lambda *a, **k: None)
        self.cache: FleetCache | None = None
        self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="fleet-library")
        #: pulls ask other robots on their own thread: two robots pulling from each other must not wait
        #: on one another's serving worker
        self._fetcher = ThreadPoolExecutor(max_workers=2, thread_name_prefix="fleet-pull")
        self._memo: dict[str, tuple[tuple, dict]] = {}  # path -> (library signature, answer)
        # `library/*/**` leaves the bare `library` key (the page's list/rename query) to its own queryable
        self._queryables = [
            session.declare_queryable(self.keys.library_docs, self._on_library, complete=True),
            session.declare_queryable(self.keys.status, self._on_status, complete=True)]

    # -- fleet offers ------------------------------------------------------------------------------
    def offer_fleet(self, on: bool) -> None:
        """Start (or stop) keeping the other robots' skills for this daemon's demonstrations."""
        if on and self.cache is None:
            self.cache = FleetCache(self._session, self.robot)
        elif not on and self.cache is not None:
            self.cache.close()
            self.cache = None

    def remote(self) -> dict[str, dict]:
        """The other robots' skills now known (empty when fleet offers are off)."""
        return self.cache.remote() if self.cache is not None else {}

    def status(self) -> dict:
        return {"offers": self.cache is not None, **(self.cache.summary() if self.cache is not None else {})}

    def fetch(self, robot: str, kind: str, name: str, timeout: float = QUERY_TIMEOUT) -> dict | None:
        """One document from another robot (blocking: call it off the main thread and off Zenoh's)."""
        return zenoh_ask(self._session, Keys(robot).library_doc(kind, name), timeout)

    # -- serving ---------------------------------------------------------------------------------
    def _reply_with(self, query: zenoh.Query, key: str, reply: dict) -> None:
        try:
            with query:
                query.reply(key, json.dumps(reply).encode(), encoding=_JSON)
        except Exception:
            log.exception("replying to a fleet query failed")

    def _library_answer(self, path: str) -> dict:
        from executive.session import fleet
        sig = fleet.signature(self.library)
        memo = self._memo.get(path)
        if memo is not None and memo[0] == sig:
            return memo[1]
        answer = fleet.answer(self.library, self.robot, self.scenario, path)
        self._memo[path] = (sig, answer)
        if len(self._memo) > 256:
            self._memo.pop(next(iter(self._memo)))
        return answer

    def _on_library(self, query: zenoh.Query) -> None:
        key = str(query.key_expr)
        path = key.removeprefix(f"{self.prefix}/library/")
        if any(c in path for c in "*$"):
            self._reply_with(query, self.keys.library_index,
                             {"ok": False, "error": f"{key!r}: ask one concrete key: {self.prefix}/library/index,"
                                                    f" .../library/task/<name> or .../library/subtask/<name>"})
            return
        if self.library is None:  # (a daemon that gave no library: answered on its main thread)
            self._pool.submit(self._via_main, query, {"path": f"library/{path}"})
            return
        self._pool.submit(self._serve_library, query, key, path)

    def _serve_library(self, query: zenoh.Query, key: str, path: str) -> None:
        try:
            reply = self._library_answer(path)
        except Exception as exc:
            log.exception("fleet query %r failed", path)
            reply = {"ok": False, "error": f"internal error while answering library/{path}: {exc}"}
        self._reply_with(query, key, reply)

    def _via_main(self, query: zenoh.Query, request: dict) -> None:
        try:
            reply = self._ask(request)
        except Exception as exc:
            log.exception("fleet query %r failed", request)
            reply = {"ok": False, "error": f"internal error while answering {request.get('path')}: {exc}"}
        key = str(query.key_expr)
        self._reply_with(query, key if "*" not in key else f"{self.prefix}/{request['path']}", reply)

    def _on_status(self, query: zenoh.Query) -> None:
        self._via_main(query, {"path": "status"})

    def close(self) -> None:
        self.offer_fleet(False)
        for q in self._queryables:
            try:
                q.undeclare()
            except Exception:
                pass
        self._queryables = []
        self._pool.shutdown(wait=True, cancel_futures=True)
        self._fetcher.shutdown(wait=False, cancel_futures=True)


def with_pull(queries: dict[str, Callable[[dict], Any]], fleet: Callable[[], "FleetQueryables | None"]) -> dict:
    """The daemon's data queries, its `library` query taught `{"action": "pull", "from": ROBOT, "name": NAME}`.

    Runs in Zenoh's callback thread: the document is fetched from ROBOT by this daemon (on the fleet
    worker thread, never the main thread, which keeps pacing the robot), then handed to the main thread
    as `document`, replacing whatever the client put there — provenance is what ROBOT itself served."""
    from executive.link.keys import check_robot
    ask_library = queries["library"]

    def library(request):
        if not isinstance(request, dict) or request.get("action") != "pull":
            return ask_library(request)
        robot, name, extra = request.get("from"), request.get("name"), set(request) - {"action", "from", "name"}
        if not isinstance(robot, str) or not isinstance(name, str) or not name.strip() or extra:
            return {"ok": False, "error": 'library pull: send {"action": "pull", "from": ROBOT, "name": NAME}'
                                          ' (a task or subtask of that robot, as its l3d/ROBOT/library/index lists)'
                                          + (f"; unknown fields: {', '.join(sorted(extra))}" if extra else "")}
        try:
            check_robot(robot)
        except ValueError as exc:
            return {"ok": False, "error": f"library pull: from: {exc}"}
        serving = fleet()
        if serving is None:
            return {"ok": False, "error": "the daemon is still starting; pull again in a moment"}
        if robot == serving.robot:
            return {"ok": False, "error": f"library pull: {robot!r} is this robot; pull from another robot"}
        found = serving._fetcher.submit(_fetch_any, serving, robot, name.strip()).result(timeout=2 * QUERY_TIMEOUT + 2)
        return ask_library({"action": "pull", "from": robot, "name": name.strip(), "document": found})

    return {**queries, "library": library}


def _fetch_any(serving: FleetQueryables, robot: str, name: str) -> dict:
    """ROBOT's subtask NAME, else its task NAME; an `ok: false` document saying why not otherwise."""
    errors = []
    for kind in ("subtask", "task"):
        doc = serving.fetch(robot, kind, name)
        if doc is None:
            return {"ok": False, "error": f"robot {robot!r} did not answer within {QUERY_TIMEOUT:g} s (it went away,"
                                          " or never connected); `executive robots` lists the live ones"}
        if doc.get("ok"):
            return doc
        errors.append(doc.get("error") or "?")
    return {"ok": False, "error": f"robot {robot!r} has no task or subtask {name!r}: " + "; ".join(errors)}
