"""The Python API at the package's top: load_task, solve, Plan, bench, on tasks written here."""

from __future__ import annotations

import csv
import io
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import mosaic_spec as ms

# A table narrower than the shipped scenarios', with a plate over its near (-y) edge at x,
# so that a plan is pick -> transport; the library is inline and picks from that edge only.
FAMILY = """\
mosaic: 1
name: plate_off_the_edge
scene:
  robot:
    model: ur10e_gripper
    base: {xyz: [0.0, 0.0, 0.75], rpy_deg: [0, 0, 180]}
    home_deg: [0, -90, 90, -90, -90, 0]
  fixtures:
    pedestal: {box: [0.2, 0.2, 0.75], pose: {xyz: [0.0, 0.0, 0.375]}}
    table:
      box: [0.7, 0.9, 0.05]
      pose: {xyz: [0.75, 0.0, 0.725]}
      friction: 0.4
    bin_stand: {box: [0.44, 0.44, 0.4], pose: {xyz: [0.3, -0.8, 0.2]}}
    bin:
      open_box: {size: [0.44, 0.44, 0.2], wall: 0.01}
      pose: {xyz: [0.3, -0.8, 0.4]}
  objects:
    dish:
      cylinder: {radius: 0.12, length: 0.02}
      mass: 0.3
      pose: {xyz: [{{ x }}, -0.40, {{ z | default(0.76) }}]}
      {{ friction_key | default("friction") }}: 0.4
  regions:
    bin_interior: {center: [0.3, -0.8, 0.51], size: [0.42, 0.42, 0.2]}
goal:
  all:
    - object_in_region: {object: dish, region: bin_interior}
    - not: {grasped: {object: dish}}
skills:
  library: pick_and_drop
  skills:
    pick:
      type: edge_pick
      roles: [generator]
      params: {object: dish, fixture: table, edges: ["-y"]}
    transport:
      type: transport
      roles: [connector]
      params: {object: dish}
planner:
  time_limit_s: 60
  seed: 0
"""


@pytest.fixture
def family(tmp_path: Path) -> Path:
    path = tmp_path / "dish_family.yaml.j2"
    path.write_text(FAMILY, encoding="utf-8")
    return path


def test_the_surface_is_all_and_importing_it_imports_no_drake():
    code = ("import sys, mosaic_spec as ms; "
            "missing = [n for n in ms.__all__ if getattr(ms, n, None) is None]; "
            "assert not missing, missing; "
            "print('pydrake' in sys.modules); "
            # importing the subpackage mosaic_spec.bench leaves ms.bench the API's function
            "import mosaic_spec.bench.run; from mosaic_spec.bench import run_bench; "
            "assert ms.bench.__module__ == 'mosaic_spec._api._bench', ms.bench")
    # Resolving the names imports their modules, but no module of the API imports Drake at
    # its top: a task is compiled only when something needs its scene.
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "False"
    assert sorted(ms.__all__) == sorted(set(ms.__all__))
    with pytest.raises(AttributeError):
        _ = ms.no_such_name


def test_a_misspelt_key_is_an_issue_as_data_and_check_raises_every_issue(family: Path):
    task = ms.load_task(family, set={"x": 0.8, "friction_key": "fricton"})
    issues = task.issues
    assert [i.code for i in issues] == ["unknown_key"]
    (issue,) = issues
    assert issue.location is not None and issue.location.line == 23
    assert "did you mean 'friction'" in issue.message
    assert not task.ok
    with pytest.raises(ms.SpecError) as raised:
        task.check()
    assert raised.value.issues == issues
    with pytest.raises(ms.SpecError):
        ms.solve(task, time_limit=1)


def test_template_variables_are_yaml_values_and_a_params_file_is_overridden(
        family: Path, tmp_path: Path):
    params = tmp_path / "params.yaml"
    params.write_text("x: 0.6\nz: 0.9\n", encoding="utf-8")
    task = ms.load_task(family, params=params, set={"x": 0.7})
    assert task.variables == {"x": "0.7", "z": "0.9"}
    assert list(task.spec.scene.objects["dish"].pose.xyz) == [0.7, -0.4, 0.9]
    with pytest.raises(ms.SpecError) as raised:
        ms.load_task(family, set={"not a name": 1})
    assert raised.value.code == "bad_set_option"


@pytest.mark.slow
def test_a_scene_issue_is_data_and_an_edited_file_is_checked_again(tmp_path: Path):
    path = tmp_path / "dish.yaml"
    path.write_text(FAMILY.replace("{{ x }}", "0.8").replace("{{ z | default(0.76) }}", "0.86")
                    .replace('{{ friction_key | default("friction") }}', "friction"),
                    encoding="utf-8")
    floating = ms.load_task(path)
    assert [i.code for i in floating.issues] == ["object_not_at_rest"]
    assert floating.issues[0].location.file == str(path)
    # the same file, fixed: a notebook's second cell after editing it
    path.write_text(path.read_text(encoding="utf-8").replace("0.86]", "0.76]"),
                    encoding="utf-8")
    assert ms.load_task(path).issues == ()


@pytest.mark.slow
def test_a_plan_is_solved_saved_read_back_replayed_and_explained(family: Path,
                                                                 tmp_path: Path):
    task = ms.load_task(family, set={"x": 0.8})
    seen: list[ms.Progress] = []
    plan = ms.solve(task, time_limit=60, progress=seen.append)
    assert plan.solved, plan.message
    assert [s.skill for s in plan.steps] == ["pick", "transport"]
    assert all(s.object == "dish" for s in plan.steps)
    assert plan.stats.evaluations >= 2 and plan.stats.per_skill["pick"].successes >= 1
    assert seen and all(s.evaluations <= plan.stats.evaluations for s in seen)
    assert plan.cost == pytest.approx(sum(s.cost for s in plan.steps))
    assert "pick -> transport" in repr(plan)

    explanation = plan.explain()
    # The search's calls are traced; the shortcut's after it are counted on their own.
    shortcut = explanation.plan.shortcut_calls
    assert len(plan.trace) + explanation.untraced + shortcut == plan.stats.evaluations
    assert explanation.evaluations == plan.stats.evaluations
    assert sum(len(c) for c in explanation.by_kind.values()) <= len(plan.trace)
    assert str(explanation).startswith("plate_off_the_edge, planner mosaic, seed 0: solved")

    trajectory = plan.trajectory()
    n_steps = len(plan.steps)
    assert len(trajectory.joint_names) == trajectory.positions.shape[1] == 8
    assert trajectory.joint_names[0] == "shoulder_pan_joint"
    assert np.all(np.diff(trajectory.times) > 0) and trajectory.times[0] == 0.0
    assert trajectory.step_starts.shape == (n_steps,) and trajectory.step_starts[0] == 0.0
    durations = [s.trajectory.t[-1] - s.trajectory.t[0] for s in plan.steps]
    assert trajectory.duration == pytest.approx(sum(durations))
    polynomial = trajectory.to_piecewise_polynomial()
    assert np.allclose(polynomial.value(trajectory.duration).ravel(), trajectory.positions[-1])
    assert np.array_equal(trajectory.position_of("elbow_joint"), trajectory.positions[:, 2])

    saved = plan.save(tmp_path / "plans" / "dish.json")
    data = json.loads(saved.read_text(encoding="utf-8"))
    assert data["task"] == "../dish_family.yaml.j2" and data["variables"] == {"x": "0.8"}
    back = ms.Plan.load(saved)
    assert back.steps == plan.steps and back.task.variables == {"x": "0.8"}
    assert back.stats.evaluations == plan.stats.evaluations
    assert back.stats.failure_summary() == plan.stats.failure_summary()
    replay = back.verify()
    assert replay.ok, replay.message
    assert len(replay.states) == len(replay.times) > 10


@pytest.mark.slow
def test_a_solve_is_watched_call_by_call_and_its_plan_shown_in_a_live_meshcat(
        family: Path, monkeypatch: pytest.MonkeyPatch):
    from pydrake.geometry import StartMeshcat

    from mosaic_spec.viz.meshcat import MeshcatAnimator

    played: list[int] = []
    play = MeshcatAnimator.play

    def spy(self: MeshcatAnimator, times, states) -> None:
        played.append(len(states))
        play(self, times, states)

    monkeypatch.setattr(MeshcatAnimator, "play", spy)
    meshcat = StartMeshcat()
    assert not meshcat.HasPath("/drake/visualizer")
    plan = ms.solve(ms.load_task(family, set={"x": 0.8}), time_limit=60, meshcat=meshcat)
    assert plan.solved, plan.message
    assert meshcat.HasPath("/drake/visualizer")
    # every call's rollout as it came back, then the plan's replay
    assert 2 <= len(played) - 1 <= plan.stats.evaluations
    assert all(n >= 1 for n in played)
    played.clear()
    plan.show(meshcat)
    assert len(played) == 1 and played[0] > 10
    assert meshcat.web_url().startswith("http://")
    assert "<html" in plan.to_html()[:2000].lower()


def test_a_watched_executor_hands_over_each_result_once_and_survives_its_watcher():
    from mosaic_spec._api._live import WatchedExecutor
    from mosaic_spec.results import SkillResult
    from mosaic_spec.runtime.executors import InlineExecutor
    from mosaic_spec.state import WorldState

    start = WorldState(q_arm=np.zeros(6), q_gripper=np.zeros(2), X_WO={})
    seen: list[str] = []

    def watch(result: SkillResult) -> None:
        seen.append(result.skill)
        if result.skill == "b":
            raise RuntimeError("a viewer that breaks")

    def run(name: str):
        return SkillResult(skill=name, ok=True, reason=None, message="", start=start) if name else 0

    pool = WatchedExecutor(InlineExecutor(), watch)
    assert [r.skill for _, r in pool.as_completed(run, ["a", "b"])] == ["a", "b"]
    pending = pool.start(run, "c")
    assert pending.result().skill == "c" and pending.result().skill == "c"
    assert pool.map(run, ["d", ""])[1] == 0  # not a skill result: nothing to show
    assert seen == ["a", "b", "c", "d"]


@pytest.mark.slow
def test_bench_gives_typed_rows_of_a_family_and_their_csv(family: Path, tmp_path: Path):
    members = [ms.load_task(family, set={"x": x}) for x in (0.7, 0.9)]
    seen: list[ms.BenchRow] = []
    rows = ms.bench(members, ["mosaic"], seeds=1, time_limit=60, out=tmp_path / "bench",
                    on_row=seen.append)
    assert [(r.task, r.planner, r.seed) for r in rows] == [
        ("plate_off_the_edge[x=0.7]", "mosaic", 0), ("plate_off_the_edge[x=0.9]", "mosaic", 0)]
    assert all(isinstance(r, ms.BenchRow) and r.error is None for r in rows)
    assert len(seen) == 2
    assert rows.success_rate() == sum(r.success for r in rows) / 2
    table = list(csv.DictReader(io.StringIO(rows.to_csv(tmp_path / "rows.csv"))))
    assert [t["task"] for t in table] == [r.task for r in rows]
    assert table[0]["plan"] == ("->".join(rows[0].plan) if rows[0].plan else "")
    assert (tmp_path / "rows.csv").read_text(encoding="utf-8").startswith("task,planner,seed")
    assert (tmp_path / "bench" / "raw.jsonl").exists()
    # resumable: the folder holds both trials, so nothing runs again
    again = ms.bench(members, "mosaic", seeds=range(0, 1), time_limit=60,
                     out=tmp_path / "bench")
    assert again == rows


def test_bench_refuses_seeds_that_are_not_consecutive(family: Path):
    with pytest.raises(ValueError, match="consecutive"):
        ms.bench(ms.load_task(family, set={"x": 0.8}), "mosaic", seeds=[0, 2])


def test_a_plan_file_that_is_not_one_is_a_plan_file_error(tmp_path: Path):
    bad = tmp_path / "plan.json"
    bad.write_text('{"format": 1}', encoding="utf-8")
    with pytest.raises(ms.PlanFileError, match="not a mosaic-spec plan"):
        ms.Plan.load(bad)
    with pytest.raises(ms.PlanFileError, match="cannot read"):
        ms.Plan.load(tmp_path / "missing.json")
