"""Issue 11 acceptance 5: transfer risotto → table setting with an instructor that uses only what
the protocol shows (studies/protocol_instructor.py): its own plan, `suggestions`, the feedback of
what the robot ran. Each accepted offer and each call counts as one instruction (the daemon's count)."""

import shutil

import pytest

from executive.memory import Library
from studies import table_setting as ts
from studies import transfer
from studies.protocol_instructor import ProtocolInstructor

from daemon_helpers import DaemonProcess, control, instruct

pytestmark = [pytest.mark.daemon, pytest.mark.slow]


@pytest.fixture(scope="module")
def risotto_library(tmp_path_factory):
    lib = tmp_path_factory.mktemp("risotto") / "lib"
    with Library(lib) as library:
        transfer.demonstrate_risotto(library)
    return lib


def teach(lib, plan):
    d = DaemonProcess(lib, "table_setting")
    try:
        return ProtocolInstructor(d.client(), "t01", plan).teach("table_setting")
    finally:
        d.close()


def test_the_risotto_library_saves_a_protocol_only_instructor_30_percent(risotto_library, tmp_path):
    plan = ts.SCRIPTS["all of a kind first"]()
    without = teach(tmp_path / "empty", plan)
    shutil.copytree(risotto_library, tmp_path / "with")
    with_library = teach(tmp_path / "with", plan)
    assert without.goal_reached and with_library.goal_reached
    assert without.instructions == len(plan)
    assert with_library.selected, "no offer was taken: the robot offered nothing that fits the plan"
    assert with_library.called  # what it watched once, it then asked for by name
    saved = 1 - with_library.instructions / without.instructions
    assert saved >= 0.30, (without.instructions, with_library.instructions, with_library)


def test_a_subtask_whose_next_step_makes_no_sense_here_is_refused_and_the_daemon_lives_on(risotto_library, tmp_path):
    """Learned in risotto, `fetch(refrigerator)` would next 'pick up refrigerator', which is no
    instruction in table setting (a fixture). The daemon used to die of that LanguageError."""
    shutil.copytree(risotto_library, tmp_path / "lib")
    d = DaemonProcess(tmp_path / "lib", "table_setting")
    try:
        c = d.client()
        assert control(c, "start", "table_setting", "t02")["ok"]
        assert instruct(c, "move to refrigerator", "t02")[1][-1]["kind"] == "success"
        v = c.demonstration("select", name="fetch(refrigerator)", timeout=30)
        assert not v["ok"] and "pick up refrigerator" in v["error"], v
        verdict, msgs = instruct(c, "open refrigerator", "t02")
        assert verdict["ok"] and msgs[-1]["kind"] == "success"  # still serving
        assert control(c, "abort")["ok"]
        assert d.proc.poll() is None
    finally:
        d.close()
