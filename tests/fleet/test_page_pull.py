"""Issue 16 item 1: the teaching page's fleet panel and pull button, and the Finished keywords field, with
real parts: a router, two daemons behind it (`executive run --connect`), the page server of robot B
(`executive gui --robot pr2b --connect ROUTER`) and Debian's headless Chromium.

Robot A (`pr2a`) holds a library taught the 20 Hanoi study demonstrations (the root conftest's `taught`:
hanoi and its subtask fetch_put); robot B (`pr2b`) starts empty. The instructor on B's page sees A's
skills with their provenance and pulls one with a button; the page says what was stored, or why not.
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

import pytest

from executive.memory import Library
from fleet_helpers import RobotProcess, Router

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "gui"))
from gui_helpers import ARTEFACTS, PageServer, log_texts, new_page, wait_log  # noqa: E402

pytestmark = [pytest.mark.browser, pytest.mark.daemon, pytest.mark.slow]


@pytest.fixture
def two_robots(taught, tmp_path):
    lib_a, lib_b = tmp_path / "a", tmp_path / "b"
    shutil.copytree(taught, lib_a)
    router = Router()
    a = RobotProcess(router, "pr2a", "hanoi", lib_a)
    b = RobotProcess(router, "pr2b", "hanoi", lib_b)
    server = None
    try:
        for name in ("pr2a", "pr2b"):
            router.client(name).close()
        server = PageServer(router.endpoint, robot="pr2b")
        server.wait_ready()
        yield {"router": router, "a": a, "b": b, "server": server, "lib_a": lib_a, "lib_b": lib_b}
    finally:
        if server is not None:
            server.close()
        a.close()
        b.close()
        router.close()


def _result(page) -> str:
    return page.get_by_role("status", name="Pull result").inner_text()


def test_an_instructor_pulls_another_robots_skill_from_the_page_and_sees_where_it_came_from(two_robots, browser):
    page = new_page(browser, two_robots["server"].url)
    panel = page.get_by_role("list", name="Other robots' skills")
    pull = page.get_by_role("button", name="Pull fetch_put from pr2a", exact=True)
    pull.wait_for(timeout=90_000)
    row = panel.get_by_role("listitem").filter(has=pull)
    with Library(two_robots["lib_a"]) as a:
        version = a.diagram_versions("fetch_put")[-1]["version"]
    assert "from pr2a" in row.inner_text() and "learned in hanoi" in row.inner_text() and f"v{version}" in row.inner_text()
    assert page.get_by_role("button", name="Pull hanoi from pr2a", exact=True).count() == 1  # tasks too

    n = len(log_texts(page))
    pull.click()
    page.wait_for_function("() => document.getElementById('fleet-result').textContent.startsWith('Pulled')",
                           timeout=60_000)
    said = _result(page)
    assert said.startswith("Pulled subtask fetch_put (from pr2a, learned in hanoi") and f"v{version}" in said, said
    assert "into this robot's library as subtask fetch_put v1" in said, said
    wait_log(page, lambda t: "pulled pr2a's subtask fetch_put" in t, after=n)  # every watcher is told
    # this robot's own library panel lists it now, with its provenance
    mine = page.get_by_role("heading", name="Learned skills").locator("xpath=..").get_by_role("listitem")
    mine.filter(has_text="fetch_put").first.wait_for(timeout=60_000)
    assert "from pr2a" in mine.filter(has_text="fetch_put").first.inner_text()
    page.screenshot(path=str(ARTEFACTS / "fleet-pull.png"), full_page=True)
    with Library(two_robots["lib_b"]) as b:
        (entry,) = b.diagram_versions("fetch_put")
    assert entry["meta"]["origin"]["robot"] == "pr2a" and entry["meta"]["origin"]["version"] == version

    pull.click()  # twice: nothing duplicated, and the page says so
    page.wait_for_function("() => document.getElementById('fleet-result').textContent.startsWith('Already')",
                           timeout=60_000)
    assert "nothing stored" in _result(page)
    with Library(two_robots["lib_b"]) as b:
        assert len(b.diagram_versions("fetch_put")) == 1

    two_robots["a"].kill()  # the list still shows A's skills until its next refresh: pulling now fails, clearly
    page.get_by_role("button", name="Pull hanoi from pr2a", exact=True).click()
    page.wait_for_function("() => document.getElementById('fleet-result').textContent.includes('failed')",
                           timeout=60_000)
    said = _result(page)
    assert said.startswith("Pull of hanoi from pr2a failed: ") and "did not answer" in said, said
    with Library(two_robots["lib_b"]) as b:
        assert "hanoi" not in b.diagram_names()
    page.get_by_role("button", name="Refresh other robots' skills").click()
    page.get_by_role("button", name="Pull hanoi from pr2a", exact=True).wait_for(state="detached", timeout=60_000)


def test_finished_sends_the_keywords_field_and_a_bad_one_is_refused_with_the_rule(two_robots, browser):
    page = new_page(browser, two_robots["server"].url)
    page.get_by_role("textbox", name="Instructor").fill("p31")
    page.get_by_role("button", name="Start demonstration").click()
    page.wait_for_function("() => !document.getElementById('finish').disabled", timeout=60_000)
    box = page.get_by_role("textbox", name="Instruction")
    for text in ("move to blue disk", "pick up blue disk"):
        n = len(log_texts(page))
        box.fill(text)
        page.get_by_role("button", name="Send", exact=True).click()
        wait_log(page, lambda t: text in t and t.startswith("SUCCESS"), after=n)
    keywords = page.get_by_role("textbox", name="Keywords")
    n = len(log_texts(page))
    keywords.fill("stacking, " + "x" * 41)
    page.get_by_role("button", name="Finished").click()
    refused = wait_log(page, lambda t: "finish the demonstration" in t, after=n)
    assert "keyword 2" in refused and "at most 40" in refused, refused
    assert not page.get_by_role("button", name="Finished").is_disabled()  # still in progress
    n = len(log_texts(page))
    keywords.fill("stacking, Towers , stacking")
    page.get_by_role("button", name="Finished").click()
    wait_log(page, lambda t: "finished" in t and t.startswith("SUCCESS"), after=n)
    with Library(two_robots["lib_b"]) as b:
        (record,) = b.demonstrations("hanoi")
    assert record.info.complete and record.info.summary["keywords"] == ["stacking", "Towers"]
    assert record.info.instructor == "p31"
