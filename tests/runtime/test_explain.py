"""``mosaic explain``: a plan file's trace sorted by what its calls were spent on, and the
top view of where they went. Plans come from MOSAIC on the fake line world (no Drake)."""

from __future__ import annotations

import json
import re
import shlex
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from mosaic_spec.cli import app
from mosaic_spec.planners.base import Budget
from mosaic_spec.planners.mosaic import Mosaic, MosaicOptions, OracleConfig
from mosaic_spec.planners.trace import Spend
from mosaic_spec.runtime.plan_file import plan_file_from

from ..conftest import REPO, TASKS
from ..planners.fakes import FakeEvaluator

runner = CliRunner()


def write_fake_plan(folder: Path, seed: int = 0,
                    options: MosaicOptions | None = None) -> tuple[Path, int]:
    """A plan file of a fake MOSAIC solve, for the shipped scenario (a); its call count."""
    evaluator = FakeEvaluator()
    result = Mosaic(options or MosaicOptions()).solve(evaluator.problem, evaluator,
                                           Budget(30.0, max_evaluations=300),
                                           np.random.default_rng(seed))
    plan = plan_file_from(result, task_path=TASKS / "plate_transport.yaml",
                          task_name="plate_transport", planner="mosaic", seed=seed,
                          relative_to=folder)
    path = folder / "plan.json"
    path.write_text(plan.model_dump_json(), encoding="utf-8")
    return path, result.stats.evaluations


@pytest.mark.parametrize("seed", range(4))
def test_the_printed_kinds_add_up_to_the_call_count(tmp_path: Path, seed: int):
    path, evaluations = write_fake_plan(tmp_path, seed)
    result = runner.invoke(app, ["explain", str(path), "--no-calls"])
    assert result.exit_code == 0, result.output
    header, *rows = result.output.splitlines()
    assert f"{evaluations} calls" in header
    counts = [int(re.search(r"\s(\d+)\s+\d+\.\d s", row).group(1)) for row in rows]
    assert sum(counts) == evaluations
    assert rows[0].startswith(f"  {Spend.ON_PATH}") and counts[0] == 3


def test_json_counts_every_call_once(tmp_path: Path):
    path, evaluations = write_fake_plan(tmp_path)
    result = runner.invoke(app, ["explain", str(path), "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    indices = [i for kind in data["kinds"].values() for i in kind["calls"]]
    assert sorted(indices) == list(range(evaluations)) and data["untraced"] == 0


def test_the_calls_off_the_path_are_listed_under_their_kind(tmp_path: Path):
    # The paper's pairing, which spends calls out of islands the start does not reach.
    paper = MosaicOptions(oracle=OracleConfig.paper())
    path, _ = write_fake_plan(tmp_path, options=paper)
    result = runner.invoke(app, ["explain", str(path)])
    assert result.exit_code == 0, result.output
    assert f"{Spend.UNREACHED_SOURCE} (" in result.output
    assert re.search(r"#\d+ +transport +connect +n\d+ -> goal", result.output)


def test_graph_draws_the_top_view(tmp_path: Path):
    path, _ = write_fake_plan(tmp_path)
    png = tmp_path / "calls.png"
    result = runner.invoke(app, ["explain", str(path), "--graph", str(png), "--no-calls"])
    assert result.exit_code == 0, result.output
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_plan_without_a_trace_is_one_located_line(tmp_path: Path):
    path, _ = write_fake_plan(tmp_path)
    data = json.loads(path.read_text())
    data["trace"] = []
    path.write_text(json.dumps(data))
    result = runner.invoke(app, ["explain", str(path)])
    assert result.exit_code == 1
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"{path}: the plan has no call trace")
    assert "Traceback" not in result.output


def test_the_guides_explain_example_runs(tmp_path: Path, monkeypatch: pytest.MonkeyPatch):
    guide = (REPO / "docs" / "writing-tasks.md").read_text()
    section = guide.split("## Where the calls went", 1)[1].split("\n## ", 1)[0]
    lines = [ln for block in re.findall(r"```console\n(.*?)```", section, re.S)
             for ln in block.splitlines() if ln.startswith("$ mosaic explain")]
    assert lines
    write_fake_plan(tmp_path)
    monkeypatch.chdir(tmp_path)
    for line in lines:
        result = runner.invoke(app, shlex.split(line.removeprefix("$ mosaic ")))
        assert result.exit_code == 0, result.output
    assert (tmp_path / "calls.png").is_file()
