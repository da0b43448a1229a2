"""The daemon's head camera: when a frame is due, and the viewer's pan.

Frames render in a child process (`hw.camera.CameraProcess`); the main thread only posts the poses
(~1 ms) and decides when: while something moves at least every CAMERA_PERIOD, after the world
changed its looks (a step ended, an undo, a fresh world) soon, and otherwise every
CAMERA_IDLE_PERIOD so that a page that just opened gets one.

Only while someone watches (a subscriber to l3d/<robot>/camera, told by Zenoh's matching status):
a frame takes the renderer 25-90 ms of a core, and on a 2-core machine rendering frames nobody
sees after every step slowed the commands' verdicts (measured with bench/link.py). A viewer who
arrives gets a frame at the next loop turn (at most ~50 ms later).
"""

from __future__ import annotations

import time
from collections.abc import Callable

from executive.hw.camera import CameraProcess, HeadCamera
from executive.hw.world import World
from executive.scenario import Scenario

CAMERA_PERIOD = 0.3  # s between camera frames while something moves (PROTOCOL: at least 2 per second)
#: s at least between two frames: steps that end faster than this (speed 0) share one frame, so that
#: rendering (~25-90 ms) never dominates a fast script; the frame after the last step always comes
CAMERA_MIN_GAP = 0.1
CAMERA_IDLE_PERIOD = 5.0  # s between frames while nothing moves (a page that just opened gets one soon)

#: (png, unix time taken): how a finished frame leaves the camera (the daemon publishes it on its link)
Publish = Callable[[bytes, float], None]


class Frames:
    def __init__(self, scenario: Scenario, publish: Publish, *, enabled: bool,
                 watched: Callable[[], bool] = lambda: True) -> None:
        self.camera = HeadCamera()  # the viewer's pan; the frames themselves render in a child process
        self.enabled = enabled
        self.watched = watched  # whether anyone subscribes to the frames now
        self._publish = publish
        self.renderer = CameraProcess(scenario, self._on_frame) if enabled else None
        self.due = True
        self._seen: tuple | None = None
        self._last = 0.0
        #: (seconds to render + encode) per published frame, for bench/gui.py via the view query
        self.times: list[float] = []

    def saw(self, world: World, state: dict) -> None:
        """Note the state just published: a world that looks different wants a frame; a mere mode
        change (a command's verdict) renders nothing."""
        seen = (id(world), tuple(sorted(state.items(), key=lambda kv: kv[0])))
        if seen != self._seen:
            self._seen = seen
            self.due = True

    def publish(self, world: World) -> None:
        """Post the world's poses to the camera process (l3d/<robot>/camera follows from its reader thread);
        costs the main thread ~1 ms. While a frame renders, the frame stays due and is asked for again."""
        if self.renderer is not None and self.renderer.request(world, self.camera.pan):
            self._last = time.perf_counter()
            self.due = False

    def maybe_publish(self, world: World, moved: bool) -> None:
        """Called once per loop turn: render if a frame is due by the periods above."""
        if not self.enabled:
            return
        since = time.perf_counter() - self._last
        if (moved and since >= CAMERA_PERIOD or self.due and since >= CAMERA_MIN_GAP or since >= CAMERA_IDLE_PERIOD) \
                and self.watched():
            self.publish(world)

    def viewer_changed(self, watched: bool) -> None:
        """Zenoh's thread: a first viewer wants a frame now, not at the next idle period."""
        if watched:
            self.due = True
            self._last = 0.0

    def _on_frame(self, png: bytes, taken: float, seconds: float) -> None:  # the camera's reader thread
        self.times.append(seconds)
        del self.times[:-200]
        self._publish(png, taken)

    def view(self, req: dict) -> dict:
        """The `view` query: turn the head (`look`), ask for a frame, and say how long frames take."""
        direction = req.get("look")
        if direction is not None:
            try:
                self.camera.look(direction)
            except ValueError as exc:
                return {"ok": False, "error": str(exc)}
        self.due = True
        times = sorted(self.times)
        stats = {"frames": len(times), "median_ms": round(times[len(times) // 2] * 1e3, 2) if times else None,
                 "max_ms": round(times[-1] * 1e3, 2) if times else None}
        return {"ok": True, "pan": round(self.camera.pan, 3), "render": stats}

    def close(self) -> None:
        if self.renderer is not None:
            self.renderer.close()
