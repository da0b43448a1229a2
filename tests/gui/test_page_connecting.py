"""Regression (found by the clean-clone CI run at load ~2): a button pressed while the page was still
connecting failed at once ("not connected"), and the server's hello then redrew the log, so the person
saw nothing at all — "Start demonstration" on a phone did nothing. A command now waits for the hello.

The slow connection is made deterministic: the page's WebSocket opens 1.5 s late."""

from __future__ import annotations

import pytest

from executive.memory import Library
from gui_helpers import log_texts, wait_log

pytestmark = [pytest.mark.browser, pytest.mark.daemon, pytest.mark.slow]

SLOW_SOCKET = """
(() => {
  const Real = window.WebSocket;
  class Slow {
    constructor(url) {
      this.readyState = 0; this.binaryType = "blob";
      setTimeout(() => {
        const ws = new Real(url); ws.binaryType = this.binaryType; this.real = ws;
        ws.onopen = (e) => { this.readyState = 1; if (this.onopen) this.onopen(e); };
        ws.onclose = (e) => { this.readyState = 3; if (this.onclose) this.onclose(e); };
        ws.onmessage = (e) => { if (this.onmessage) this.onmessage(e); };
      }, 1500);
    }
    send(data) { this.real.send(data); }
    close() { if (this.real) this.real.close(); }
  }
  Slow.CONNECTING = 0; Slow.OPEN = 1; Slow.CLOSING = 2; Slow.CLOSED = 3;
  window.WebSocket = Slow;
})();
"""


def test_start_pressed_while_the_page_connects_starts_the_demonstration(tmp_path, robot, browser):
    _daemon, server = robot
    context = browser.new_context(viewport={"width": 390, "height": 844})
    context.add_init_script("localStorage.setItem('executive.tutorial.done', '1');"
                            "localStorage.setItem('executive.mute', '1');")
    context.add_init_script(SLOW_SOCKET)
    page = context.new_page()
    page.goto(server.url)
    assert page.evaluate("executivePage.ws.readyState") == 0  # still connecting when the person presses
    page.get_by_role("textbox", name="Instructor").fill("p45")
    page.get_by_role("button", name="Start demonstration").click()
    started = wait_log(page, lambda t: "started" in t, timeout=30)
    assert "not connected" not in " ".join(log_texts(page)), log_texts(page)
    assert "demonstration" in started, started
    context.close()
    with Library(tmp_path / "lib") as library:
        demos = library.demonstrations("hanoi")
    assert [d.instructor for d in demos] == ["p45"]  # the one press made exactly one demonstration
