"""Running the real `executive` entry point from tests."""
import json
import os
import subprocess
import sys



def executive(*args, library=None, check=False, timeout=300, env=None):
    """Run the real `executive` console entry point in a subprocess."""
    cmd = [sys.executable, "-m", "executive"]
    if library is not None:
        cmd += ["--library", str(library)]
    cmd += [str(a) for a in args]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env={**os.environ, **(env or {})})
    if check and proc.returncode != 0:
        raise AssertionError(f"{cmd} exited {proc.returncode}: {proc.stderr}")
    return proc


def json_lines(text):
    return [json.loads(line) for line in text.splitlines() if line.strip()]
