"""What the example packages' tests share: installing an example as a user would, and
the CLI run in a fresh process with it on the path."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

from ..conftest import REPO


def install_example(example: Path, work: Path) -> Path:
    """``example`` installed into ``work/site`` from a copy of its source (pip builds in the
    source folder, and the checkout stays clean); the site folder."""
    source = work / "src"
    shutil.copytree(example, source, ignore=shutil.ignore_patterns("build", "*.egg-info"))
    done = subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps",
                           "--no-build-isolation", "--no-index", "--target",
                           str(work / "site"), str(source)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return work / "site"


def mosaic(site: Path | None, *args: str, cwd: Path = REPO) -> subprocess.CompletedProcess[str]:
    """The CLI in a fresh process, with the example installed in ``site`` if given (the
    checkout under test first, so that an installed mosaic-spec is not the one run)."""
    path = [str(REPO)] if site is None else [str(site), str(REPO)]
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(path), "NO_COLOR": "1",
           "COLUMNS": "200"}
    return subprocess.run([sys.executable, "-m", "mosaic_spec.cli", *args], capture_output=True,
                          text=True, env=env, cwd=cwd, timeout=600)
