"""The teaching page's server: HTTP for the page's files, one WebSocket per open page, and one Zenoh
client (`LinkClient`) of the daemon shared by every page.

Why a server between the browser and Zenoh: browsers speak neither Zenoh nor its transports, and one
Zenoh session for any number of pages keeps the robot's network small. The server adds nothing to
the protocol: every button the page has becomes exactly one public query (`instruction`, `correction`,
`interrupt`, `demonstration`, `execute`, or the data queries `vocabulary`, `choices`, `view`,
`library`), and every feedback, state and camera publication is passed on to every page, in order
(a state equal to the one before it is not repeated).

WebSocket messages (JSON text unless said otherwise):
  server → page: `{"type": "hello", "robot", "alive", "vocabulary", "state", "status", "activity", "max_text",
                 "server", "history": [feedback...]}`, `{"type": "feedback", "msg"}`, `{"type": "state", "msg"}`,
                 `{"type": "alive", "alive", "vocabulary", "status", "state", "activity"}`,
                 `{"type": "reply", "rid", "reply"}` (a verdict or a query's answer),
                 binary: a camera frame = 8 bytes (big-endian float64, when it was taken, Unix s) + PNG.
  page → server: `{"op": "send", "kind": COMMAND, "body": {...}, "rid": N}`,
                 `{"op": "ask", "name": QUERY, "body": {...}, "rid": N}`.
Zenoh's callbacks only hand messages to the event loop (`call_soon_threadsafe`); each page has its own
outgoing queue, and a page that is slow to read gets the newest camera frame, never a backlog of them.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import logging
import secrets
import struct
import sys
from collections import deque
from importlib import resources
from pathlib import Path
from typing import Any

from starlette.applications import Starlette
from starlette.requests import Request
from starlette.responses import FileResponse, JSONResponse, Response
from starlette.routing import Mount, Route, WebSocketRoute
from starlette.staticfiles import StaticFiles
from starlette.websockets import WebSocket, WebSocketDisconnect

from executive.link import COMMANDS, QUERIES, LinkClient, NoReply
from executive.link.fleet import ask_json
from executive.link.messages import MAX_TEXT

log = logging.getLogger("executive.gui")

HISTORY = 400  # feedback messages a page that opens late still sees (the shared log)
#: the verdict a page gets at once while no daemon is seen (a query would wait its 10 s time-out in vain)
NOT_REACHABLE = ("the robot is not reachable: its daemon (`executive run`) is not running or not connected;"
                 " nothing was sent. The header says 'robot … connected' again when it is back")
STATIC = Path(str(resources.files("executive.gui") / "static"))


class _Page:
    """One open page: its socket, its ordered outgoing queue, and the newest camera frame not yet sent."""

    def __init__(self, ws: WebSocket) -> None:
        self.ws = ws
        self.out: asyncio.Queue[str] = asyncio.Queue()
        self.frame: bytes | None = None
        self.wake = asyncio.Event()

    async def pump(self) -> None:
        while True:
            await self.wake.wait()
            self.wake.clear()
            while not self.out.empty():
                await self.ws.send_text(self.out.get_nowait())
            if self.frame is not None:
                frame, self.frame = self.frame, None
                await self.ws.send_bytes(frame)

    def text(self, msg: dict | str) -> None:
        self.out.put_nowait(msg if isinstance(msg, str) else json.dumps(msg))
        self.wake.set()

    def image(self, frame: bytes) -> None:
        self.frame = frame
        self.wake.set()


class Bridge:
    """The one Zenoh client, and the fan-out of its publications to every open page."""

    def __init__(self, robot: str, config) -> None:
        self.robot = robot
        self.config = config
        self.client: LinkClient | None = None
        self.loop: asyncio.AbstractEventLoop | None = None
        self.pages: set[_Page] = set()
        self.history: deque[dict] = deque(maxlen=HISTORY)
        self.state: dict | None = None
        self.frame: bytes | None = None
        self.alive = False
        self.instance = secrets.token_hex(6)  # tells a page whether a new hello comes from the server it knew
        self.vocabulary: dict | None = None
        #: the daemon's `status` reply (mode, running, task) asked when it (re)appears: the daemon publishes
        #: its state only when something changes, so a page server that starts (or a daemon that restarts)
        #: later would otherwise show no mode at all, or the vanished daemon's, until the next command
        self.status: dict | None = None
        #: what the robot does under a pause (teach, autonomous, idle): the last unpaused mode seen, or the
        #: `view` answer's `activity`; a page opened while paused needs it (Send corrects a paused run)
        self.activity: str | None = None
        self._watch: asyncio.Task | None = None

    # -- life -----------------------------------------------------------------------------------------
    async def start(self) -> None:
        # Zenoh's callback threads need the GIL to hand a publication to the event loop; with Python's
        # default 5 ms switch interval each hop can wait that long (the daemon does the same, measured)
        sys.setswitchinterval(0.0002)
        self.loop = asyncio.get_running_loop()
        self.client = await asyncio.to_thread(LinkClient, self.robot, self.config, subscribe=False)
        self.client.listen("feedback", lambda m, *_: self.loop.call_soon_threadsafe(self._on_feedback, m))
        self.client.listen("state", lambda m, *_: self.loop.call_soon_threadsafe(self._on_state, m))
        self.client.listen("camera", lambda data, _enc, att: self.loop.call_soon_threadsafe(
            self._on_frame, (att if att and len(att) == 8 else struct.pack(">d", 0.0)) + data), raw=True)
        self._watch = asyncio.create_task(self._watch_daemon())

    async def stop(self) -> None:
        if self._watch is not None:
            self._watch.cancel()
        if self.client is not None:
            await asyncio.to_thread(self.client.close)

    async def _watch_daemon(self) -> None:
        """Follow the daemon's liveliness; when it (re)appears, fetch the vocabulary and a fresh frame."""
        while True:
            alive = self.client.daemon_alive
            if alive != self.alive:
                self.alive = alive
                self.state = self.status = self.activity = None  # the daemon's that went away (or none)
                if alive:
                    await self._refresh()
                self._all({"type": "alive", "alive": alive, "vocabulary": self.vocabulary, "status": self.status,
                           "state": self.state, "activity": self.activity})
            await asyncio.sleep(0.2)

    def reachable(self) -> bool:
        """The daemon is seen now (its liveliness token; `alive` follows it within 0.2 s)."""
        return self.alive or self.client is not None and self.client.daemon_alive

    async def _refresh(self) -> None:
        try:
            vocab = await self.ask("vocabulary", {})
            if vocab.get("ok"):
                self.vocabulary = vocab
            view = await self.ask("view", {})  # the daemon publishes a frame at once
            # and says where things are now (the daemon publishes its state only when something changes): a
            # state published meanwhile is newer than this answer and is kept
            if self.state is None and view.get("ok") and isinstance(view.get("state"), dict):
                self.state = view["state"]
                if view.get("activity") in ("teach", "autonomous", "idle"):
                    self.activity = view["activity"]
        except NoReply:
            log.warning("the daemon did not answer the vocabulary query")
        status = await asyncio.to_thread(ask_json, self.client._session, self.client.keys.status)
        self.status = status if status and status.get("ok") else None

    # -- Zenoh → pages (event loop thread) ------------------------------------------------------------
    def _on_feedback(self, msg: dict) -> None:
        self.history.append(msg)
        self._all({"type": "feedback", "msg": msg})
        if msg.get("kind") == "success" and isinstance(msg.get("data"), dict) and (
                "renamed" in msg["data"] or "pulled" in msg["data"] or msg["data"].get("record")
                and "goal_reached" in msg["data"]):
            asyncio.ensure_future(self._refresh_vocabulary())  # tasks and subtasks the builder offers changed
        if msg.get("kind") == "learned":
            asyncio.ensure_future(self._refresh_vocabulary())

    async def _refresh_vocabulary(self) -> None:
        try:
            vocab = await self.ask("vocabulary", {})
        except NoReply:
            return
        if vocab.get("ok"):
            self.vocabulary = vocab
            self._all({"type": "vocabulary", "vocabulary": vocab})

    def _on_state(self, msg: dict) -> None:
        if msg == self.state:  # the daemon repeats an unchanged state (about every other one while moving)
            return             # nothing for a page to draw: not passing it on spares every page the work
        self.state = msg
        if msg.get("mode") in ("teach", "autonomous", "idle"):
            self.activity = msg["mode"]
        self._all({"type": "state", "msg": msg})

    def _on_frame(self, frame: bytes) -> None:
        self.frame = frame
        for page in self.pages:
            page.image(frame)

    def _all(self, msg: dict) -> None:
        text = json.dumps(msg)  # encoded once for every page
        for page in self.pages:
            page.text(text)

    # -- pages → Zenoh ----------------------------------------------------------------------------------
    async def send(self, kind: str, body: dict) -> dict:
        if kind not in COMMANDS:
            return {"ok": False, "id": None, "error": f"unknown command {kind!r}; valid: {', '.join(COMMANDS)}"}
        if not self.reachable():
            return {"ok": False, "id": None, "error": NOT_REACHABLE}
        who = body.get("instructor") if isinstance(body, dict) else None
        if isinstance(who, str):  # on the instructor's own key (PROTOCOL "Who may command")
            try:
                self.client.keys.command_for(kind, who)
            except ValueError as exc:
                return {"ok": False, "id": None, "error": f"Instructor: {exc}"}
            return await self.client.send_async(kind, body, 10.0, instructor=who)
        return await self.client.send_async(kind, body, 10.0)

    async def ask(self, name: str, body: dict) -> dict:
        if name not in QUERIES:
            return {"ok": False, "error": f"unknown query {name!r}; valid: {', '.join(QUERIES)}"}
        if not self.reachable():
            return {"ok": False, "error": NOT_REACHABLE}
        return await self.client.ask_async(name, body, 10.0)

    async def serve_page(self, ws: WebSocket) -> None:
        await ws.accept()
        page = _Page(ws)
        self.pages.add(page)
        page.text({"type": "hello", "robot": self.robot, "alive": self.alive, "vocabulary": self.vocabulary,
                   "state": self.state, "status": self.status, "activity": self.activity, "max_text": MAX_TEXT,
                   "server": self.instance,
                   "history": list(self.history)})
        if self.frame is not None:
            page.image(self.frame)
        pump = asyncio.create_task(page.pump())
        try:
            while True:
                raw = await ws.receive_text()
                asyncio.create_task(self._request(page, raw))
        except WebSocketDisconnect:
            pass
        finally:
            self.pages.discard(page)
            pump.cancel()

    async def _request(self, page: _Page, raw: str) -> None:
        rid: Any = None
        try:
            msg = json.loads(raw)
            rid = msg.get("rid")
            body = msg.get("body") or {}
            if msg.get("op") == "ping":  # the page↔server round trip alone (bench/gui.py)
                reply = {"ok": True}
            elif msg.get("op") == "send":
                reply = await self.send(msg.get("kind", ""), body)
            elif msg.get("op") == "ask":
                reply = await self.ask(msg.get("name", ""), body)
            else:
                reply = {"ok": False, "error": f"unknown op {msg.get('op')!r}; valid: send, ask"}
        except NoReply as exc:
            reply = {"ok": False, "id": None, "error": f"the robot did not answer: {exc}"}
        except Exception as exc:  # a malformed message from one page must not end the others' service
            reply = {"ok": False, "id": None, "error": f"bad request from the page: {exc}"}
        page.text({"type": "reply", "rid": rid, "reply": reply})


def create_app(robot: str, config) -> Starlette:
    bridge = Bridge(robot, config)

    async def index(_request: Request) -> Response:
        return FileResponse(STATIC / "index.html", media_type="text/html")

    async def fleet(_request: Request) -> Response:  # the fleet panel (static/fleet.js): other robots' skills
        from executive.link.fleet import fleet_skills
        return JSONResponse(await asyncio.to_thread(fleet_skills, bridge.client))

    async def fleet_pull(request: Request) -> Response:  # its Pull buttons: this robot's daemon fetches and stores
        try:
            body = await request.json()
        except ValueError:
            body = None
        if not isinstance(body, dict) or set(body) != {"from", "name"}:
            return JSONResponse({"ok": False, "error": 'send {"from": ROBOT, "name": NAME}'}, status_code=400)
        try:
            return JSONResponse(await bridge.ask("library", {"action": "pull", **body}))
        except NoReply as exc:
            return JSONResponse({"ok": False, "error": f"the robot did not answer: {exc}"})

    async def health(_request: Request) -> Response:
        return JSONResponse({"robot": robot, "alive": bridge.alive, "pages": len(bridge.pages),
                             "frame": bridge.frame is not None})

    @contextlib.asynccontextmanager
    async def lifespan(_app):
        await bridge.start()
        try:
            yield
        finally:
            await bridge.stop()

    app = Starlette(routes=[Route("/", index), Route("/health", health), Route("/fleet", fleet),
                            Route("/fleet/pull", fleet_pull, methods=["POST"]),
                            WebSocketRoute("/ws", bridge.serve_page),
                            Mount("/static", StaticFiles(directory=STATIC), name="static")],
                    lifespan=lifespan)
    app.state.bridge = bridge
    return app


def serve(robot: str, config, host: str = "127.0.0.1", port: int = 8080, *, quiet: bool = False) -> None:
    """Serve the page until SIGINT/SIGTERM (uvicorn's own handling)."""
    import uvicorn

    app = create_app(robot, config)
    uvicorn.Server(uvicorn.Config(app, host=host, port=port, log_level="warning" if quiet else "info",
                                  access_log=False, ws_per_message_deflate=False)).run()
