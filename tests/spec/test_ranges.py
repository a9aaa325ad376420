"""A range in a skill's params is checked where it is written: low <= high, both finite."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from mosaic_spec.results import ThetaRange
from mosaic_spec.spec._ranges import theta_problem
from mosaic_spec.validation import validate_file

from ..conftest import REPO
from ..planners.fakes import FakeSkill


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


class _Drifting(FakeSkill):
    """A skill whose sample_theta draws a key its theta_space does not declare."""

    def sample_theta(self, rng: np.random.Generator) -> dict[str, float]:
        return {"x": 1.0, "y_undeclared": 0.5}


def test_a_theta_outside_the_declared_space_stops_the_solve_naming_the_skill():
    from mosaic_spec.planners.base import SolveStopped
    from mosaic_spec.runtime.evaluator import _GuardedSkill

    rng = np.random.default_rng(0)
    fine = _GuardedSkill(FakeSkill("pick", ("generator",)), {}, "lib.yaml:4:5")
    assert set(fine.sample_theta(rng)) == {"x"}
    drifting = _GuardedSkill(_Drifting("slide", ("connector",)), {}, "lib.yaml:9:5")
    with pytest.raises(SolveStopped) as caught:
        drifting.sample_theta(rng)
    message = str(caught.value)
    assert message.startswith("lib.yaml:9:5: skill 'slide' drew a theta outside its declared")
    assert "'y_undeclared' not declared (declared: x)" in message
    assert theta_problem({"x": 1.3}, {"x": ThetaRange(0.8, 1.2)}) == (
        "'x' = 1.3 is outside [0.8, 1.2]")
    assert theta_problem({"x": float("nan")}, {"x": ThetaRange(0.8, 1.2)}) is not None
