"""Regression (bug: before the first camera frame, and with a daemon that publishes none, the camera panel
showed Chromium's broken-image icon): it shows "Waiting for the robot's camera…" until a frame has loaded,
then the frame."""

from __future__ import annotations

import pytest

from daemon_helpers import DaemonProcess
from gui_helpers import ARTEFACTS, PageServer, new_page

pytestmark = [pytest.mark.browser, pytest.mark.daemon]


def _panel(page) -> dict:
    return page.evaluate("""() => { const img = document.getElementById('camera'), wait = document.getElementById('camera-wait');
        return { src: img.getAttribute('src'), opacity: getComputedStyle(img).opacity, waiting: !wait.hidden,
                 text: wait.textContent, shown: wait.getBoundingClientRect().height > 0 }; }""")


@pytest.mark.parametrize("camera", [False, True], ids=["no-camera", "camera"])
def test_camera_panel_waits_with_words_not_a_broken_image(tmp_path, browser, camera):
    daemon = DaemonProcess(tmp_path / "lib", speed=0.0, extra=[] if camera else ["--no-camera"])
    server = None
    try:
        daemon.client()
        server = PageServer(daemon.endpoint)
        server.wait_ready()
        page = new_page(browser, server.url, width=390, height=844)
        if camera:
            page.wait_for_function("executivePage.frames.length > 0", timeout=30000)
            state = _panel(page)
            assert state["src"] and state["opacity"] == "1" and not state["waiting"], state
        else:
            page.wait_for_timeout(1500)  # the page is up and greeted; no frame will come
            state = _panel(page)
            assert state["src"] is None and state["opacity"] == "0", state  # no broken-image icon drawn
            assert state["waiting"] and state["shown"] and "camera" in state["text"].lower(), state
            assert page.get_by_role("img", name="Robot camera").count() == 1  # still named for screen readers
            ARTEFACTS.mkdir(exist_ok=True)
            page.locator(".camera-panel").screenshot(path=str(ARTEFACTS / "camera-waiting-phone.png"))
    finally:
        if server is not None:
            server.close()
        daemon.close()
