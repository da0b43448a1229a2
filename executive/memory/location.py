"""Where the library lives when the CLI is not told (`--library DIR` wins over both of these)."""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path


def default_directory(env: Mapping[str, str] | None = None) -> Path:
    """`EXECUTIVE_LIBRARY`, else `$XDG_DATA_HOME/executive`, else `~/.local/share/executive` (PROTOCOL.md)."""
    env = os.environ if env is None else env
    if env.get("EXECUTIVE_LIBRARY"):
        return Path(env["EXECUTIVE_LIBRARY"]).expanduser()
    base = env.get("XDG_DATA_HOME") or str(Path.home() / ".local" / "share")
    return Path(base).expanduser() / "executive"
