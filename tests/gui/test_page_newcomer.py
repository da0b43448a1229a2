"""The teaching page driven the way a newcomer drives it, who never read the tests: buttons pressed in
the wrong order, odd text typed, the keyboard only, the daemon killed and started again. Each test is
one thing such a person found broken or confusing (real daemon, real page server, real Chromium)."""

from __future__ import annotations

import re
import signal
import subprocess
import sys
import time

import pytest
from playwright.sync_api import expect

from daemon_helpers import free_endpoint
from gui_helpers import free_port, health, log_texts, new_page, wait_log

pytestmark = [pytest.mark.browser, pytest.mark.daemon, pytest.mark.slow]

T = 60_000  # ms: generous, the point is that it happens, not how fast


def _log(page):
    return page.get_by_role("log")


def test_the_robot_panel_shows_the_mode_before_any_command(robot, browser):
    """Found: a page opened on an idle daemon showed Mode "–" (the daemon publishes its state only when
    something changes, and the page server started after its last one), and offered Undo and Finished,
    whose refusal then read 'send {"action": "start", "task": ...} first'."""
    _daemon, server = robot
    page = new_page(browser, server.url, width=390, height=844)
    expect(page.locator("#mode")).to_have_text("idle", timeout=T)
    expect(page.get_by_role("button", name="Undo", exact=True)).to_be_disabled()
    expect(page.get_by_role("button", name="Finished", exact=True)).to_be_disabled()
    # where things are is shown at once too (the page server asks `view`, whose answer carries the state)
    expect(page.locator("#places")).to_contain_text("left peg: blue disk, green disk, red disk", timeout=T)
    page.get_by_role("button", name="Start demonstration").click()
    expect(page.locator("#mode")).to_have_text("teaching (demonstration)", timeout=T)
    expect(page.get_by_role("button", name="Undo", exact=True)).to_be_enabled()
    expect(page.locator("#places")).to_contain_text("left peg: blue disk, green disk, red disk", timeout=T)
    page.context.close()


@pytest.mark.parametrize("typed", ["<b>move</b> to <i>x</i>", "move to 🍕 blue disk 🎉", "fly to the moon"])
def test_a_refused_instruction_is_logged_once_as_typed(robot, browser, typed):
    """Found: a typed instruction the daemon cannot read showed twice, as the daemon's ERROR and as the
    page's own REFUSED (the daemon's feedback arrived before the verdict the page deduplicated on)."""
    _daemon, server = robot
    page = new_page(browser, server.url)
    expect(page.locator("#conn")).to_have_class(re.compile("up"), timeout=T)
    box = page.get_by_role("textbox", name="Instruction")
    box.fill(typed)
    box.press("Enter")
    entry = _log(page).locator("li", has_text=typed)
    expect(entry.first).to_contain_text(re.compile("^refused", re.I), timeout=T)
    # the daemon's feedback may come a moment after the verdict: give it the time to (wrongly) appear
    box.fill("move to blue disk")
    box.press("Enter")
    wait_log(page, lambda t: t.startswith("SUCCESS") and "move to blue disk" in t)
    expect(entry).to_have_count(1)
    assert page.locator("#log b, #log i").count() == 0  # markup is shown as text, never made
    page.context.close()


def test_undo_with_nothing_done_is_refused_once(robot, browser):
    _daemon, server = robot
    page = new_page(browser, server.url)
    page.get_by_role("button", name="Start demonstration").click()
    wait_log(page, lambda t: "started" in t)
    page.get_by_role("button", name="Undo", exact=True).click()
    entry = _log(page).locator("li", has_text="nothing to undo")
    expect(entry.first).to_contain_text(re.compile("^refused", re.I), timeout=T)
    box = page.get_by_role("textbox", name="Instruction")
    box.fill("move to blue disk")
    box.press("Enter")
    wait_log(page, lambda t: t.startswith("SUCCESS") and "move to blue disk" in t)
    expect(entry).to_have_count(1)
    page.context.close()


def test_refusals_say_which_button_to_press_not_which_command_to_run(robot, browser):
    """Found: Run task with nothing learned said "run `executive learn hanoi` first", and an instruction
    while paused "send interrupt resume (or stop) first": advice for the command line, on a page."""
    _daemon, server = robot
    page = new_page(browser, server.url)
    expect(page.locator("#conn")).to_have_class(re.compile("up"), timeout=T)
    page.get_by_role("button", name="Run task").click()
    refusal = _log(page).locator("li", has_text="run hanoi")
    expect(refusal).to_contain_text("press Start demonstration", timeout=T)
    expect(refusal).not_to_contain_text("executive learn")
    page.get_by_role("button", name="Pause").click()
    expect(page.locator("#mode")).to_have_text("paused", timeout=T)
    box = page.get_by_role("textbox", name="Instruction")
    box.fill("move to blue disk")
    box.press("Enter")
    paused = _log(page).locator("li", has_text="paused;")
    expect(paused).to_contain_text("press Resume", timeout=T)
    expect(paused).not_to_contain_text("send interrupt")
    page.get_by_role("button", name="Resume").click()
    expect(page.locator("#mode")).to_have_text("idle", timeout=T)
    page.context.close()


def test_a_demonstration_started_by_mistake_can_be_aborted(robot, browser):
    """Found: Start pressed with no name typed made a demonstration by 'guest'; Start again said "finish or
    abort it first", but the page had no way to abort (only Finished, which stores it as taught)."""
    _daemon, server = robot
    page = new_page(browser, server.url)
    page.get_by_role("button", name="Start demonstration").click()
    wait_log(page, lambda t: "started" in t)
    page.get_by_role("button", name="Start demonstration").click()
    expect(_log(page).locator("li", has_text="finish or abort it first")).to_have_count(1, timeout=T)
    # said as the buttons to press (it read '({"action": "finish"} or {"action": "abort"})')
    expect(_log(page).locator("li", has_text="finish or abort it first")).to_contain_text(
        "press Finished or Abort demonstration")
    expect(_log(page).locator("li", has_text="finish or abort it first")).not_to_contain_text('"action"')
    page.get_by_role("button", name="Abort demonstration").click()
    wait_log(page, lambda t: t.startswith("SUCCESS") and "aborted" in t)
    expect(page.locator("#mode")).to_have_text("idle", timeout=T)
    expect(page.get_by_role("button", name="Abort demonstration")).to_be_disabled()
    page.get_by_role("textbox", name="Instructor").fill("p51")
    page.get_by_role("button", name="Start demonstration").click()
    wait_log(page, lambda t: "started" in t and "demo-000002" in t)
    page.context.close()


@pytest.mark.parametrize("name", ["p1/p2", "<b>p1</b>"])
def test_a_name_that_cannot_be_used_is_refused_saying_what_can(robot, browser, name):
    """Found: a name with '/' (or markup) was refused "... contains '/'; it is one key chunk (use ...)":
    the protocol's key layout, on a page."""
    _daemon, server = robot
    page = new_page(browser, server.url)
    page.get_by_role("textbox", name="Instructor").fill(name)
    page.get_by_role("button", name="Start demonstration").click()
    refusal = _log(page).locator("li", has_text="start a demonstration")
    expect(refusal).to_contain_text("use letters, digits", timeout=T)
    expect(refusal).not_to_contain_text("key chunk")
    page.context.close()


def test_a_pasted_page_of_text_is_refused_in_one_short_line(robot, browser):
    """Found: 3,000 characters pasted into the box came back as a log entry holding all of them twice, with
    the request validator's wording ('field 'text' is 3007 characters long ... valid fields: ...')."""
    _daemon, server = robot
    page = new_page(browser, server.url)
    expect(page.locator("#conn")).to_have_class(re.compile("up"), timeout=T)
    box = page.get_by_role("textbox", name="Instruction")
    box.fill("move to " + "blue disk " * 300)
    box.press("Enter")
    entry = _log(page).locator("li", has_text="characters long")
    expect(entry).to_contain_text("one short sentence", timeout=T)
    assert len(entry.inner_text()) < 300, entry.inner_text()
    assert "valid fields" not in " ".join(log_texts(page))
    page.context.close()


def test_keyboard_only_builds_and_sends_an_instruction(robot, browser):
    """Found: Enter on a word of the builder removed the focused button with the old choices, so focus fell
    back to the page itself; now it goes on to the next word, or to Send once the instruction is complete."""
    _daemon, server = robot
    page = new_page(browser, server.url)
    expect(page.locator("#conn")).to_have_class(re.compile("up"), timeout=T)

    def tab_to(name: str) -> None:
        for _ in range(60):
            page.keyboard.press("Tab")
            if page.evaluate("document.activeElement.textContent.trim()") == name:
                return
        raise AssertionError(f"Tab never reached {name!r}")

    tab_to("move to")
    page.keyboard.press("Enter")
    choices = page.get_by_role("group", name="Choices")
    expect(choices.get_by_role("button", name="blue disk", exact=True)).to_be_visible(timeout=T)
    tab_to("blue disk")
    page.keyboard.press("Enter")
    expect(page.locator("#built")).to_have_text("move to blue disk", timeout=T)
    expect(page.get_by_role("button", name="Send", exact=True)).to_be_focused(timeout=T)
    page.keyboard.press("Enter")
    wait_log(page, lambda t: t.startswith("SUCCESS") and "move to blue disk" in t)
    page.context.close()


def _run_gui(library, port: int, endpoint: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "executive", "--library", str(library), "run", "hanoi", "--gui",
                             "--gui-port", str(port), "--listen", endpoint, "--speed", "0", "--quiet"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)


def _wait_alive(proc: subprocess.Popen, url: str) -> None:
    deadline = time.monotonic() + 90
    while not ((h := health(url)) and h["alive"]):
        assert proc.poll() is None, proc.communicate()[1]
        assert time.monotonic() < deadline, f"the page never saw the daemon: {h}"
        time.sleep(0.2)


def test_daemon_killed_and_started_again(tmp_path, browser):
    """Found (`executive run hanoi --gui`, SIGKILL, start it again): while it was gone the page still said
    "teaching" and offered Undo; an instruction waited 10 s to be refused; once it was back the log was
    wiped and the page still said "teaching", though the new daemon was idle and the demonstration lost."""
    port, endpoint = free_port(), free_endpoint()
    url = f"http://127.0.0.1:{port}/"
    proc = _run_gui(tmp_path / "lib", port, endpoint)
    try:
        _wait_alive(proc, url)
        page = new_page(browser, url)
        page.get_by_role("textbox", name="Instructor").fill("p50")
        page.get_by_role("button", name="Start demonstration").click()
        box = page.get_by_role("textbox", name="Instruction")
        box.fill("move to blue disk")
        box.press("Enter")
        wait_log(page, lambda t: t.startswith("SUCCESS") and "move to blue disk" in t)
        expect(page.locator("#mode")).to_have_text("teaching (demonstration)", timeout=T)
        # a live picture first (frames are rendered only once someone watches: on a loaded machine the
        # first one came after the kill, and there was no last picture to grey)
        expect(page.locator("#camera-wait")).to_be_hidden(timeout=T)

        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=30)
        # the daemon is gone at once, its page server soon after (it stops when its daemon is gone)
        expect(page.locator("#mode")).to_have_text("not connected to the page server", timeout=T)
        expect(page.get_by_role("button", name="Undo", exact=True)).to_be_disabled()
        # the last camera picture is not what the robot sees now: greyed, and labelled so
        expect(page.locator(".camera-frame")).to_have_class(re.compile("stale"), timeout=T)
        expect(page.locator("#camera-wait")).to_contain_text("not reachable")
        box.fill("pick up blue disk")
        box.press("Enter")
        expect(_log(page).locator("li", has_text="pick up blue disk")).to_contain_text("nothing was sent", timeout=T)

        proc = _run_gui(tmp_path / "lib", port, endpoint)
        _wait_alive(proc, url)
        expect(page.locator("#mode")).to_have_text("idle", timeout=T)
        lost = _log(page).locator("li", has_text="demonstration in progress was not finished")
        expect(lost).to_contain_text("Start demonstration", timeout=T)
        assert any("move to blue disk: success" in t for t in log_texts(page))  # what was done is still shown
        expect(page.get_by_role("button", name="Undo", exact=True)).to_be_disabled()
        page.get_by_role("button", name="Start demonstration").click()
        wait_log(page, lambda t: "started" in t and "demo-000002" in t)
        page.context.close()
    finally:
        if proc.poll() is None:
            proc.send_signal(signal.SIGTERM)
            try:
                proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                proc.kill()


def test_page_server_says_at_once_when_the_daemon_is_gone(tmp_path, browser):
    """`executive gui` keeps running while the daemon is killed: a command is refused at once saying the
    robot is not reachable (it waited for the query's 10 s time-out, then said 'did not answer')."""
    from gui_helpers import PageServer
    endpoint = free_endpoint()
    cmd = [sys.executable, "-m", "executive", "--library", str(tmp_path / "lib"), "run", "hanoi", "--listen", endpoint,
           "--speed", "0", "--quiet"]
    daemon = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    server = PageServer(endpoint)
    try:
        server.wait_ready(90)
        page = new_page(browser, server.url)
        expect(page.locator("#mode")).to_have_text("idle", timeout=T)
        daemon.send_signal(signal.SIGKILL)
        daemon.wait(timeout=30)
        expect(page.locator("#mode")).to_have_text("robot not reachable", timeout=T)
        box = page.get_by_role("textbox", name="Instruction")
        box.fill("move to blue disk")
        box.press("Enter")
        entry = _log(page).locator("li", has_text="move to blue disk")
        expect(entry).to_contain_text("not reachable", timeout=T)
        expect(entry).to_contain_text("nothing was sent")
        daemon = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        expect(page.locator("#mode")).to_have_text("idle", timeout=90_000)
        box.fill("move to blue disk")
        box.press("Enter")
        wait_log(page, lambda t: t.startswith("SUCCESS") and "move to blue disk" in t)
        page.context.close()
    finally:
        server.close()
        if daemon.poll() is None:
            daemon.kill()
        daemon.wait(timeout=30)


WORLDS = {"hanoi": "Towers of Hanoi", "box_sorting": "Sort six boxes", "risotto": "mushroom risotto",
          "table_setting": "Set the dining table"}


@pytest.mark.parametrize("scenario", sorted(WORLDS))
def test_every_world_says_what_the_task_is_and_what_the_robot_is_doing(tmp_path, browser, scenario):
    """A newcomer opening the page in any world: the task is said in words (the page named only the
    scenario, e.g. 'box_sorting'), the mode is shown at once, and only Start is offered of the controls."""
    from daemon_helpers import DaemonProcess
    from gui_helpers import PageServer
    daemon = DaemonProcess(tmp_path / "lib", scenario, speed=0.0)
    server = None
    try:
        daemon.client(60)
        server = PageServer(daemon.endpoint)
        server.wait_ready(90)
        page = new_page(browser, server.url, width=390, height=844)
        expect(page.locator("#task-about")).to_contain_text(WORLDS[scenario], timeout=T)
        expect(page.locator("#mode")).to_have_text("idle", timeout=T)
        for name in ("Undo", "Finished", "Abort demonstration"):
            expect(page.get_by_role("button", name=name, exact=True)).to_be_disabled()
        expect(page.get_by_role("button", name="Start demonstration")).to_be_enabled()
        assert page.evaluate("document.documentElement.scrollWidth <= document.documentElement.clientWidth")
        page.context.close()
    finally:
        if server is not None:
            server.close()
        daemon.close()


def test_the_builder_says_what_to_do_in_the_kitchen(tmp_path, browser):
    """Found in the risotto world, at the start: 'turn on' explained that nothing fits with the first word
    refused ("olive oil cannot be turned on or off") instead of what would make the stove fit ("the robot
    must be at stove first"); 'wait' asked for "the amount"; and 'done' sent during a demonstration
    succeeded without a word and finished nothing. The daemon now finishes the demonstration on 'done'
    (as Finished does); the builder says so before Send, and the page leaves teaching after it."""
    from daemon_helpers import DaemonProcess
    from gui_helpers import PageServer
    daemon = DaemonProcess(tmp_path / "lib", "risotto", speed=0.0)
    server = None
    try:
        daemon.client(60)
        server = PageServer(daemon.endpoint)
        server.wait_ready(90)
        page = new_page(browser, server.url, width=390, height=844)
        page.get_by_role("textbox", name="Instructor").fill("cook1")
        page.get_by_role("button", name="Start demonstration").click()
        wait_log(page, lambda t: "started" in t)
        note = page.locator("#choice-note")
        page.get_by_role("button", name="turn on", exact=True).click()
        expect(note).to_contain_text("stove: the robot must be at stove", timeout=T)
        page.get_by_role("button", name="wait", exact=True).click()
        expect(note).to_have_text("Choose the duration.", timeout=T)
        page.get_by_role("button", name="done", exact=True).click()
        expect(note).to_contain_text("finishes the demonstration, as Finished does", timeout=T)
        page.get_by_role("button", name="Send", exact=True).click()
        expect(page.locator("#demo-status")).to_contain_text("finished", timeout=T)
        expect(page.locator("#mode")).to_have_text("idle", timeout=T)
        expect(page.get_by_role("button", name="Start demonstration")).to_be_enabled(timeout=T)
        page.context.close()
    finally:
        if server is not None:
            server.close()
        daemon.close()


def test_a_refusal_reads_the_same_after_a_reload(robot, browser):
    """Found by reloading mid-demonstration: a typed instruction the robot refused read "REFUSED fly to
    the moon: …" and, after the reload (the shared history), "ERROR refused: fly to the moon: …"."""
    _daemon, server = robot
    page = new_page(browser, server.url)
    page.get_by_role("button", name="Start demonstration").click()
    wait_log(page, lambda t: "started" in t)
    box = page.get_by_role("textbox", name="Instruction")
    box.fill("fly to the moon")
    box.press("Enter")
    entry = _log(page).locator("li", has_text="fly to the moon")
    expect(entry).to_have_count(1, timeout=T)
    before = entry.inner_text()
    assert re.match(r"^REFUSED\s+fly to the moon: unknown verb", before, re.I), before
    # Undo with nothing done: the daemon publishes it as "undo refused: …" (it read "ERROR undo refused: …")
    page.get_by_role("button", name="Undo", exact=True).click()
    undo = _log(page).locator("li", has_text="nothing to undo")
    expect(undo).to_have_count(1, timeout=T)
    undo_before = undo.inner_text()
    assert re.match(r"^REFUSED\s+undo: nothing to undo", undo_before, re.I), undo_before
    page.reload()
    expect(_log(page).locator("li", has_text="started")).to_have_count(1, timeout=T)
    expect(entry).to_have_count(1, timeout=T)
    assert entry.inner_text() == before
    expect(undo).to_have_count(1, timeout=T)
    assert undo.inner_text() == undo_before
    page.context.close()


def test_on_a_phone_the_reply_is_seen_where_send_was_pressed(robot, browser):
    """Found at 390x844: after Send the robot's answer went only to the log, a screen and more below the
    Send button, so a newcomer saw nothing happen. The newest entry is now also said under Send (status
    `Latest reply`), in view and not under the Pause/Resume/Stop bar; the log still has it."""
    _daemon, server = robot
    page = new_page(browser, server.url, width=390, height=844)
    page.get_by_role("button", name="Start demonstration").click()
    wait_log(page, lambda t: "started" in t)
    box = page.get_by_role("textbox", name="Instruction")
    box.fill("move to blue disk")
    box.press("Enter")
    reply = page.get_by_role("status", name="Latest reply")
    expect(reply).to_contain_text(re.compile(r"^success\s+move to blue disk", re.I), timeout=T)
    wait_log(page, lambda t: t.startswith("SUCCESS") and "move to blue disk" in t)
    page.wait_for_timeout(300)  # a scroll into view takes a frame
    assert _in_view(page, reply)
    box.fill("fly to the moon")
    box.press("Enter")
    expect(reply).to_contain_text(re.compile(r"^refused\s+fly to the moon: unknown verb", re.I), timeout=T)
    page.context.close()


def _in_view(page, locator) -> bool:
    """Wholly inside the viewport and above the fixed interrupt bar."""
    box = locator.bounding_box()
    bar = page.get_by_role("navigation", name="Interrupt the robot").bounding_box()
    return box is not None and box["y"] >= 0 and box["y"] + box["height"] <= bar["y"]


def test_pause_while_idle_says_what_it_means(robot, browser):
    """Found pressing Pause on an idle robot: the log said only "ACK paused", though nothing was running,
    and the next Start demonstration or instruction was refused as paused. The daemon's pause is kept
    (it holds the robot still until Resume); the page now says so under it."""
    _daemon, server = robot
    page = new_page(browser, server.url)
    expect(page.locator("#mode")).to_have_text("idle", timeout=T)
    page.get_by_role("button", name="Pause").click()
    expect(page.locator("#mode")).to_have_text("paused", timeout=T)
    note = _log(page).locator("li", has_text="paused with nothing running")
    expect(note).to_contain_text("until you press Resume", timeout=T)
    page.get_by_role("button", name="Resume").click()
    expect(page.locator("#mode")).to_have_text("idle", timeout=T)
    page.get_by_role("button", name="Start demonstration").click()
    wait_log(page, lambda t: "started" in t)
    page.get_by_role("button", name="Pause").click()
    expect(page.locator("#mode")).to_have_text("paused", timeout=T)
    page.get_by_role("button", name="Resume").click()
    expect(page.locator("#mode")).to_have_text("teaching (demonstration)", timeout=T)
    expect(note).to_have_count(1)  # a demonstration paused is something paused: no note
    page.context.close()
