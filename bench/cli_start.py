"""How long the command line takes to start, next to `python -c pass` measured in the same run.

Issue 15 item 4: a `pause` typed while the robot moves must arrive before the move has ended, so
`--help` and the Zenoh clients should start in < 0.3 s. Rows: the interpreter alone, `executive
--help`, each client's `--help`, and the clients doing their job against a real daemon (connect,
send, verdict): `interrupt resume` (refused: nothing paused — the round trip is the point) and
`watch --count 0 --no-state` killed after its first line is not timed (it never ends); instead
`correct --no-wait` (refused: no run). Median and min of N runs each, wall clock.

    python bench/cli_start.py [--runs N]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "daemon"))


def timed(cmd: list[str], runs: int, env: dict) -> tuple[float, float, bool]:
    times, pybullet = [], False
    for _ in range(runs):
        t0 = time.perf_counter()
        proc = subprocess.run(cmd, capture_output=True, text=True, env=env)
        times.append(time.perf_counter() - t0)
        pybullet = pybullet or "pybullet" in proc.stdout + proc.stderr
    return statistics.median(times), min(times), pybullet


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=5)
    args = ap.parse_args()
    env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    exe = [sys.executable, "-m", "executive"]
    rows = [("python -c pass", [sys.executable, "-c", "pass"]),
            ("python -c 'import pybullet'", [sys.executable, "-c", "import pybullet"]),
            ("executive --help", exe + ["--help"])]
    rows += [(f"executive {c} --help", exe + [c, "--help"]) for c in ("teach", "correct", "interrupt", "watch")]
    from daemon_helpers import DaemonProcess
    with tempfile.TemporaryDirectory() as tmp:
        daemon = DaemonProcess(Path(tmp) / "lib")
        try:
            daemon.client(60)  # up and serving
            ep = daemon.endpoint
            rows += [("executive interrupt resume (round trip)", exe + ["interrupt", "resume", "--connect", ep]),
                     ("executive correct --no-wait (round trip)", exe + ["correct", "move to red disk", "--no-wait",
                                                                         "--connect", ep])]
            results = [(name, *timed(cmd, args.runs, env)) for name, cmd in rows]
        finally:
            daemon.close()
    base = results[0][1]
    print(f"{'command':<44} {'median s':>9} {'min s':>7} {'- python':>9}  pybullet banner")
    for name, med, low, banner in results:
        print(f"{name:<44} {med:9.3f} {low:7.3f} {med - base:9.3f}  {'yes' if banner else 'no'}")
    print(f"(runs={args.runs}; target: --help and clients < 0.3 s; load average {os.getloadavg()[0]:.1f})")


if __name__ == "__main__":
    main()
