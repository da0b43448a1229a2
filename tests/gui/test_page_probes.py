"""What the page-probe session found by opening the page in each world and using it as a newcomer does
(real daemon process, real page server process, real headless Chromium). Each test failed before its fix."""

from __future__ import annotations

import re

import pytest

from daemon_helpers import DaemonProcess
from gui_helpers import ARTEFACTS, PageServer, log_texts, new_page, robot_and_page, send_and_wait, wait_log

pytestmark = [pytest.mark.browser, pytest.mark.daemon, pytest.mark.slow]


def world(tmp_path, scenario: str):
    """A daemon of `scenario`, and a page server started after it (as `run --gui` starts one)."""
    return robot_and_page(tmp_path / "lib", scenario)


def test_view_answer_carries_the_state(tmp_path):
    """Protocol: a client that starts after the daemon asks `view` and learns where things are, at once."""
    with world(tmp_path, "hanoi") as (daemon, _server):
        answer = daemon.clients[0].ask("view", {})
    assert answer["ok"], answer
    assert answer["state"]["mode"] == "idle" and answer["state"]["running"] is None, answer
    assert answer["state"]["state"]["blue disk"] == "left peg", answer


def test_page_opened_before_any_move_shows_where_things_are(tmp_path, browser):
    """Found: a page opened on a daemon that had not moved since the page server started showed
    'not reported yet: shown after the robot's next step' and 'Robot at –' (there was no state query)."""
    with world(tmp_path, "hanoi") as (_daemon, server):
        page = new_page(browser, server.url)
        page.wait_for_function("document.getElementById('places').textContent.includes('left peg')", timeout=15000)
        assert "blue disk" in page.locator("#places").inner_text()
        assert page.locator("#robot-at").inner_text() not in ("", "–")
        assert page.locator("#right-gripper").inner_text() == "empty"
        assert page.locator("#mode").inner_text() == "idle"
        page.context.close()


def test_box_sorting_has_no_dangling_robot_location(tmp_path, browser):
    """Found: in box_sorting (the robot does not move between places: its state has no `robot` feature)
    the robot panel said 'Robot at –' for ever. And log entries repeated their cue: 'ACK ack: …',
    'RUNNING running: …'."""
    with world(tmp_path, "box_sorting") as (_daemon, server):
        page = new_page(browser, server.url)
        page.wait_for_function("document.getElementById('places').textContent.includes('red box')", timeout=15000)
        robot_at = page.locator("#robot-at")
        assert not robot_at.is_visible() or robot_at.inner_text() not in ("", "–"), robot_at.inner_text()
        assert page.locator("#right-gripper").inner_text() == "empty"
        page.get_by_role("textbox", name="Instructor").fill("p51")
        page.get_by_role("button", name="Start demonstration").click()
        wait_log(page, lambda t: "started" in t)
        assert "SUCCESS" in send_and_wait(page, "pick up", "red box")
        entries = log_texts(page)
        assert any(t.startswith("ACK") and "pick up red box" in t for t in entries), entries
        for t in entries:
            cue, _, text = t.partition(" ")
            assert not text.lower().startswith(cue.lower() + ":"), f"the cue is repeated: {t!r}"
        page.context.close()


def _column_gaps(page) -> list[tuple[str, str, float]]:
    """For each two panels one above the other in a column, the blank space between them."""
    boxes = page.evaluate("""() => [...document.querySelectorAll('.panel')].filter((p) => p.offsetParent)
        .map((p) => { const r = p.getBoundingClientRect();
          return {id: p.getAttribute('aria-labelledby'), x: r.x, w: r.width, top: r.top + scrollY, bottom: r.bottom + scrollY}; })""")
    gaps = []
    for a in boxes:
        below = [b for b in boxes if b is not a and b["top"] >= a["bottom"] - 1
                 and b["x"] < a["x"] + a["w"] - 1 and a["x"] < b["x"] + b["w"] - 1]
        if below:
            b = min(below, key=lambda b: b["top"])
            gaps.append((a["id"], b["id"], b["top"] - a["bottom"]))
    return gaps


@pytest.mark.parametrize("scenario", ["hanoi", "risotto"])
def test_desktop_columns_have_no_blank_gap(tmp_path, browser, scenario):
    """Found by looking at 1280x800 screenshots: the log panel (short while the log is) left a blank gap
    of ~470 px above Learned skills, the grid's rows being as tall as the Teach panel."""
    with world(tmp_path, scenario) as (_daemon, server):
        page = new_page(browser, server.url, width=1280, height=800)
        page.wait_for_function("document.getElementById('places').textContent.length > 0")
        page.wait_for_timeout(500)
        page.screenshot(path=str(ARTEFACTS / f"probe-{scenario}-desktop.png"), full_page=True)
        gaps = _column_gaps(page)
        assert gaps, "no two panels one above the other?"
        for upper, lower, gap in gaps:
            assert gap <= 20, f"{gap:.0f} px of blank between {upper} and {lower}: {gaps}"
        page.context.close()


def test_table_setting_choices_fit_a_phone_and_every_word_stays(tmp_path, browser):
    """Found by looking at the 390x844 screenshot: after 'move to' in table_setting the page showed 37
    word buttons, one or two a line, about two screens of them. They are now grouped by kind
    (plate: 1 2 3 4 5 6 …), each still a button named by its word."""
    with world(tmp_path, "table_setting") as (daemon, server):
        vocab = daemon.clients[0].ask("vocabulary", {})
        expected = daemon.clients[0].ask("choices", {"verb": "move to", "words": []})["choices"]
        assert len(expected) >= 30
        page = new_page(browser, server.url, width=390, height=844)
        page.get_by_role("button", name="move to", exact=True).click()
        choices = page.get_by_role("group", name="Choices")
        choices.get_by_role("button", name="placemat 6", exact=True).wait_for()
        page.screenshot(path=str(ARTEFACTS / "probe-table_setting-phone-choices.png"), full_page=True)
        names = choices.get_by_role("button").evaluate_all(
            "bs => bs.map((b) => b.getAttribute('aria-label') || b.textContent.trim())")
        assert sorted(names) == sorted(expected)
        height = choices.bounding_box()["height"]
        assert height <= 844 * 0.5, f"the choices take {height:.0f} px of an 844 px phone screen"
        # a word in a group is still chosen by its name, and the sentence is built with it
        choices.get_by_role("button", name="plate 3", exact=True).click()
        page.wait_for_function("document.getElementById('built').textContent.trim() === 'move to plate 3'")
        assert vocab["ok"]
        page.context.close()


def taught_world(tmp_path, taught, speed: float = 1.0):
    """A hanoi daemon on a copy of the taught library (the 20 study demonstrations), moving at `speed`."""
    import shutil
    shutil.copytree(taught, tmp_path / "lib")
    return robot_and_page(tmp_path / "lib", "hanoi", speed)


def test_page_reloaded_while_a_run_is_paused_sends_corrections(tmp_path, browser, taught):
    """Found driving a run as a newcomer: Run task, Pause, reload the page, type 'move to right peg' and
    Send: the page sent it as an instruction (it had never seen the run's `autonomous` mode, only
    `paused`) and the daemon refused it, 'the robot is running a task autonomously'."""
    with taught_world(tmp_path, taught) as (_daemon, server):
        page = new_page(browser, server.url)
        page.get_by_role("textbox", name="Instructor").fill("p52")
        page.get_by_role("button", name="Run task").click()
        wait_log(page, lambda t: t.startswith("RUNNING") or t.startswith("SUCCESS move to"), timeout=30)
        page.get_by_role("button", name="Pause").click()
        page.wait_for_function("document.getElementById('mode').textContent === 'paused'")
        page.reload()
        page.wait_for_function("document.getElementById('mode').textContent === 'paused'")
        n = len(log_texts(page))
        box = page.get_by_role("textbox", name="Instruction")
        box.fill("move to right peg")
        box.press("Enter")
        entry = wait_log(page, lambda t: "move to right peg" in t and (t.startswith("ACK") or t.startswith("REFUSED")),
                         timeout=30, after=n)
        assert entry.startswith("ACK"), entry
        page.get_by_role("button", name="Stop").click()
        wait_log(page, lambda t: t.startswith("DONE"), timeout=30)
        page.context.close()


def test_page_reloaded_while_a_demonstration_is_paused_offers_finished(tmp_path, browser):
    """The same for a paused demonstration: after a reload Undo and Finished were disabled."""
    with world(tmp_path, "hanoi") as (_daemon, server):
        page = new_page(browser, server.url)
        page.get_by_role("textbox", name="Instructor").fill("p53")
        page.get_by_role("button", name="Start demonstration").click()
        wait_log(page, lambda t: "started" in t)
        assert "SUCCESS" in send_and_wait(page, "move to", "blue disk")
        page.get_by_role("button", name="Pause").click()
        page.wait_for_function("document.getElementById('mode').textContent === 'paused'")
        page.reload()
        page.wait_for_function("document.getElementById('mode').textContent === 'paused'")
        assert page.get_by_role("button", name="Finished").is_enabled()
        assert page.get_by_role("button", name="Undo").is_enabled()
        page.context.close()


def test_page_reloaded_while_the_robot_asks_shows_its_question(tmp_path, browser):
    """Found: Run task on a diagram with a tie asks for help; the page shows the options as buttons. After
    a reload the question was only a line in the log (HELP …), no buttons: a newcomer had nothing to press
    while the robot waited."""
    _tie_library(tmp_path / "lib")
    daemon = DaemonProcess(tmp_path / "lib", "hanoi", speed=0.0)
    server = None
    try:
        daemon.client(60)
        server = PageServer(daemon.endpoint)
        server.wait_ready()
        page = new_page(browser, server.url, width=390, height=844)
        page.get_by_role("textbox", name="Instructor").fill("p54")
        page.get_by_role("button", name="Run task").click()
        wait_log(page, lambda t: t.startswith("HELP"), timeout=30)
        options = page.get_by_role("group", name="Help options")
        options.get_by_role("button", name="move to blue disk", exact=True).wait_for()
        page.reload()
        page.wait_for_function("document.getElementById('mode').textContent === 'autonomous'")
        answer = options.get_by_role("button", name="move to blue disk", exact=True)
        answer.wait_for(timeout=10000)
        n = len(log_texts(page))
        answer.click()
        wait_log(page, lambda t: t.startswith("ACK") and "move to blue disk" in t, timeout=30, after=n)
        wait_log(page, lambda t: t.startswith("DONE"), timeout=60, after=n)
        page.wait_for_function("document.getElementById('help-box').hidden")
        page.context.close()
    finally:
        if server is not None:
            server.close()
        daemon.close()


def _tie_library(lib):
    import json as _json
    import subprocess
    import sys
    script = lib.parent / "tie.jsonl"
    script.write_text("\n".join(_json.dumps(x) for x in (
        {"task": "hanoi", "instructor": "p01", "instructions": ["move to blue disk"]},
        {"task": "hanoi", "instructor": "p02", "instructions": ["move to middle peg"]})) + "\n")
    for args in (["demonstrate", "hanoi", "--script", str(script)], ["learn", "hanoi", "--include-failed"]):
        subprocess.run([sys.executable, "-m", "executive", "--library", str(lib), *args], check=True,
                       capture_output=True, timeout=300)
