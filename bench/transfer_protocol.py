"""Transfer risotto → table setting with a protocol-only instructor (issue 11, acceptance 5).

The instructor (studies/protocol_instructor.py) has its own plan and a Zenoh client to a real
daemon; it takes offers (`suggestions`), watches what the robot runs, and later calls watched
subtasks by name. Instructions are the daemon's count (a selection or a call is one).

    python bench/transfer_protocol.py
"""

from __future__ import annotations

import shutil
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests" / "daemon"))

from daemon_helpers import DaemonProcess  # noqa: E402
from executive.memory import Library  # noqa: E402
from studies import table_setting as ts  # noqa: E402
from studies import transfer  # noqa: E402
from studies.protocol_instructor import ProtocolInstructor  # noqa: E402


def teach(lib: Path, plan: list[str]):
    d = DaemonProcess(lib, "table_setting")
    try:
        t0 = time.perf_counter()
        out = ProtocolInstructor(d.client(), "t01", plan).teach("table_setting")
        return out, time.perf_counter() - t0
    finally:
        d.close()


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        base = Path(tmp)
        t0 = time.perf_counter()
        with Library(base / "risotto") as library:
            report = transfer.demonstrate_risotto(library)
        print(f"risotto library: {report.demonstrations} demonstrations, subtasks "
              f"{sorted(s.signature for s in report.policy.subtasks.values())} ({time.perf_counter() - t0:.0f} s)")
        print(f"{'style':<22} {'without':>7} {'with':>5} {'fewer':>6} {'offers taken':>12} {'calls':>5} {'declined':>8}"
              f" {'goal':>5} {'wall s':>7}")
        for style, script in ts.SCRIPTS.items():
            plan = script()
            shutil.rmtree(base / "with", ignore_errors=True)
            shutil.copytree(base / "risotto", base / "with")
            shutil.rmtree(base / "empty", ignore_errors=True)
            without, _ = teach(base / "empty", plan)
            with_lib, wall = teach(base / "with", plan)
            cut = 100.0 * (1 - with_lib.instructions / without.instructions)
            print(f"{style:<22} {without.instructions:>7} {with_lib.instructions:>5} {cut:>5.1f}% {len(with_lib.selected):>12}"
                  f" {len(with_lib.called):>5} {len(with_lib.declined):>8} {str(with_lib.goal_reached):>5} {wall:>7.1f}")


if __name__ == "__main__":
    main()
