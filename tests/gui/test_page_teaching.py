"""Issue 9 acceptance 1, 2, 5, 6, 7: the teaching page with a real daemon, a real page server and a real
headless Chromium. Each test looks at the page the way a person does: by roles and accessible names."""

from __future__ import annotations

import json
import subprocess
import sys
import time

import pytest

from daemon_helpers import DaemonProcess
from executive.memory import Library
from gui_helpers import ARTEFACTS, PageServer, log_texts, new_page, send_and_wait, wait_log

pytestmark = [pytest.mark.browser, pytest.mark.daemon, pytest.mark.slow]


def _step_view(step) -> dict:
    """What a demonstration step means (times and wall clocks differ between any two runs)."""
    return {k: getattr(step, k) for k in ("index", "instruction", "chosen_by", "instructor", "result", "reason",
                                          "state_before", "state_after", "parent")}


def test_hanoi_demonstration_by_clicks_equals_the_scripted_one(robot, browser, tmp_path):
    daemon, server = robot
    page = new_page(browser, server.url)
    page.get_by_role("textbox", name="Instructor").fill("p41")
    page.get_by_role("button", name="Start demonstration").click()
    wait_log(page, lambda t: "started" in t and "world was reset" in t)

    assert "SUCCESS" in send_and_wait(page, "move to", "blue disk")
    # the builder offers only what fits now: the blue disk is on top, the others are under it
    page.get_by_role("button", name="pick up", exact=True).click()
    choices = page.get_by_role("group", name="Choices")
    choices.get_by_role("button", name="blue disk", exact=True).wait_for()
    assert choices.get_by_role("button").all_inner_texts() == ["blue disk"]
    page.get_by_role("button", name="Clear").click()
    assert "SUCCESS" in send_and_wait(page, "pick up", "blue disk")
    assert "SUCCESS" in send_and_wait(page, "move to", "middle peg")
    assert "SUCCESS" in send_and_wait(page, "put", "blue disk", "on", "middle peg")
    # a typed bad command is refused with the daemon's reason, in the log
    n = len(log_texts(page))
    page.get_by_role("textbox", name="Instruction").fill("pick up red disk")
    page.get_by_role("textbox", name="Instruction").press("Enter")
    refusal = wait_log(page, lambda t: "pick up red disk" in t and t.startswith("REFUSED"), after=n)
    assert "move to red disk" in refusal or "top" in refusal, refusal
    page.wait_for_function("document.getElementById('instruction').value === ''")  # cleared with the verdict
    assert "SUCCESS" in send_and_wait(page, "move to", "green disk")
    n = len(log_texts(page))
    page.get_by_role("button", name="Undo").click()
    wait_log(page, lambda t: "undone: move to green disk" in t, after=n)
    assert "SUCCESS" in send_and_wait(page, "move to", "right peg")
    n = len(log_texts(page))
    page.get_by_role("button", name="Finished").click()
    wait_log(page, lambda t: "finished" in t and t.startswith("SUCCESS"), after=n)
    page.screenshot(path=str(ARTEFACTS / "demonstration-desktop.png"), full_page=True)

    script = tmp_path / "same.jsonl"
    script.write_text(json.dumps({"task": "hanoi", "instructor": "p41", "instructions": [
        "move to blue disk", "pick up blue disk", "move to middle peg", "put blue disk on middle peg",
        "pick up red disk", "move to green disk", "undo", "move to right peg"]}) + "\n")
    other = tmp_path / "scripted"
    subprocess.run([sys.executable, "-m", "executive", "--library", str(other), "demonstrate", "hanoi", "--script",
                    str(script)], check=True, capture_output=True, text=True, timeout=300)
    clicked = [r for r in Library(daemon.library).demonstrations("hanoi") if r.instructor == "p41"]
    scripted = Library(other).demonstrations("hanoi")
    assert len(clicked) == 1 and len(scripted) == 1
    assert clicked[0].complete and scripted[0].complete
    assert [_step_view(s) for s in clicked[0].steps] == [_step_view(s) for s in scripted[0].steps]
    assert [s.instruction for s in clicked[0].steps] == [
        "move to blue disk", "pick up blue disk", "move to middle peg", "put blue disk on middle peg",
        "pick up red disk", "move to right peg", "done"]
    assert clicked[0].steps[4].result == "refused"


def _camera_png(page) -> bytes:
    return page.get_by_role("img", name="Robot camera").screenshot()


def test_camera_shows_motion_and_looks_left(tmp_path, browser):
    daemon = DaemonProcess(tmp_path / "lib", speed=0.5)  # slower than real time: the motion lasts seconds
    server = None
    try:
        daemon.client()
        server = PageServer(daemon.endpoint)
        server.wait_ready()
        context = browser.new_context(viewport={"width": 1280, "height": 800})
        context.add_init_script("localStorage.setItem('executive.tutorial.done', '1');")
        page = context.new_page()
        loaded = time.monotonic()
        page.goto(server.url)
        page.wait_for_function("window.executivePage && executivePage.frames.length > 0", timeout=10_000)
        first = time.monotonic() - loaded
        # generous: the 2 s target is measured by bench/gui.py on a quiet machine; here (a loaded CI run) the
        # check is that the image comes at all, in a time a person would still wait
        assert first <= 8.0, f"the first camera image took {first:.2f} s after loading the page (target: 2 s)"
        assert page.get_by_role("img", name="Robot camera").evaluate("img => img.naturalWidth") == 320
        still = _camera_png(page)

        page.get_by_role("textbox", name="Instruction").fill("move to right peg")
        page.get_by_role("button", name="Send", exact=True).click()
        page.wait_for_function("document.getElementById('running').textContent.includes('move to right peg')")
        seen = set()
        frames_before = page.evaluate("executivePage.frames.length")
        while page.evaluate("document.getElementById('running').textContent") != "nothing":
            seen.add(_camera_png(page))
            page.wait_for_timeout(150)
        frames_during = page.evaluate("executivePage.frames.length") - frames_before
        assert len(seen - {still}) >= 1, f"the camera image did not change while the robot moved ({len(seen)} seen)"
        assert frames_during >= 2, f"{frames_during} frames arrived while the robot moved"
        wait_log(page, lambda t: "move to right peg" in t and t.startswith("SUCCESS"))
        page.wait_for_timeout(600)  # the frame after the step
        arrived = _camera_png(page)
        count = page.evaluate("executivePage.frames.length")
        page.get_by_role("button", name="Look left").click()
        page.wait_for_function(f"executivePage.frames.length > {count}")
        # the first frame after the click may be one rendered before the pan (under a loaded CI run the
        # step's last frame came after the click, and the test failed once): wait for the picture to turn
        end = time.monotonic() + 15
        while _camera_png(page) == arrived and time.monotonic() < end:
            page.wait_for_timeout(200)
        assert _camera_png(page) != arrived, "look left did not change the camera image within 15 s"
        ages = page.evaluate("executivePage.frames.map(f => f.age)")
        assert max(ages) < 5.0, ages  # generous: frames are shown as they come, not queued (bench/gui.py measures)
        context.close()
    finally:
        if server is not None:
            server.close()
        daemon.close()


def test_two_pages_share_the_log_and_an_observer_is_refused(robot, browser):
    _daemon, server = robot
    teacher = new_page(browser, server.url)
    observer = new_page(browser, server.url)
    teacher.get_by_role("textbox", name="Instructor").fill("p42")
    teacher.get_by_role("button", name="Start demonstration").click()
    wait_log(teacher, lambda t: "started" in t)
    assert "SUCCESS" in send_and_wait(teacher, "move to", "blue disk")

    observer.get_by_role("textbox", name="Instructor").fill("p43")
    n = len(log_texts(observer))
    observer.get_by_role("button", name="pick up", exact=True).click()
    observer.get_by_role("group", name="Choices").get_by_role("button", name="blue disk", exact=True).click()
    observer.get_by_role("button", name="Send", exact=True).click()
    refusal = wait_log(observer, lambda t: t.startswith("REFUSED") and "pick up blue disk" in t, after=n)
    assert "p42" in refusal, refusal  # the reason names whose demonstration it is
    n = len(log_texts(observer))
    observer.get_by_role("button", name="Finished").click()
    assert "p42" in wait_log(observer, lambda t: t.startswith("REFUSED"), after=n)

    assert "SUCCESS" in send_and_wait(teacher, "pick up", "blue disk")
    teacher.get_by_role("button", name="Finished").click()
    wait_log(teacher, lambda t: "finished" in t)
    wait_log(observer, lambda t: "finished" in t)
    # the same robot log on both pages (the observer's own refusals are its own extra lines)
    shared = [t for t in log_texts(teacher)]
    seen_by_observer = [t for t in log_texts(observer) if not t.startswith("REFUSED")]
    assert shared == seen_by_observer
    assert any("pick up blue disk: success" in t for t in shared)
    assert not any("p43" in t for t in shared)  # nothing of the observer's got mixed into the record


def test_tutorial_on_first_visit_only(robot, browser):
    _daemon, server = robot
    context = browser.new_context(viewport={"width": 390, "height": 844})
    page = context.new_page()
    page.goto(server.url)
    tutorial = page.get_by_role("dialog", name="Tutorial")
    assert tutorial.is_visible()
    assert "step 1 of" in tutorial.inner_text()
    page.get_by_role("button", name="Next").click()
    assert "camera" in tutorial.inner_text().lower()
    page.screenshot(path=str(ARTEFACTS / "tutorial-phone.png"))
    page.get_by_role("button", name="Skip tutorial").click()
    assert not tutorial.is_visible()
    page.reload()
    page.get_by_role("button", name="Start demonstration").wait_for()
    page.wait_for_timeout(300)
    assert not page.get_by_role("dialog", name="Tutorial").is_visible()
    page.get_by_role("button", name="Tutorial", exact=True).click()  # re-opened on request
    assert page.get_by_role("dialog", name="Tutorial").is_visible()
    steps = []
    for _ in range(30):
        steps.append(page.locator("#tut-title").inner_text())
        if page.get_by_role("button", name="Close tutorial").count():
            break
        page.get_by_role("button", name="Next").click()
    assert any("skill" in s.lower() for s in steps), steps  # it teaches how to use learned skills
    page.get_by_role("button", name="Close tutorial").click()
    assert not page.get_by_role("dialog", name="Tutorial").is_visible()
    context.close()


def test_sound_cues_are_made_ready_before_the_first_ack(robot, browser):
    """With sound on, the page's AudioContext exists before any cue plays, and only one is made.

    Making the first AudioContext takes ~100 ms of the main thread in headless Chromium (the audio
    service starts); the page used to make it inside the first ack's handler, so the first
    instruction's ack entered the log that much later (bench/gui.py's max). Now it is made while the
    page is idle after loading."""
    _daemon, server = robot
    context = browser.new_context()
    context.add_init_script("""
      localStorage.setItem('executive.tutorial.done', '1');
      window.audioMade = [];
      const Real = window.AudioContext;
      window.AudioContext = function (...args) { audioMade.push(performance.now()); return new Real(...args); };
      window.firstAck = null;
      new MutationObserver(() => {
        if (firstAck === null && document.querySelector('#log li.ack')) firstAck = performance.now();
      }).observe(document, { childList: true, subtree: true });
    """)
    page = context.new_page()
    page.goto(server.url)
    assert page.get_by_role("switch", name="Sound on").get_attribute("aria-checked") == "true"
    page.wait_for_function("audioMade.length > 0", timeout=10_000)  # no cue has played yet
    assert "SUCCESS" in send_and_wait(page, "move to", "blue disk")
    made, first_ack = page.evaluate("[audioMade, firstAck]")
    assert first_ack is not None and len(made) == 1 and made[0] < first_ack, (made, first_ack)
    context.close()


def test_send_clears_the_box_once_answered_but_keeps_what_was_typed_meanwhile(robot, browser):
    """The box and the builder are tidied with the verdict (so the click itself draws nothing and the
    ack is shown sooner); what the person typed or chose after pressing Send must survive that."""
    _daemon, server = robot
    page = new_page(browser, server.url)
    page.wait_for_function("document.getElementById('conn').classList.contains('up')")
    box = page.get_by_role("textbox", name="Instruction")
    n = len(log_texts(page))
    box.fill("move to blue disk")
    box.press("Enter")
    wait_log(page, lambda t: t.startswith("SUCCESS") and "move to blue disk" in t, after=n)
    assert box.input_value() == ""
    # typed anew in the click's own task, i.e. before any verdict can have arrived
    n = len(log_texts(page))
    page.evaluate("""() => { const box = document.getElementById('instruction');
                             box.value = 'move to left peg'; document.getElementById('send').click();
                             box.value = 'pick up'; }""")
    wait_log(page, lambda t: t.startswith("SUCCESS") and "move to left peg" in t, after=n)
    assert box.input_value() == "pick up"
    # a verb chosen with the builder while a typed instruction is on its way stays chosen
    n = len(log_texts(page))
    box.fill("move to right peg")
    page.evaluate("""() => { document.getElementById('send').click();
                             document.querySelector('#verbs button[data-verb="move to"]').click(); }""")
    wait_log(page, lambda t: t.startswith("SUCCESS") and "move to right peg" in t, after=n)
    assert page.locator("#verbs button.chosen").all_inner_texts() == ["move to"]
    assert box.input_value() == ""
    page.context.close()


BOXES_JS = """() => {
  const out = [];
  const vw = document.documentElement.clientWidth;
  for (const el of document.querySelectorAll('button, input, select, img, h1, h2, h3, label, .panel, [role=log]')) {
    const r = el.getBoundingClientRect();
    const style = getComputedStyle(el);
    if (r.width === 0 || r.height === 0 || style.visibility === 'hidden' || el.closest('[hidden]')) continue;
    out.push({tag: el.tagName, id: el.id, text: (el.innerText || el.alt || '').slice(0, 40), x: r.left, y: r.top + scrollY,
              w: r.width, h: r.height, right: r.right, fixed: !!el.closest('.interrupts'),
              panel: el.classList.contains('panel'), scrollW: el.scrollWidth, clientW: el.clientWidth});
  }
  return {vw, docW: document.documentElement.scrollWidth, boxes: out};
}"""


def _overlap(a, b) -> bool:
    return a["x"] < b["x"] + b["w"] - 1 and b["x"] < a["x"] + a["w"] - 1 and a["y"] < b["y"] + b["h"] - 1 \
        and b["y"] < a["y"] + a["h"] - 1


@pytest.mark.parametrize("size", [(390, 844), (1280, 800)], ids=["phone", "desktop"])
def test_layout_has_no_overflow_or_overlap(robot, browser, size):
    _daemon, server = robot
    width, height = size
    page = new_page(browser, server.url, width=width, height=height)
    page.get_by_role("textbox", name="Instructor").fill("p44")
    page.get_by_role("button", name="Start demonstration").click()
    wait_log(page, lambda t: "started" in t)
    send_and_wait(page, "move to", "blue disk")
    page.get_by_role("button", name="put", exact=True).click()  # a verb chosen, its note shown
    page.wait_for_timeout(300)
    name = "phone" if width < 600 else "desktop"
    page.screenshot(path=str(ARTEFACTS / f"page-{name}.png"), full_page=True)
    page.screenshot(path=str(ARTEFACTS / f"page-{name}-viewport.png"))
    info = page.evaluate(BOXES_JS)
    assert info["docW"] <= info["vw"], f"the page scrolls sideways at {width} px ({info['docW']} > {info['vw']})"
    boxes = info["boxes"]
    for b in boxes:
        assert b["x"] >= -0.5 and b["right"] <= info["vw"] + 0.5, f"{b} sticks out of the {width} px viewport"
        if b["tag"] in ("BUTTON", "INPUT", "SELECT"):
            assert b["scrollW"] <= b["clientW"] + 1, f"text overflows {b}"
    controls = [b for b in boxes if b["tag"] in ("BUTTON", "INPUT", "SELECT", "IMG") and not b["fixed"]]
    for i, a in enumerate(controls):
        for b in controls[i + 1:]:
            assert not _overlap(a, b), f"{a} overlaps {b}"
    panels = [b for b in boxes if b["panel"]]
    for i, a in enumerate(panels):
        for b in panels[i + 1:]:
            assert not _overlap(a, b), f"panel {a['id'] or a['text']} overlaps {b['id'] or b['text']}"
    # the interrupt bar is on screen without scrolling, and covers nothing at the end of the page
    for label in ("Pause", "Resume", "Stop"):
        box = page.get_by_role("button", name=label, exact=True).bounding_box()
        assert box and 0 <= box["y"] and box["y"] + box["height"] <= height, f"{label} is not on screen: {box}"
    page.evaluate("window.scrollTo(0, document.body.scrollHeight)")
    bar = page.locator(".interrupts").bounding_box()
    last = page.locator(".panel").last.bounding_box()
    assert last["y"] + last["height"] <= bar["y"] + 1, "the interrupt bar hides the end of the page"
