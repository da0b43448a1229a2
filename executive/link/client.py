"""The client side of the link, used by the CLI's teaching commands, the tests and the benches.

Everything that waits, waits on an event Zenoh delivers (a liveliness change, a reply, a sample),
never on a sleep: the liveliness subscriber tells us the daemon is up or gone, and publications
are queued as they arrive so a caller can wait for "the success for my command" without racing.
"""

from __future__ import annotations

import asyncio
import json
import logging
import queue
import threading
import time
from collections.abc import Callable, Iterator, Mapping
from typing import Any

import zenoh

from executive.link.config import make_config
from executive.link.keys import DEFAULT_ROBOT, Keys, check_instructor

log = logging.getLogger("executive.link")
_JSON = zenoh.Encoding.APPLICATION_JSON

Message = dict[str, Any]
Predicate = Callable[[Message], bool]


class NoReply(TimeoutError):
    """No daemon answered a command in time (none running, another robot name, another endpoint)."""


class Subscription:
    """Publications of one key, decoded and queued in arrival order (thread-safe)."""

    def __init__(self, session: zenoh.Session, key: str) -> None:
        self.key = key
        self._queue: queue.Queue[Message] = queue.Queue()
        # Run in Zenoh's receiving thread itself (decode + enqueue never blocks), not in a Python thread
        # of its own that has to be woken per sample: a command's `ack` is sent just before its verdict,
        # and the woken thread often queued it only after the verdict had arrived, so a caller waiting
        # for "verdict, then ack" waited for a second wake-up (measured: ack 0.41 -> 0.16 ms after it was
        # sent, instruction -> ack 1.15 -> 1.03 ms, in bench/link.py's pattern).
        self._sub = session.declare_subscriber(key, zenoh.handlers.Callback(self._on_sample, indirect=False))

    def _on_sample(self, sample: zenoh.Sample) -> None:
        try:
            self._queue.put(json.loads(sample.payload.to_bytes()))
        except Exception:  # a foreign publisher's garbage must not kill Zenoh's thread
            log.warning("undecodable sample on %s", self.key, exc_info=True)

    def get(self, timeout: float | None = None) -> Message:
        """The next message; TimeoutError if none arrives within `timeout` seconds."""
        try:
            return self._queue.get(timeout=timeout)
        except queue.Empty:
            raise TimeoutError(f"no message on {self.key} within {timeout} s") from None

    def drain(self) -> list[Message]:
        """Every message already received, without waiting."""
        out = []
        while True:
            try:
                out.append(self._queue.get_nowait())
            except queue.Empty:
                return out

    def collect(self, predicate: Predicate, timeout: float) -> list[Message]:
        """Messages in order up to and including the first that satisfies `predicate`."""
        deadline = time.monotonic() + timeout
        seen: list[Message] = []
        while True:
            remaining = deadline - time.monotonic()
            try:
                msg = self._queue.get(timeout=max(remaining, 0.0))
            except queue.Empty:
                tail = ", ".join(json.dumps(m) for m in seen[-3:]) or "nothing"
                raise TimeoutError(f"no matching message on {self.key} within {timeout} s"
                                   f" ({len(seen)} others; last: {tail})") from None
            seen.append(msg)
            if predicate(msg):
                return seen

    def wait(self, predicate: Predicate, timeout: float) -> Message:
        """The first message that satisfies `predicate`; the ones before it are consumed."""
        return self.collect(predicate, timeout)[-1]

    def __iter__(self) -> Iterator[Message]:
        while True:
            yield self._queue.get()

    def close(self) -> None:
        self._sub.undeclare()


class LinkClient:
    """A session to one robot's daemon: commands, feedback and state, and the daemon's liveliness."""

    def __init__(self, robot: str = DEFAULT_ROBOT, config: zenoh.Config | None = None, *,
                 subscribe: bool = True, instructor: str | None = None) -> None:
        self.keys = Keys(robot)
        #: who this client commands as: with a name, every command goes to the instructor's own key
        #: `l3d/<robot>/<kind>/<instructor>` (the one an access-control policy grants them)
        self.instructor = check_instructor(instructor) if instructor is not None else None
        self._session = zenoh.open(config if config is not None else make_config("client"))
        self._alive = False
        self._alive_changed = threading.Condition()
        self._presence_listeners: list[Callable[[bool], None]] = []
        self._closed = False
        self._feedback: Subscription | None = None
        self._states: Subscription | None = None
        self._listeners: list[Any] = []
        try:
            self._liveliness = self._session.liveliness().declare_subscriber(
                self.keys.alive, self._on_liveliness, history=True)
            if subscribe:
                self.feedback()
                self.states()
        except BaseException:
            self._session.close()
            raise

    def _on_liveliness(self, sample: zenoh.Sample) -> None:
        with self._alive_changed:
            was, self._alive = self._alive, sample.kind == zenoh.SampleKind.PUT
            self._alive_changed.notify_all()
            listeners = list(self._presence_listeners) if was != self._alive else []
        for listener in listeners:  # outside the lock: a listener may read daemon_alive
            try:
                listener(self._alive)
            except Exception:  # a client's bug must not kill Zenoh's thread
                log.warning("a presence listener failed", exc_info=True)

    def on_presence(self, listener: Callable[[bool], None]) -> None:
        """Call `listener(alive)` (in Zenoh's thread) whenever the daemon appears or goes away, so a
        prompt can say "the daemon went away" at once instead of after a command's time-out."""
        with self._alive_changed:
            self._presence_listeners.append(listener)

    # ---- the daemon's presence -------------------------------------------------------------------
    @property
    def daemon_alive(self) -> bool:
        with self._alive_changed:
            return self._alive

    def wait_for_daemon(self, timeout: float = 10.0) -> bool:
        """True once the daemon's liveliness token is seen (it then answers commands); False on timeout."""
        with self._alive_changed:
            return self._alive_changed.wait_for(lambda: self._alive, timeout)

    def wait_for_daemon_gone(self, timeout: float = 10.0) -> bool:
        """True once the token has disappeared (clean exit or a killed process); False on timeout."""
        with self._alive_changed:
            return self._alive_changed.wait_for(lambda: not self._alive, timeout)

    # ---- commands ----------------------------------------------------------------------------------
    def send(self, kind: str, payload: Mapping[str, Any] | bytes | str, timeout: float = 5.0, *,
             instructor: str | None = None) -> Message:
        """The daemon's verdict `{"ok", "id", "error"}` for one command; NoReply if nobody answers.

        Sent on the instructor's own key when `instructor` (or the client's `instructor`) is set,
        else on the plain key `l3d/<robot>/<kind>`."""
        return self._query(self._command_key(kind, instructor), payload, timeout)

    def ask(self, name: str, payload: Mapping[str, Any] | None = None, timeout: float = 5.0) -> Message:
        """The daemon's answer to a data query (`vocabulary`, `choices`, `view`, `library`; docs/protocol.md)."""
        return self._query(self.keys.query(name), payload or {}, timeout)

    async def send_async(self, kind: str, payload: Mapping[str, Any] | bytes | str, timeout: float = 5.0, *,
                         instructor: str | None = None) -> Message:
        """`send` for an asyncio caller: the query leaves from the caller's own thread at once and the
        event loop is woken by the reply, so no worker thread has to be woken first (the page server's
        path: a thread-pool wake-up costs 0.1-0.5 ms on a small machine, and a Zenoh callback that is
        not run directly starts a thread per query). Same key, body, verdict and NoReply as `send`."""
        return await self._query_async(self._command_key(kind, instructor), payload, timeout)

    async def ask_async(self, name: str, payload: Mapping[str, Any] | None = None,
                        timeout: float = 5.0) -> Message:
        """`ask` for an asyncio caller (see `send_async`)."""
        return await self._query_async(self.keys.query(name), payload or {}, timeout)

    def _command_key(self, kind: str, instructor: str | None) -> str:
        who = instructor if instructor is not None else self.instructor
        return self.keys.command_for(kind, who) if who is not None else self.keys.command(kind)

    def _get(self, key: str, payload: Mapping[str, Any] | bytes | str, timeout: float, handler: Any = None):
        if isinstance(payload, Mapping):
            body = json.dumps(dict(payload)).encode()
        elif isinstance(payload, str):
            body = payload.encode()
        else:
            body = bytes(payload)
        return self._session.get(key, handler, payload=body, encoding=_JSON, timeout=timeout,
                                 congestion_control=zenoh.CongestionControl.BLOCK)

    def _query(self, key: str, payload: Mapping[str, Any] | bytes | str, timeout: float) -> Message:
        for reply in self._get(key, payload, timeout):
            return self._decode(key, reply)
        raise self._no_reply(key, timeout)

    def _query_async(self, key: str, payload: Mapping[str, Any] | bytes | str, timeout: float) -> asyncio.Future:
        """The first reply's decoded verdict (or its NoReply) as a future of the running loop."""
        loop = asyncio.get_running_loop()
        future = loop.create_future()
        answered = False

        def settle(outcome: Message | Exception) -> None:  # in the loop
            if future.done():  # the caller gave up (cancelled) meanwhile
                return
            if isinstance(outcome, Exception):
                future.set_exception(outcome)
            else:
                future.set_result(outcome)

        def on_reply(reply: zenoh.Reply) -> None:  # in Zenoh's thread; only the first reply counts
            nonlocal answered
            if answered:
                return
            answered = True
            try:
                outcome: Message | Exception = self._decode(key, reply)
            except NoReply as exc:
                outcome = exc
            loop.call_soon_threadsafe(settle, outcome)

        def on_done() -> None:  # the query is over (every reply delivered, or the time-out)
            if not answered:
                loop.call_soon_threadsafe(settle, self._no_reply(key, timeout))

        # indirect=False: run in Zenoh's own thread (the default starts a Python thread per query)
        self._get(key, payload, timeout, zenoh.handlers.Callback(on_reply, on_done, indirect=False))
        return future

    @staticmethod
    def _decode(key: str, reply: zenoh.Reply) -> Message:
        if reply.ok is not None:
            try:
                return json.loads(reply.ok.payload.to_bytes())
            except ValueError:
                raise NoReply(f"the reply on {key} is not JSON: {reply.ok.payload.to_bytes()[:80]!r}") from None
        raise NoReply(f"{key} answered with an error: {reply.err.payload.to_string()}")

    def _no_reply(self, key: str, timeout: float) -> NoReply:
        state = "alive" if self.daemon_alive else "not seen"
        return NoReply(f"no reply on {key} within {timeout} s; the daemon for robot {self.keys.robot!r}"
                       f" is {state} (is `executive run` running and reachable?)")

    def instruction(self, text: str, instructor: str | None = None, timeout: float = 5.0) -> Message:
        return self.send("instruction", {"text": text, "instructor": instructor or self.instructor}, timeout)

    def correction(self, text: str, instructor: str | None = None, timeout: float = 5.0) -> Message:
        return self.send("correction", {"text": text, "instructor": instructor or self.instructor}, timeout)

    def interrupt(self, action: str, instructor: str | None = None, timeout: float = 5.0) -> Message:
        return self.send("interrupt", _present(action=action, instructor=instructor or self.instructor), timeout)

    def demonstration(self, action: str, task: str | None = None, instructor: str | None = None, *,
                      name: str | None = None, args: list[str] | None = None, keywords: list[str] | None = None,
                      timeout: float = 5.0) -> Message:
        return self.send("demonstration", _present(action=action, task=task, instructor=instructor or self.instructor,
                                                   name=name, args=args, keywords=keywords), timeout)

    def execute(self, task: str, initial: Mapping[str, str] | None = None, *, instructor: str | None = None,
                max_steps: int | None = None, timeout: float = 5.0) -> Message:
        body = {"task": task, "initial": dict(initial) if initial is not None else None}
        return self.send("execute", {**body, **_present(instructor=instructor or self.instructor,
                                                        max_steps=max_steps)}, timeout)

    # ---- publications ----------------------------------------------------------------------------
    def feedback(self) -> Subscription:
        """The feedback subscription (declared once; declare it before sending what you wait for)."""
        if self._feedback is None:
            self._feedback = Subscription(self._session, self.keys.feedback)
        return self._feedback

    def states(self) -> Subscription:
        if self._states is None:
            self._states = Subscription(self._session, self.keys.state)
        return self._states

    def listen(self, publication: str, callback: Callable[[Any, str, bytes | None], None], *,
               raw: bool = False) -> None:
        """Call `callback(message, encoding, attachment)` from Zenoh's thread for every sample of a
        publication (`feedback`, `state` decoded from JSON; `camera` with raw=True as bytes, its attachment
        the render time as a big-endian float64 of Unix seconds). Keep it tiny: enqueue, return.
        Undeclared by `close()`."""
        key = {"feedback": self.keys.feedback, "state": self.keys.state, "camera": self.keys.camera}.get(publication)
        if key is None:
            raise ValueError(f"unknown publication {publication!r}; valid: feedback, state, camera")

        def on_sample(sample: zenoh.Sample) -> None:
            try:
                data = sample.payload.to_bytes()
                att = sample.attachment.to_bytes() if sample.attachment is not None else None
                callback(data if raw else json.loads(data), str(sample.encoding), att)
            except Exception:
                log.warning("listener on %s failed", key, exc_info=True)
        self._listeners.append(self._session.declare_subscriber(key, on_sample))

    def wait_feedback(self, predicate: Predicate, timeout: float = 10.0) -> Message:
        return self.feedback().wait(predicate, timeout)

    def wait_state(self, predicate: Predicate, timeout: float = 10.0) -> Message:
        return self.states().wait(predicate, timeout)

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        for sub in (self._feedback, self._states, self._liveliness, *self._listeners):
            if sub is not None:
                try:
                    sub.close() if isinstance(sub, Subscription) else sub.undeclare()
                except Exception:
                    log.debug("undeclare failed", exc_info=True)
        self._session.close()

    def __enter__(self) -> "LinkClient":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _present(**fields: Any) -> dict[str, Any]:
    return {k: v for k, v in fields.items() if v is not None}
