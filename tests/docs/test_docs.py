"""The examples in the docs run."""

from __future__ import annotations

import re
from pathlib import Path

from typer.testing import CliRunner

from mosaic_spec.cli import app

from ..conftest import REPO

runner = CliRunner()


def test_the_guides_complete_example_validates(tmp_path: Path):
    guide = (REPO / "docs" / "writing-tasks.md").read_text()
    block = next(b for b in re.findall(r"```yaml\n(.*?)```", guide, re.S) if "mosaic: 1" in b)
    (tmp_path / ".mosaic-root").touch()
    task = tmp_path / "my_first_task.yaml"
    task.write_text(block)
    result = runner.invoke(app, ["validate", str(task)])
    assert result.exit_code == 0, result.output
