"""A plan can be opened again as it was made: verify, replay and explain take the path
options solve took, say in one line when the task has changed since, and solve --graph
draws a task whose regions stand on fixtures only its directives add."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from mosaic_spec.cli import app

from ..conftest import REPO

runner = CliRunner()


@pytest.mark.slow
def test_a_plan_of_a_task_outside_its_root_reopens_and_knows_when_its_task_changed(
        tmp_path: Path):
    # The task extends a base outside its library root (so it needs --allow-outside), and
    # its region 'table_top' stands on the table the directives add.
    base = tmp_path / "base.yaml"
    base.write_text((REPO / "tests" / "data" / "drake_table.yaml").read_text())
    root = tmp_path / "lib"
    root.mkdir()
    (root / ".mosaic-root").write_text("")
    task = root / "task.yaml"
    task.write_text("extends: ../base.yaml\nname: reopened\n")
    plan, graph = tmp_path / "plan.json", tmp_path / "graph.png"
    solved = runner.invoke(app, ["solve", str(task), "--allow-outside", "--out", str(plan),
                                 "--graph", str(graph), "--time-limit", "60"])
    assert solved.exit_code == 0, solved.output
    # Not --quiet, and the output is no terminal (as in a CI log): the last progress frame
    # and the summary stay on lines of their own.
    lines = solved.output.splitlines()
    assert any(ln.startswith("best path") for ln in lines), solved.output
    assert not [ln for ln in lines if "best path" in ln and " ok" in ln], solved.output
    assert graph.stat().st_size > 0
    recorded = json.loads(plan.read_text())["task_files"]
    assert {Path(f).name for f in recorded} >= {"task.yaml", "base.yaml"}

    refused = runner.invoke(app, ["verify", str(plan)])
    assert refused.exit_code == 1 and "--allow-outside" in refused.output
    assert runner.invoke(app, ["verify", str(plan), "--allow-outside"]).exit_code == 0
    explained = runner.invoke(app, ["explain", str(plan), "--allow-outside", "--graph",
                                    str(tmp_path / "explain.png"), "--no-calls"])
    assert explained.exit_code == 0, explained.output

    # The start pose edited after the solve: said before anything is simulated.
    base.write_text(base.read_text().replace("[0.8, -0.331, 0.76]", "[0.8, -0.131, 0.76]"))
    for command in (["verify", str(plan), "--allow-outside"],
                    ["replay", str(plan), "--allow-outside", "-o", str(tmp_path / "p.html")]):
        changed = runner.invoke(app, command)
        assert changed.exit_code == 1
        lines = changed.output.strip().splitlines()
        assert len(lines) == 1 and "the task has changed since the plan was made" in lines[0]
        assert str(base) in lines[0] and "distance" not in lines[0]


@pytest.mark.parametrize(("text", "words"), [
    ('{"a": 1, "a": 2}', "not a mosaic-spec plan"),
    ('{"task": NaN}', "not JSON"),
    ("[" * 100_000, "not"),
    ("\xff\xfe{", "not UTF-8"),
])
def test_a_hostile_plan_file_is_one_line(tmp_path: Path, text: str, words: str):
    plan = tmp_path / "plan.json"
    plan.write_bytes(text.encode("latin-1"))
    for command in ("verify", "explain"):
        result = runner.invoke(app, [command, str(plan)])
        assert result.exit_code == 1, result.output
        lines = result.output.strip().splitlines()
        assert len(lines) == 1 and words in lines[0] and str(plan) in lines[0], result.output
