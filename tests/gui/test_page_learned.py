"""Issue 9 acceptance 3 and 4: using what the robot learned, from the page (real daemon, real page server,
real headless Chromium). The library is taught the seed's 20 Hanoi study demonstrations and learned."""

from __future__ import annotations

import shutil
import subprocess
import sys

import pytest

from daemon_helpers import DaemonProcess
from executive.memory import Library
from executive.session.demo import correction_for
from executive.session.hanoi_codes import study_script_lines
from gui_helpers import ARTEFACTS, PageServer, log_texts, new_page, send_and_wait, wait_log

pytestmark = [pytest.mark.browser, pytest.mark.daemon, pytest.mark.slow]


@pytest.fixture(scope="module")
def taught(tmp_path_factory):
    lib = tmp_path_factory.mktemp("taught") / "lib"
    script = lib.parent / "study.jsonl"
    script.write_text("\n".join(study_script_lines()) + "\n")
    run = lambda *a: subprocess.run([sys.executable, "-m", "executive", "--library", str(lib), *a],  # noqa: E731
                                    check=True, capture_output=True, text=True, timeout=900)
    run("demonstrate", "hanoi", "--script", str(script))
    run("learn", "hanoi")
    return lib


@pytest.fixture
def copy_of(taught, tmp_path):
    lib = tmp_path / "lib"
    shutil.copytree(taught, lib)
    return lib


def _serve(lib, scenario):
    daemon = DaemonProcess(lib, scenario, speed=0.0)
    daemon.client()
    server = PageServer(daemon.endpoint)
    server.wait_ready()
    return daemon, server


def test_help_request_answered_by_a_click_reaches_the_goal(copy_of, browser):
    daemon, server = _serve(copy_of, "hanoi")
    try:
        page = new_page(browser, server.url)
        page.get_by_role("textbox", name="Instructor").fill("p45")
        # arrange the ambiguous LLM state with instructions outside a demonstration (not recorded)
        for words in (("move to", "blue disk"), ("pick up", "blue disk"), ("move to", "middle peg"),
                      ("put", "blue disk", "on", "middle peg")):
            assert "SUCCESS" in send_and_wait(page, *words)
        page.get_by_label("Run from").select_option("now")
        n = len(log_texts(page))
        page.get_by_role("button", name="Run task").click()
        asked = wait_log(page, lambda t: t.startswith("HELP"), after=n)
        assert "fetch_put(blue disk, left peg)" in asked and "fetch_put(green disk, right peg)" in asked
        help_box = page.get_by_role("group", name="Help options")
        assert sorted(help_box.get_by_role("button").all_inner_texts()) == [
            "fetch_put(blue disk, left peg)", "fetch_put(green disk, right peg)"]
        page.screenshot(path=str(ARTEFACTS / "help-desktop.png"), full_page=True)
        data = page.evaluate("executivePage.help.data")
        answer = correction_for(data)  # what a knowledgeable instructor picks, among every choice shown
        if not help_box.get_by_role("button", name=answer, exact=True).count():
            page.get_by_text("Other choices").click()
        page.get_by_role("button", name=answer, exact=True).click()
        done = wait_log(page, lambda t: t.startswith("DONE"), timeout=120, after=n)
        assert "success" in done and "goal reached" in done, done
        page.wait_for_function("document.getElementById('help-box').hidden")  # answered: the question is gone
    finally:
        server.close()
        daemon.close()
    runs = Library(copy_of).executions("hanoi")
    assert any(e["kind"] == "correction" and e["data"]["instructor"] == "p45" for r in runs for e in r.events)


def test_suggestion_during_table_setting_completes_the_subtask(copy_of, browser):
    daemon, server = _serve(copy_of, "table_setting")
    try:
        page = new_page(browser, server.url)
        skills = page.get_by_role("region", name="Learned skills")
        skills.get_by_text("fetch_put(").first.wait_for()  # learned in Hanoi, offered in another world
        assert skills.get_by_role("button", name="Rename fetch_put", exact=True).count() == 1
        page.get_by_role("textbox", name="Instructor").fill("t01")
        page.get_by_role("button", name="Start demonstration").click()
        wait_log(page, lambda t: "started" in t)
        assert "SUCCESS" in send_and_wait(page, "move to", "plate 1")
        assert "SUCCESS" in send_and_wait(page, "pick up", "plate 1")
        assert "SUCCESS" in send_and_wait(page, "move to", "placemat 1")
        offers = page.get_by_role("group", name="Suggestions")
        # offers start at the first instruction (`fetch_put(plate 1, ?)`); wait for the fully bound one
        offers.get_by_role("button", name="(plate 1, placemat 1)").first.wait_for(timeout=30_000)
        calls = offers.get_by_role("button").all_inner_texts()
        call = next(c for c in calls if c.endswith("(plate 1, placemat 1)"))
        page.screenshot(path=str(ARTEFACTS / "suggestion-desktop.png"), full_page=True)
        n = len(log_texts(page))
        offers.get_by_role("button", name=call, exact=True).click()
        wait_log(page, lambda t: t.startswith("SUCCESS") and call in t, after=n)
        page.wait_for_function("document.getElementById('running').textContent === 'nothing'")
        page.wait_for_function("[...document.querySelectorAll('#places li')].some(li => li.textContent.startsWith('placemat 1:')"
                               " && li.textContent.includes('plate 1'))")
        assert page.locator("#right-gripper").inner_text() == "empty" and page.locator("#left-gripper").inner_text() == "empty"
        page.get_by_role("button", name="Finished").click()
        wait_log(page, lambda t: "finished" in t, after=n)
    finally:
        server.close()
        daemon.close()
    record = [r for r in Library(copy_of).demonstrations("table_setting") if r.instructor == "t01"][0]
    assert [s.instruction for s in record.steps if s.parent] == ["put plate 1 on placemat 1"]
    from executive.session.learning import demonstrations
    # one plate set, then Finished: the goal is not reached, so it is learned from only when asked
    demo = [d for d in demonstrations(Library(copy_of), "table_setting", include_failed=True)
            if d["instructor"] == "t01"][0]
    assert [t for _, t in demo["steps"]] == ["move to plate 1", "pick up plate 1", "move to placemat 1", call, "done"]


def test_rename_a_learned_subtask_from_the_page(copy_of, browser):
    daemon, server = _serve(copy_of, "hanoi")
    try:
        page = new_page(browser, server.url, width=390, height=844)
        skills = page.get_by_role("region", name="Learned skills")
        skills.get_by_role("button", name="Rename fetch_put", exact=True).click()
        box = skills.get_by_role("textbox", name="New name for fetch_put")
        box.fill("move to B")  # not a name: refused with the reason, nothing renamed
        n = len(log_texts(page))
        skills.get_by_role("button", name="Save name").click()
        refusal = wait_log(page, lambda t: t.startswith("REFUSED"), after=n)
        assert "rename fetch_put" in refusal and "letters, digits and underscores" in refusal, refusal
        skills.get_by_role("button", name="Rename fetch_put", exact=True).click()
        skills.get_by_role("textbox", name="New name for fetch_put").fill("carry")
        skills.get_by_role("button", name="Save name").click()
        skills.get_by_role("button", name="Rename carry", exact=True).wait_for()
        assert skills.get_by_role("button", name="Rename fetch_put", exact=True).count() == 0
        wait_log(page, lambda t: "renamed fetch_put to carry" in t)
    finally:
        server.close()
        daemon.close()
    with Library(copy_of) as library:
        assert "carry" in library.diagram_names(kind="subtask")


def test_send_while_a_run_is_paused_corrects_it(copy_of, browser):
    """Found: Pause during an autonomous run, then an answer typed and sent: the page sent it as an
    instruction (it corrected only while the mode read "autonomous", and a paused run reads "paused"), so
    the daemon refused it ("the robot is running a task autonomously; send a correction ...")."""
    from playwright.sync_api import expect
    daemon, server = _serve(copy_of, "hanoi")
    try:
        page = new_page(browser, server.url, width=390, height=844)
        page.get_by_role("textbox", name="Instructor").fill("p46")
        for words in (("move to", "blue disk"), ("pick up", "blue disk"), ("move to", "middle peg"),
                      ("put", "blue disk", "on", "middle peg")):
            assert "SUCCESS" in send_and_wait(page, *words)
        page.get_by_label("Run from").select_option("now")
        n = len(log_texts(page))
        page.get_by_role("button", name="Run task").click()
        wait_log(page, lambda t: t.startswith("HELP"), after=n)
        expect(page.get_by_role("group", name="Help options")).to_be_in_viewport(timeout=30_000)  # on a phone too
        page.get_by_role("button", name="Pause", exact=True).click()
        expect(page.locator("#mode")).to_have_text("paused", timeout=30_000)
        n = len(log_texts(page))
        box = page.get_by_role("textbox", name="Instruction")
        box.fill("fetch_put(blue disk, left peg)")
        box.press("Enter")
        acked = wait_log(page, lambda t: "fetch_put(blue disk, left peg)" in t and (
            t.startswith("ACK") or t.startswith("REFUSED")), after=n)
        assert acked.startswith("ACK") and "correction" in acked, acked
        page.get_by_role("button", name="Stop", exact=True).click()
        wait_log(page, lambda t: t.startswith("DONE"), after=n)
    finally:
        server.close()
        daemon.close()
    runs = Library(copy_of).executions("hanoi")
    assert any(e["kind"] == "correction" and e["data"]["instructor"] == "p46" for r in runs for e in r.events)
