"""Acceptance 4 of issue 14: the replay page steps through a risotto execution in headless Chromium.

Real parts: a risotto demonstration recorded in PyBullet, learned, executed autonomously, replayed with
`executive replay ID --out DIR`, and the written page driven by Debian's Chromium through Playwright
(file:// — the page needs no server and no network).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

from replay_helpers import executive

pytestmark = [pytest.mark.browser, pytest.mark.slow]



def shown(state: dict) -> dict:
    """A State as the page prints it (JavaScript's String(): true/false, numbers as digits)."""
    return {k: json.dumps(v) if isinstance(v, bool) else str(v) for k, v in state.items()}


@pytest.fixture(scope="module")
def page_dir(tmp_path_factory):
    sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
    from studies.risotto_instructors import script_lines

    tmp = tmp_path_factory.mktemp("risotto_replay")
    script = tmp / "risotto.jsonl"
    script.write_text(script_lines(1)[0] + "\n")
    lib = tmp / "lib"
    executive("demonstrate", "risotto", "--script", script, library=lib, check=True)
    executive("learn", "risotto", library=lib, check=True)
    run = json.loads(executive("execute", "risotto", "--json", library=lib, check=True).stdout)
    assert run["goal_reached"]
    out = tmp / "replay"
    proc = executive("replay", "exec-000001", "--out", out, "--width", 200, "--height", 150, "--json", library=lib)
    assert proc.returncode == 0, proc.stderr
    doc = json.loads(proc.stdout)
    assert doc["matches"]
    return out, run, doc


def test_the_page_steps_forward_and_back(page_dir, browser):
    out, run, doc = page_dir
    n = len(run["steps"])
    page = browser.new_page()
    try:
        errors = []
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto((out / "index.html").as_uri())
        assert "exec-000001" in page.text_content("#title") and "risotto" in page.text_content("#title")
        assert page.text_content("#where") == f"step 1 of {n}"
        assert run["steps"][0]["instruction"] in page.text_content("#step")

        def state_table() -> dict:
            rows = page.query_selector_all("#state tbody tr")
            return {r.query_selector_all("td")[0].text_content(): r.query_selector_all("td")[1].text_content()
                    for r in rows}

        assert state_table() == shown(doc["frames"][0]["state"])
        for _ in range(3):
            page.click("#next")
        assert page.text_content("#where") == f"step 4 of {n}"
        assert run["steps"][3]["instruction"] in page.text_content("#step")
        assert state_table() == shown(doc["frames"][3]["state"])
        assert page.query_selector_all("#state tr.changed"), "what the last step changed is highlighted"
        page.click("#prev")
        assert page.text_content("#where") == f"step 3 of {n}"
        page.keyboard.press("ArrowRight")
        page.keyboard.press("ArrowRight")
        assert page.text_content("#where") == f"step 5 of {n}"
        page.click("#last")
        assert page.text_content("#where") == f"end (after step {n})"
        assert "the end" in page.text_content("#step")
        assert state_table() == shown(doc["frames"][-1]["state"])
        # the pictures shown are this frame's and they loaded
        for view in ("camera", "top"):
            src = page.get_attribute(f"#{view}", "src")
            assert src == doc["frames"][-1]["pictures"][view]
            assert page.evaluate(f"document.getElementById('{view}').naturalWidth") == 200
        assert "restored world = recorded State" in page.text_content("#check")
        page.keyboard.press("Home")
        assert page.text_content("#where") == f"step 1 of {n}"
        assert page.text_content("#cmd") == 'executive correct-at exec-000001 1 "INSTRUCTION"'
        # a link to one step opens there
        page.goto((out / "index.html").as_uri() + "#40")
        assert page.text_content("#where") == f"step 40 of {n}"
        assert errors == []
    finally:
        page.close()
