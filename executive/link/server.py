"""The daemon's side of the link: queryables that answer at once, ordered feedback, state, liveliness.

The handler runs in Zenoh's callback thread, so it must only validate and enqueue; the tree does the
work and reports through `publish_feedback`. Whatever happens inside a callback, the query gets
exactly one verdict — a caller must never wait for its timeout because the daemon tripped.

A server whose commands are decided by another thread (the daemon's main thread, which owns the
world) passes `submit` instead of a handler: the callback validates the request, hands a `Pending`
to `submit` and returns, and the deciding thread answers the query itself. Waiting in the callback
for that thread instead costs a second thread wake-up and GIL hand-off per command (~0.1–0.2 ms of
a ~0.2 ms Zenoh round trip, measured with bench/link.py).
"""

from __future__ import annotations

import itertools
import json
import logging
import re
import struct
import threading
import time
from collections.abc import Callable, Mapping
from typing import Any

import zenoh

from executive.link.keys import COMMANDS, Keys, check_instructor
from executive.link.messages import (FEEDBACK_KINDS, MODES, Feedback, Request, RequestError, StatePublication,
                                     Verdict, parse_request)

log = logging.getLogger("executive.link")

Handler = Callable[[str, Request], Verdict]
#: takes a validated command to be decided elsewhere; must return at once (it runs in Zenoh's thread)
Submitter = Callable[["Pending"], None]
#: a data query's answerer: the request's JSON (None when the query has no payload) → a JSON-able answer
Answerer = Callable[[Any], Any]
_JSON = zenoh.Encoding.APPLICATION_JSON
#: seconds; a handler slower than this delays every other command and feedback (it holds the GIL)
SLOW_HANDLER = 0.010


class LinkError(RuntimeError):
    """The link could not be set up (e.g. the listen port is taken); the message says which."""


class Pending:
    """One valid command waiting for its verdict, answered exactly once from whichever thread decides it.

    The decider calls `claim()` before acting on it and `answer(verdict)` when done. A command nobody
    claimed within the server's `verdict_timeout` is refused by the server's watchdog ("did not
    answer"), and a later `claim()` then returns False, so the decider skips it: the caller was told
    it was not carried out, and it is not (nothing half-applied, no verdict contradicting what happened).
    """

    __slots__ = ("kind", "request", "received", "_server", "_query", "_key", "_lock", "_state", "deadline")

    def __init__(self, server: "LinkServer", kind: str, request: Request, query: zenoh.Query, key: str,
                 timeout: float) -> None:
        self.kind = kind
        self.request = request
        self.received = time.perf_counter()
        self.deadline = time.monotonic() + timeout
        self._server = server
        self._query = query
        self._key = key
        self._lock = threading.Lock()
        self._state = "waiting"  # -> "claimed" -> "answered", or "waiting" -> "answered" (timed out / closed)

    def claim(self) -> bool:
        """True once, for the one decider; False if the command was already answered (timed out, closed)."""
        with self._lock:
            if self._state != "waiting":
                return False
            self._state = "claimed"
            return True

    @property
    def answered(self) -> bool:
        return self._state == "answered"

    def answer(self, verdict: Verdict) -> bool:
        """Reply with `verdict` and finish the query; False (and nothing sent) if it was answered before."""
        with self._lock:
            if self._state == "answered":
                return False
            self._state = "answered"
        self._server._finish(self, verdict)
        return True


class LinkServer:
    """Serves one robot's Zenoh interface until `close()`; the liveliness token means "ready".

    Commands go either to `handler(kind, request) -> Verdict`, called in Zenoh's callback thread, or
    (with `submit`) to `submit(pending)`, which queues a `Pending` for another thread to answer."""

    def __init__(self, robot: str, config: zenoh.Config, handler: Handler | None = None, *,
                 queries: Mapping[str, Answerer] | None = None, submit: Submitter | None = None,
                 verdict_timeout: float = 20.0) -> None:
        if (handler is None) == (submit is None):
            raise TypeError("LinkServer needs exactly one of handler (answers in Zenoh's thread) and submit"
                            " (another thread answers each Pending)")
        self.keys = Keys(robot)
        for name in queries or {}:
            self.keys.query(name)  # an unknown query name fails here, naming the valid ones
        self._handler = handler
        self._submit = submit
        self.verdict_timeout = verdict_timeout
        self._pending: dict[int, Pending] = {}  # submitted, not yet answered (for the watchdog and close)
        self._pending_lock = threading.Lock()
        self._watchdog: threading.Thread | None = None
        self._wake = threading.Event()
        self._feedback_lock = threading.Lock()
        self._state_lock = threading.Lock()
        self._count_lock = threading.Lock()
        self._seq = itertools.count(1)
        self._closed = False
        #: counts per outcome, for the daemon's status and tests: accepted / refused / invalid / failed
        self.counts = {"accepted": 0, "refused": 0, "invalid": 0, "failed": 0}
        try:
            self._session = zenoh.open(config)
        except Exception as exc:
            reason = re.sub(r"\s+at /\S+?\.rs:\d+\.?", "", str(exc)).replace("[", "").replace("]", "")
            hint = " (is another daemon listening there?)" if "in use" in reason else ""
            raise LinkError(f"cannot open the Zenoh session: {reason}{hint}") from None
        try:
            self._feedback = self._session.declare_publisher(
                self.keys.feedback, encoding=_JSON, congestion_control=zenoh.CongestionControl.BLOCK,
                reliability=zenoh.Reliability.RELIABLE)
            self._state = self._session.declare_publisher(
                self.keys.state, encoding=_JSON, congestion_control=zenoh.CongestionControl.BLOCK,
                reliability=zenoh.Reliability.RELIABLE)
            self._camera = self._session.declare_publisher(
                self.keys.camera, encoding=zenoh.Encoding.IMAGE_PNG,
                congestion_control=zenoh.CongestionControl.DROP)  # a late frame is worth less than a fresh one
            # each command on its plain key and on every instructor's own key (PROTOCOL "Who may command")
            self._queryables = [
                self._session.declare_queryable(key, self._callback(kind), complete=True)
                for kind in COMMANDS for key in (self.keys.command(kind), self.keys.instructor_commands(kind))]
            self._queryables += [
                self._session.declare_queryable(self.keys.query(name), self._answer_callback(name, answer),
                                                complete=True)
                for name, answer in (queries or {}).items()]
            # one robot, one name: two daemons under one name would split the commands and interleave seq
            started = time.perf_counter()
            if self._another_daemon(config):
                raise LinkError(f"another daemon already serves robot {self.keys.robot!r} on this network (its"
                                f" liveliness token {self.keys.alive} exists); stop it, or give this one another"
                                " --robot name")
            log.debug("alive check took %.1f ms", (time.perf_counter() - started) * 1e3)
            # last, so that a client that sees the token can already be answered
            self._token = self._session.liveliness().declare_token(self.keys.alive)
        except BaseException:
            self._session.close()
            raise

    def _another_daemon(self, config: zenoh.Config, connect_limit: float = 3.0, settle: float = 0.3) -> bool:
        """Whether another daemon's alive token is visible. The check only sees daemons this session
        is connected to, and is answered from the declarations received so far (in ~0.1 ms). So a
        daemon given endpoints to connect to first waits (up to `connect_limit` s) for a connection,
        then looks again for `settle` s while the peer's declarations arrive: on a loaded machine the
        single early check missed the first daemon and a second one served the same name (measured:
        tests/security/test_ownership.py failed 1 in 2 runs at load 12)."""
        def visible(timeout: float) -> bool:
            return any(r.ok is not None for r in self._session.liveliness().get(self.keys.alive, timeout=timeout))
        try:
            endpoints = json.loads(config.get_json("connect/endpoints"))
        except Exception:
            endpoints = []
        if isinstance(endpoints, dict):  # per-mode lists in a JSON5 file
            endpoints = [e for eps in endpoints.values() for e in (eps or [])]
        if not endpoints:
            return visible(1.0)
        info = self._session.info
        deadline = time.monotonic() + connect_limit
        while not (info.peers_zid() or info.routers_zid()) and time.monotonic() < deadline:
            time.sleep(0.01)
        deadline = time.monotonic() + settle
        while True:
            if visible(1.0):
                return True
            if time.monotonic() >= deadline:
                return False
            time.sleep(0.02)

    def _callback(self, kind: str) -> Callable[[zenoh.Query], None]:
        if self._submit is not None:
            return self._submit_callback(kind)

        def on_query(query: zenoh.Query) -> None:
            try:
                with query:
                    key = str(query.key_expr)
                    verdict = self._verdict(kind, key, query)
                    query.reply(_concrete(key), verdict.to_bytes(), encoding=_JSON)
            except Exception:  # an exception escaping here would be lost inside Zenoh's thread
                log.exception("replying to a %s query failed", kind)
        return on_query

    def _submit_callback(self, kind: str) -> Callable[[zenoh.Query], None]:
        """Validate here, decide elsewhere: invalid requests are refused at once; a valid one becomes a
        Pending that the deciding thread answers (the query stays open until then)."""
        def on_query(query: zenoh.Query) -> None:
            try:
                key = str(query.key_expr)
                request = self._request(kind, key, query)
                if isinstance(request, Verdict):
                    self._reply(query, key, request)
                    return
                pending = Pending(self, kind, request, query, key, self.verdict_timeout)
                with self._pending_lock:
                    closed = self._closed
                    if not closed:
                        self._pending[id(pending)] = pending
                        if self._watchdog is None:
                            self._watchdog = threading.Thread(target=self._watch, name="link-verdict-watchdog",
                                                              daemon=True)
                            self._watchdog.start()
                if closed:
                    pending.answer(Verdict.reject("the daemon is shutting down"))
                    return
                try:
                    self._submit(pending)  # type: ignore[misc]
                except Exception as exc:
                    log.exception("submitting the %s failed", kind)
                    if pending.claim():
                        self._count("failed")
                        pending.answer(Verdict.reject(
                            f"internal error while handling the {kind}: {type(exc).__name__}: {exc}"))
            except Exception as exc:  # an exception escaping here would be lost inside Zenoh's thread
                log.exception("taking a %s query failed", kind)
                self._count("failed")
                try:
                    self._reply(query, str(query.key_expr), Verdict.reject(
                        f"internal error while taking the {kind}: {type(exc).__name__}: {exc}"))
                except Exception:
                    log.debug("replying after a failure failed", exc_info=True)
        return on_query

    def _reply(self, query: zenoh.Query, key: str, verdict: Verdict) -> None:
        try:
            query.reply(_concrete(key), verdict.to_bytes(), encoding=_JSON)
        finally:
            query.drop()  # the final reply: the caller's get ends now, not at its timeout

    def _finish(self, pending: Pending, verdict: Verdict) -> None:
        """Send a Pending's verdict (any thread) and forget it."""
        with self._pending_lock:
            self._pending.pop(id(pending), None)
        if not isinstance(verdict, Verdict):
            log.error("the %s was answered with %r, not a Verdict", pending.kind, verdict)
            self._count("failed")
            verdict = Verdict.reject(f"internal error while handling the {pending.kind}: no verdict")
        else:
            self._count("accepted" if verdict.ok else "refused")
        took = time.perf_counter() - pending.received
        if took > SLOW_HANDLER:
            log.debug("the %s waited %.1f ms for its verdict", pending.kind, took * 1e3)
        try:
            self._reply(pending._query, pending._key, verdict)
        except Exception:
            log.exception("replying to a %s query failed", pending.kind)

    def _watch(self) -> None:
        """Refuse commands nobody claimed within verdict_timeout (the decider is stuck), once a second."""
        while not self._closed:
            self._wake.wait(1.0)
            now = time.monotonic()
            with self._pending_lock:
                late = [p for p in self._pending.values() if p.deadline <= now]
            for p in late:
                if p.claim():  # not taken yet: it never will be, the caller is told so
                    self._count("failed")
                    p.answer(Verdict.reject(f"the daemon did not answer the {p.kind} within"
                                            f" {self.verdict_timeout:.0f} s; it was not carried out"))

    def pending(self) -> int:
        """Commands submitted and not answered yet."""
        with self._pending_lock:
            return len(self._pending)

    def _answer_callback(self, name: str, answer: Answerer) -> Callable[[zenoh.Query], None]:
        """Data queries answer with `{"ok": true, ...answer}` or `{"ok": false, "error": ...}`, exactly once."""
        def on_query(query: zenoh.Query) -> None:
            try:
                with query:
                    raw = query.payload.to_bytes() if query.payload is not None else b""
                    try:
                        request = json.loads(raw) if raw.strip() else None
                    except (ValueError, UnicodeDecodeError) as exc:
                        reply: Any = {"ok": False, "error": f"{name} query is not JSON ({exc}); send a JSON object"}
                    else:
                        try:
                            reply = answer(request)
                        except Exception as exc:
                            log.exception("the %s query failed on %r", name, request)
                            reply = {"ok": False, "error": f"internal error while answering {name}: {exc}"}
                    query.reply(query.key_expr, json.dumps(reply).encode(), encoding=_JSON)
            except Exception:
                log.exception("replying to a %s query failed", name)
        return on_query

    def _request(self, kind: str, key: str, query: zenoh.Query) -> Request | Verdict:
        """The query's request, validated and bound to the key's instructor, or the refusal saying why."""
        payload = query.payload.to_bytes() if query.payload is not None else b""
        try:
            return self._bind_instructor(kind, key, parse_request(kind, payload))
        except RequestError as exc:
            self._count("invalid")
            return Verdict.reject(str(exc))

    def _verdict(self, kind: str, key: str, query: zenoh.Query) -> Verdict:
        request = self._request(kind, key, query)
        if isinstance(request, Verdict):
            return request
        try:
            started = time.perf_counter()
            verdict = self._handler(kind, request)
            took = time.perf_counter() - started
            if took > SLOW_HANDLER:
                log.warning("the %s handler took %.1f ms in Zenoh's callback thread; it should only validate"
                            " and enqueue", kind, took * 1e3)
            if not isinstance(verdict, Verdict):
                raise TypeError(f"handler returned {type(verdict).__name__}, not a Verdict")
        except Exception as exc:
            log.exception("the %s handler failed on %r", kind, request)
            self._count("failed")
            return Verdict.reject(f"internal error while handling the {kind}: {type(exc).__name__}: {exc}")
        self._count("accepted" if verdict.ok else "refused")
        return verdict

    def _bind_instructor(self, kind: str, key: str, request: Request) -> Request:
        """On `l3d/<robot>/<kind>/<who>` the request is `who`'s: a body naming someone else is refused,
        a body naming no one is filled in. Only concrete keys command: a wildcard query is refused, so
        that an access-control grant of `l3d/*/*/<who>` cannot be widened by asking for `.../**`."""
        if any(c in key for c in "*$"):
            raise RequestError(f"commands go to one concrete key, not the key expression {key!r}; send the"
                               f" {kind} to {self.keys.command(kind)}/<instructor> (or {self.keys.command(kind)})")
        found, who = self.keys.split_command(key)
        if found != kind:
            raise RequestError(f"{key!r} is not a {kind} key of robot {self.keys.robot!r}")
        if who is None:
            return request
        try:
            check_instructor(who)
        except ValueError as exc:
            raise RequestError(f"{key!r}: {exc}") from None
        if "instructor" not in type(request).model_fields:
            return request
        named = getattr(request, "instructor", None)
        if named is None:
            return request.model_copy(update={"instructor": who})
        if named != who:
            raise RequestError(f"this {kind} was sent on {key!r}, the key of instructor {who!r}, but names instructor"
                               f" {named!r}; an instructor commands only as themself (send it as {who!r}, or on"
                               f" {self.keys.command(kind)}/{named} with {named!r}'s credentials)")
        return request

    def stats(self) -> dict[str, int]:
        """How many commands were accepted, refused by the handler, invalid, or failed in the handler."""
        with self._count_lock:
            return dict(self.counts)

    def _count(self, outcome: str) -> None:
        with self._count_lock:
            self.counts[outcome] += 1

    def publish_feedback(self, kind: str, ref: str | None = None, text: str = "",
                         data: Mapping[str, Any] | None = None) -> dict[str, Any]:
        """Publish one cue (returned as the dict sent); seq order equals publication order, from any thread.

        The message is checked against `Feedback` by hand and encoded with json.dumps: building and
        dumping the pydantic model cost ~3x more, and an ack is published on every command's critical
        path. Anything the fast path cannot encode exactly (NaN, a set, ...) goes through the model."""
        if kind not in _FEEDBACK_KINDS or not (ref is None or type(ref) is str) or type(text) is not str:
            Feedback(seq=1, kind=kind, ref=ref, text=text)  # raises the model's own error, naming the field
        body = dict(data or {})
        with self._feedback_lock:  # held across put so that no later seq can overtake an earlier one
            self._check_open()
            msg = {"seq": next(self._seq), "kind": kind, "ref": ref, "text": text, "data": body}
            self._feedback.put(_encode(msg, Feedback))
        return msg

    def publish_state(self, state: Mapping[str, Any], mode: str, running: str | None = None) -> dict[str, Any]:
        """Publish the world's state and mode (returned as the dict sent); checked as `StatePublication`."""
        msg = {"state": dict(state), "mode": mode, "running": running}
        if mode not in _MODES or not (running is None or type(running) is str) or not all(
                type(k) is str and type(v) in (str, bool, int) for k, v in msg["state"].items()):
            msg = StatePublication(**msg).model_dump(mode="json")  # validates (and coerces) as the model does
        with self._state_lock:
            self._check_open()
            self._state.put(_encode(msg, StatePublication))
        return msg

    def camera_watched(self) -> bool:
        """Whether anyone subscribes to the camera now (Zenoh's matching status of its publisher)."""
        try:
            return bool(self._camera.matching_status.matching)
        except Exception:  # a closed publisher: nobody can watch
            return False

    def on_camera_watched(self, listener: Callable[[bool], None]) -> None:
        """Call `listener(watched)` (in a Zenoh thread) whenever the first viewer arrives or the last leaves."""
        def changed(status) -> None:
            try:
                listener(bool(status.matching))
            except Exception:  # a listener's bug must not kill Zenoh's thread
                log.warning("a camera-watch listener failed", exc_info=True)
        self._camera_watch = self._camera.declare_matching_listener(changed)

    def publish_camera(self, image: bytes, encoding: str = "image/png", taken: float | None = None) -> None:
        """One camera frame (PNG or JPEG bytes); dropped rather than queued when the network is slow.
        The attachment is when it was taken (Unix seconds, big-endian float64), so viewers know its age."""
        stamp = struct.pack(">d", time.time() if taken is None else taken)
        with self._state_lock:
            self._check_open()
            self._camera.put(image, encoding=zenoh.Encoding(encoding), attachment=stamp)

    def _check_open(self) -> None:
        if self._closed:
            raise LinkError("the link server is closed")

    @property
    def closed(self) -> bool:
        return self._closed

    def close(self) -> None:
        """Withdraw the token first (clients learn at once), then everything else; idempotent."""
        with self._feedback_lock, self._state_lock, self._pending_lock:
            if self._closed:
                return
            self._closed = True
            waiting = list(self._pending.values())
        self._wake.set()
        for pending in waiting:  # callers still waiting get an answer; a claimed one is its decider's to answer
            if pending.claim():
                pending.answer(Verdict.reject("the daemon is shutting down"))
        watch = getattr(self, "_camera_watch", None)
        for entity in (self._token, *self._queryables, *([watch] if watch else []), self._feedback, self._state,
                       self._camera):
            try:
                entity.undeclare()
            except Exception:
                log.debug("undeclare failed", exc_info=True)
        self._session.close()

    def __enter__(self) -> "LinkServer":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


_FEEDBACK_KINDS = frozenset(FEEDBACK_KINDS)
_MODES = frozenset(MODES)


def _encode(msg: dict[str, Any], model: type) -> bytes:
    try:
        return json.dumps(msg, allow_nan=False, separators=(",", ":")).encode()
    except (TypeError, ValueError):  # what plain JSON cannot say exactly: as pydantic would write it
        return model.model_construct(**msg).model_dump_json().encode()


def _concrete(key: str) -> str:
    """A concrete key that intersects `key`, to reply on (a reply to a wildcard query needs one)."""
    if "*" not in key and "$" not in key:
        return key
    chunks = [c.replace("$*", "") for c in key.split("/")]
    return "/".join("_" if c in ("", "*", "**") else c for c in chunks)
