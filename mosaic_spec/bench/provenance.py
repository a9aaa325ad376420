"""Where a sweep's row comes from: the task's path as another machine can find it, and the
commit of the code that ran it.

A row of ``raw.jsonl`` is read on other machines and in other checkouts (the results page
is built from it), so an absolute path of the machine that ran it says nothing there. The
task's path is written relative to the git work tree that holds it, which is what a clone
of that repository reproduces; a task outside any repository keeps its absolute path.
"""

from __future__ import annotations

import functools
import subprocess
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import mosaic_spec

__all__ = ["code_commit", "task_location"]


def _git(cwd: Path, *args: str) -> str | None:
    """One line of git's answer in ``cwd``, or None when git or the repository is missing."""
    try:
        done = subprocess.run(["git", *args], cwd=cwd, capture_output=True, text=True,
                              timeout=10, check=False)
    except (OSError, subprocess.SubprocessError):
        return None
    answer = done.stdout.strip()
    return answer if done.returncode == 0 and answer else None


@functools.lru_cache(maxsize=64)
def _work_tree(folder: Path) -> Path | None:
    top = _git(folder, "rev-parse", "--show-toplevel")
    return Path(top).resolve() if top else None


def task_location(path: str | Path) -> str:
    """``path`` relative to the root of the git work tree that holds it (``tasks/a.yaml``),
    or absolute when no repository holds it."""
    task = Path(path).resolve()
    root = _work_tree(task.parent) if task.parent.is_dir() else None
    if root is not None:
        try:
            return task.relative_to(root).as_posix()
        except ValueError:
            pass
    return str(task)


@functools.lru_cache(maxsize=1)
def code_commit() -> str:
    """The short commit of the mosaic-spec checkout that runs (``bb0f385``, with ``+dirty``
    when its tracked files have changes), or the installed version when it is no checkout."""
    package = Path(mosaic_spec.__file__).resolve().parent
    commit = _git(package, "rev-parse", "--short", "HEAD")
    if commit is None:
        try:
            return f"mosaic-spec {version('mosaic-spec')}"
        except PackageNotFoundError:
            return "unknown"
    dirty = _git(package, "status", "--porcelain", "--untracked-files=no", "--", ".")
    return commit + ("+dirty" if dirty else "")
