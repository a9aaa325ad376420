"""Values whose unit is likely wrong are warned about at their line, and still pass."""

from __future__ import annotations

from pathlib import Path

from typer.testing import CliRunner

from mosaic_spec.cli import app
from mosaic_spec.validation import validate_file

from ..conftest import REPO, TASKS


def test_a_size_in_cm_a_mass_in_grams_and_radians_under_deg_are_warned_at_their_lines(
        tmp_path: Path):
    (tmp_path / ".mosaic-root").write_text("")
    (tmp_path / "base.yaml").write_text((REPO / "tests/scene/broken/base.yaml").read_text())
    task = tmp_path / "task.yaml"
    task.write_text("""\
extends: base.yaml
name: units
scene:
  objects:
    plate:
      cylinder: {radius: 12, length: 0.02}
      mass: 300
      pose: {xyz: [0.75, 0.05, 0.76], rpy_deg: [0, 0, 1.57]}
""")
    report = validate_file(task, scene_checks=False)
    assert report.ok, [str(i) for i in report.issues]
    lines = [str(w) for w in report.warnings]
    assert [w.code for w in report.warnings] == ["implausible_size", "implausible_mass",
                                                 "radians_in_deg"], lines
    assert lines[0].startswith(f"{task}:6:") and "12 m" in lines[0] and "centimetres" in lines[0]
    assert lines[1].startswith(f"{task}:7:13: ") and "grams" in lines[1]
    assert lines[2].startswith(f"{task}:8:") and "radians" in lines[2]
    result = CliRunner().invoke(app, ["validate", "--no-scene", str(task)])
    assert result.exit_code == 0 and "warning: scene.objects.plate.mass" in result.output


def test_the_shipped_tasks_draw_no_warning():
    for task in sorted(TASKS.glob("*.yaml")):
        assert validate_file(task, scene_checks=False).warnings == [], task
