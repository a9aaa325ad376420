"""The user cache folder, shared by every layer: converted meshes and rewritten models
(``scene``), and the verdicts of checkpoints that passed their check (``skills``)."""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["CACHE_ENV", "cache_dir", "write_atomically"]

CACHE_ENV = "MOSAIC_SPEC_CACHE_DIR"
"""Environment variable naming the cache folder (tests point it at a temporary folder)."""


def cache_dir() -> Path:
    """The user cache folder of converted meshes and rewritten models (created on use)."""
    named = os.environ.get(CACHE_ENV)
    if named:
        return Path(named).expanduser()
    xdg = os.environ.get("XDG_CACHE_HOME")
    base = Path(xdg).expanduser() if xdg else Path.home() / ".cache"
    return base / "mosaic-spec"


def write_atomically(path: Path, data: bytes) -> None:
    """Write via a temporary name and rename, so parallel workers never read half a file."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_bytes(data)
    tmp.replace(path)
