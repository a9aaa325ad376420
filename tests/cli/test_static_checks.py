"""``solve``, ``bench`` and ``skills bench`` refuse what ``validate`` refuses, before a skill runs.

A misspelt object or fixture in a skill's params used to reach the skill, which died
with a raw ``KeyError``; now each command answers with validate's located did-you-mean
line and exit 1, within seconds, whatever the planner would have done.
"""

from __future__ import annotations

import re
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from mosaic_spec.cli import app

from ..conftest import REPO

BROKEN = REPO / "tests" / "scene" / "broken"
runner = CliRunner()

COMMANDS = {
    "solve": lambda task, out: ["solve", str(task), "--quiet", "--out", str(out / "p.json")],
    "bench": lambda task, out: ["bench", str(task), "--planners", "mosaic", "--trials", "1",
                                "--out", str(out / "bench")],
    "skills bench": lambda task, out: ["skills", "bench", str(task), "--samples", "1"],
}


@pytest.mark.parametrize("command", sorted(COMMANDS))
@pytest.mark.parametrize(("name", "misspelt", "meant"), [
    ("skill_object_misspelt.yaml", "plat", "plate"),
    ("skill_fixture_unknown.yaml", "tabel", "table"),
])
def test_a_misspelt_scene_name_is_refused_in_one_located_line(tmp_path: Path, command: str,
                                                              name: str, misspelt: str,
                                                              meant: str):
    task = BROKEN / name
    t0 = time.perf_counter()
    result = runner.invoke(app, COMMANDS[command](task, tmp_path))
    elapsed = time.perf_counter() - t0
    assert result.exit_code == 1, result.output
    assert "Traceback" not in result.output and "KeyError" not in result.output
    lines = [ln for ln in result.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, result.stderr
    assert re.match(rf"^{re.escape(str(task))}:8:\d+: .*'{misspelt}'; did you mean "
                    rf"'{meant}'\?", lines[0]), lines[0]
    assert elapsed < 60, f"{command} took {elapsed:.0f} s to refuse the task"
    assert not (tmp_path / "p.json").exists() and not (tmp_path / "bench" / "raw.jsonl").exists()


def test_a_library_checked_on_its_own_says_what_needs_no_task(tmp_path: Path):
    from mosaic_spec.validation import validate_file

    (tmp_path / ".mosaic-root").write_text("")
    (tmp_path / "push_policy.pt").write_text("")
    library = tmp_path / "lib.yaml"
    library.write_text("""\
library: mine
skills:
  pick: {type: edge_pik, roles: [generator]}
  push: {type: push, roles: [connector], params: {checkpoint: push_polcy.pt}}
  ticks: {type: push, roles: [connector], params: {max_ticks: 5.5}}
  far: {type: push, roles: [connector], params: {checkpoint: ../../outside.pt}}
  off: {type: push, roles: [connector], enabled: false, params: {checkpoint: none.pt}}
""")
    report = validate_file(library)
    assert report.kind == "library"
    found = {(i.location.line if i.location else 0, i.code) for i in report.issues}
    assert found == {(3, "unknown_skill_type"), (4, "file_not_found"), (5, "wrong_type"),
                     (6, "path_outside_root")}, [str(i) for i in report.issues]
    assert any("did you mean 'push_policy.pt'?" in i.message for i in report.issues)
