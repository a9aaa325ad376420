"""The files a task was read from, by content hash, so that a plan can tell when its task
has changed since the plan was made (``mosaic verify``, ``replay``)."""

from __future__ import annotations

import contextlib
import hashlib
from pathlib import Path

from mosaic_spec.errors import SpecError
from mosaic_spec.spec.loader import LoadedTask

__all__ = ["changed_files", "task_file_hashes"]


def _digest(path: Path) -> str | None:
    try:
        return hashlib.sha256(path.read_bytes()).hexdigest()
    except OSError:
        return None


def task_file_hashes(loaded: LoadedTask) -> dict[str, str]:
    """The sha256 of every file a loaded task took a value from: the task, what it extends,
    its library (and the library's bases), and a ``scene.directives`` file it names.

    Args:
        loaded: The task.

    Returns:
        Absolute path -> hex digest, in sorted order.
    """
    files = {loc.file for loc in loaded.source_map.values.values() if loc.file}
    if loaded.library_map is not None:
        files |= {loc.file for loc in loaded.library_map.values.values() if loc.file}
    files.add(str(loaded.source))
    named = loaded.task.scene.directives
    if isinstance(named, str) and not named.startswith("package://"):
        with contextlib.suppress(SpecError):  # validate says why; nothing to record
            files.add(str(loaded.resolve(named.removeprefix("file://"),
                                         key_path=("scene", "directives"))))
    hashes = {}
    for file in sorted(files):
        digest = _digest(Path(file))
        if digest is not None:
            hashes[str(Path(file).resolve())] = digest
    return hashes


def changed_files(recorded: dict[str, str]) -> list[str]:
    """The recorded files whose content differs now (or that are gone), in order."""
    return [file for file, digest in sorted(recorded.items()) if _digest(Path(file)) != digest]
