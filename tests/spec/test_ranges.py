"""A range in a skill's params is checked where it is written: low <= high, both finite."""

from __future__ import annotations

from pathlib import Path

import pytest

from mosaic_spec.validation import validate_file

from ..conftest import REPO


@pytest.mark.parametrize(("value", "code", "words"), [
    ("[0.08, 0.05]", "inverted_range", "0.08 is above 0.05; write [0.05, 0.08]"),
    ("[0.05, .nan]", "not_finite", "of finite numbers"),
    ("[-.inf, 0.05]", "not_finite", "of finite numbers"),
])
def test_a_bad_range_is_refused_at_its_line_in_a_task_and_in_a_lone_library(
        tmp_path: Path, value: str, code: str, words: str):
    (tmp_path / ".mosaic-root").write_text("")
    (tmp_path / "base.yaml").write_text(
        (REPO / "tests/scene/broken/base.yaml").read_text())
    library = tmp_path / "lib.yaml"
    library.write_text(f"""\
library: ranges
skills:
  pick:
    type: edge_pick
    roles: [generator]
    params:
      overhang_m: {value}
""")
    task = tmp_path / "task.yaml"
    task.write_text("extends: base.yaml\nname: ranges\nskills: lib.yaml\n")
    for report in (validate_file(task, scene_checks=False), validate_file(library)):
        assert [i.code for i in report.issues] == [code], [str(i) for i in report.issues]
        line = str(report.issues[0])
        assert line.startswith(f"{library}:7:19: skills.pick.params.overhang_m"), line
        assert words in line
