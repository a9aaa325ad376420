"""docs/robots.md: its Panda task validates and solves, its error example is what prints,
and `mosaic show --models` lists what it says."""

from __future__ import annotations

import json
import re
from importlib.metadata import PackageNotFoundError, distribution
from pathlib import Path

import pytest
from typer.testing import CliRunner

from mosaic_spec.cli import app
from mosaic_spec.scene.meshes import CACHE_ENV

from ..conftest import REPO

runner = CliRunner()
DOC = (REPO / "docs" / "robots.md").read_text()


def _has_robots_extra() -> bool:
    try:
        distribution("example-robot-data")
    except PackageNotFoundError:
        return False
    return True


needs_robots = pytest.mark.skipif(not _has_robots_extra(),
                                  reason="needs the robots extra (pip install '.[robots]')")


@pytest.fixture
def task(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv(CACHE_ENV, str(tmp_path / "cache"))
    block = next(b for b in re.findall(r"```yaml\n(.*?)```", DOC, re.S) if "mosaic: 1" in b)
    (tmp_path / ".mosaic-root").touch()
    (tmp_path / "tasks").mkdir()
    path = tmp_path / "tasks" / "my_panda_task.yaml"
    path.write_text(block)
    return path


def test_show_models_lists_the_shipped_robots() -> None:
    result = runner.invoke(app, ["show", "--models"])
    assert result.exit_code == 0, result.output
    assert re.search(r"^panda +7 arm \+ 2 jaw joints", result.output, re.M)
    assert re.search(r"^ur10e_gripper +6 arm \+ 2 jaw joints", result.output, re.M)


@needs_robots
@pytest.mark.slow
def test_the_docs_panda_task_validates_and_solves(task: Path, tmp_path: Path) -> None:
    result = runner.invoke(app, ["validate", str(task)])
    assert result.exit_code == 0, result.output
    plan = tmp_path / "plan.json"
    result = runner.invoke(app, ["solve", str(task), "--time-limit", "120", "--quiet",
                                 "--out", str(plan)])
    assert result.exit_code == 0, result.output
    written = json.loads(plan.read_text())
    assert written["robot"] == "my_panda"
    assert written["joints"][:2] == ["panda_joint1", "panda_joint2"]
    assert written["joints"][-2:] == ["panda_finger_joint1", "panda_finger_joint2"]
    assert all(len(q) == 9 for step in written["steps"] for q in step["trajectory"]["q"])
    result = runner.invoke(app, ["verify", str(plan)])
    assert result.exit_code == 0, result.output


@needs_robots
def test_the_docs_typo_example_is_what_validate_prints(task: Path) -> None:
    shown = re.search(r"\$ mosaic validate tasks/my_panda_task.yaml\n(.*?)\n", DOC).group(1)
    task.write_text(task.read_text().replace("panda_joint4,", "panda_joint_4,", 1))
    result = runner.invoke(app, ["validate", str(task)])
    assert result.exit_code == 1 and "Traceback" not in result.output
    line = result.output.splitlines()[0].replace(str(task), "tasks/my_panda_task.yaml")
    assert line.startswith(shown.removesuffix("..."))


def test_the_docs_directive_example_is_what_validate_prints() -> None:
    shown = re.search(r"\$ mosaic validate (tests/scene/broken/\S+)\n(.*?)\n", DOC)
    assert shown is not None
    path = REPO / shown.group(1)
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 1
    assert result.output.splitlines()[0].replace(str(path), shown.group(1)) == shown.group(2)
