import sys
from pathlib import Path

import pytest

# the real daemon as a process (DaemonProcess, free_endpoint) for the client commands' tests
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "daemon"))


@pytest.fixture(scope="session")
def taught(tmp_path_factory):
    """A library taught the 20 study demonstrations of section 6.1.4 and learned (hanoi + fetch_put)."""
    from cli_helpers import executive

    from executive.session.hanoi_codes import study_script_lines
    lib = tmp_path_factory.mktemp("taught") / "lib"
    script = lib.parent / "study.jsonl"
    script.write_text("\n".join(study_script_lines()) + "\n")
    executive("demonstrate", "hanoi", "--script", script, library=lib, check=True, timeout=600)
    executive("learn", "hanoi", library=lib, check=True)
    return lib
