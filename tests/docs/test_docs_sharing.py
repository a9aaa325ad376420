"""docs/sharing-libraries.md runs: its files are written, its commands succeed (or exit 1
where the block says so), with one-line errors and no traceback."""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from mosaic_spec.cli import app

from ..conftest import REPO

pytestmark = pytest.mark.slow
DOC = REPO / "docs" / "sharing-libraries.md"
runner = CliRunner()
BLOCK = re.compile(r"^```(\w+)([^\n]*)\n(.*?)^```", re.S | re.M)


def test_the_sharing_page_runs(tmp_path: Path, monkeypatch: pytest.MonkeyPatch):
    # The commands run in this process (a fresh interpreter per command took most of this
    # test's time), but for the one that must fail: its one located line is read from a
    # fresh process with colour forced, as a CI log gets it.
    monkeypatch.chdir(tmp_path)
    text = DOC.read_text(encoding="utf-8")
    ran = refused = 0
    for kind, info, body in BLOCK.findall(text):
        target = re.search(r"file=(\S+)", info)
        if target:
            path = tmp_path / target.group(1)
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(body, encoding="utf-8")
            continue
        if kind != "console":
            continue
        expected = 1 if "# exits 1" in body else 0
        for line in body.splitlines():
            if not line.startswith("$ mosaic "):
                continue
            args = shlex.split(line.removeprefix("$ mosaic "))
            if expected:
                _check_the_located_error(line, args, tmp_path)
                refused += 1
            else:
                done = runner.invoke(app, args)
                assert done.exit_code == 0, f"{line}\n{done.stdout}\n{done.stderr}"
                assert done.exception is None or isinstance(done.exception, SystemExit), (
                    line, done.exception)
                assert "Traceback" not in done.stderr, line
            ran += 1
    assert ran >= 9 and refused == 1
    assert (tmp_path / "plan.json").is_file()
    assert (tmp_path / "my-tasks" / "pyproject.toml").is_file()


def _check_the_located_error(line: str, args: list[str], tmp_path: Path) -> None:
    done = subprocess.run([sys.executable, "-m", "mosaic_spec.cli", *args], cwd=tmp_path,
                          capture_output=True, text=True, timeout=600,
                          env={**os.environ, "FORCE_COLOR": "1"})
    assert done.returncode == 1, f"{line}\n{done.stdout}\n{done.stderr}"
    assert "Traceback" not in done.stderr, line
    problems = [ln for ln in done.stderr.splitlines() if not ln.endswith("invalid")]
    assert len(problems) == 1, done.stderr
    where = f"{tmp_path / 'broken' / 'task.yaml'}:1:10: "
    assert problems[0].startswith(where), problems[0]
    assert "did you mean 'pkg:mosaic-tabletop-extras/tasks/side_pick.yaml'?" in problems[0]
