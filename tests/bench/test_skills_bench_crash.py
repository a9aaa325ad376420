"""``skills bench``: a skill that raises stops its own calls, not the bench; its traceback
goes to a file the row names, and the other skills go on."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace
from typing import Any

from mosaic_spec.bench.skills import bench_skills
from mosaic_spec.reasons import Reason
from mosaic_spec.sdk import Generator, SkillResult

from ..planners.fakes import fail
from ..planners.fakes import state as state_at


class _Fake(Generator[Any]):
    """A generator without a scene: ``raises`` in its generate, or a quick failure."""

    def __init__(self, name: str, raises: bool) -> None:  # no scene: the bench needs none
        self._name, self._raises = name, raises

    @property
    def name(self) -> str:
        return self._name

    @property
    def roles(self) -> tuple[str, ...]:
        return ("generator",)

    def sample_theta(self, rng: Any) -> dict[str, float]:
        return {"u": float(rng.uniform())}

    def theta_space(self) -> dict[str, Any]:
        return {}

    def precheck(self, start: Any, target: Any) -> None:
        return None

    def generate(self, state: Any, theta: Any, rng: Any) -> SkillResult:
        if self._raises:
            raise ZeroDivisionError("the skill's own bug")
        return fail(self._name, state_at(0.0), Reason.IK_FAILED, theta)


def test_a_skill_that_raises_is_reported_with_its_traceback_and_the_rest_go_on(
        tmp_path: Path):
    task = SimpleNamespace(skills={"boom": _Fake("boom", True), "fine": _Fake("fine", False)},
                           start=None, goal=None)
    rows = {r.skill: r for r in bench_skills(task, 3, crash_dir=tmp_path)}  # type: ignore
    assert rows["fine"].calls == 3 and rows["fine"].crash is None
    boom = rows["boom"]
    assert boom.crash is not None and "ZeroDivisionError" in boom.crash
    assert "in generator" in boom.crash
    traceback = Path(boom.traceback_file or "").read_text()
    assert "ZeroDivisionError: the skill's own bug" in traceback and "Traceback" in traceback
    assert boom.to_json()["traceback_file"] == boom.traceback_file
