"""The example skill written on the face alone, ``examples/mosaic-slide``.

The distribution is built from its source and installed into a folder of its own
(``pip install --target``), as tests/test_plugins.py installs its distributions: the
``mosaic`` under test finds ``slide`` through the same ``entry_points.txt`` a user's
``pip install`` writes, and the source in this checkout is what runs, whatever copy
``make setup`` put in the environment. The skill's own behaviour is tested on scenes
made here, with the class imported from the source path.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest

from ..conftest import REPO
from ._examples import install_example, mosaic

EXAMPLE = REPO / "examples" / "mosaic-slide"
TASK = EXAMPLE / "mosaic_slide" / "tasks" / "tray_to_corner.yaml"


@pytest.fixture(scope="module")
def slide_site(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The example installed as a user would, from a copy of its source."""
    return install_example(EXAMPLE, tmp_path_factory.mktemp("mosaic-slide"))



def test_slide_is_registered_through_its_entry_point(slide_site: Path):
    listed = mosaic(slide_site, "skills", "list", "--format", "json")
    assert listed.returncode == 0, listed.stderr
    slide = next(row for row in json.loads(listed.stdout)["skills"] if row["type"] == "slide")
    assert slide["roles"] == ["connector"], slide
    assert "mosaic-slide 0.1.0" in slide["origin"], slide
    checked = mosaic(slide_site, "validate", "--no-scene", str(TASK))
    assert checked.returncode == 0, checked.stdout + checked.stderr


def test_the_builtin_library_refuses_the_tray(tmp_path: Path):
    # The same task with the shipped library: Push and Pick are written for round plates.
    (tmp_path / ".mosaic-root").touch()
    task = tmp_path / "tray.yaml"
    task.write_text(TASK.read_text().replace("skills: ../skills/slide.yaml",
                                             "skills: pkg:mosaic-spec/data/skills/tabletop.yaml"))
    checked = mosaic(None, "validate", "--no-scene", str(task))
    assert checked.returncode == 1
    assert "Traceback" not in checked.stderr
    # Push and Pick fit no box and are left out; Transport carries only what another skill
    # has grasped, and Rearrange's jaws do not span the tray: the goal's part is unserved.
    [problem] = [line for line in checked.stderr.splitlines() if "'tray' in 'corner'" in line]
    assert "no skill of the library can act on 'tray'" in problem
    for words in ("push: it fits none", "'tray' is a box; this skill needs a cylinder",
                  "transport: acts on tray once another skill holds it",
                  "'tray' is 20.0 cm across at its narrowest"):
        assert words in problem, problem


@pytest.mark.slow
def test_the_tray_task_solves_and_verifies_in_fresh_processes(slide_site: Path,
                                                              tmp_path: Path):
    plan = tmp_path / "plan.json"
    solved = mosaic(slide_site, "solve", "--quiet", "--time-limit", "120", "--out", str(plan),
                    str(TASK))
    assert solved.returncode == 0, solved.stdout + solved.stderr
    assert [step["skill"] for step in json.loads(plan.read_text())["steps"]] == ["slide"]
    verified = mosaic(slide_site, "verify", str(plan))
    assert verified.returncode == 0, verified.stdout + verified.stderr


# -- the skill on scenes of our own ---------------------------------------------------------

SCENE = """\
mosaic: 1
name: {name}
scene:
  robot:
    model: ur10e_gripper
    base: {{xyz: [0.0, 0.0, 0.75], rpy_deg: [0, 0, 180]}}
    home_deg: [0, -90, 90, -90, -90, 0]
  fixtures:
    pedestal: {{box: [0.2, 0.2, 0.75], pose: {{xyz: [0.0, 0.0, 0.375]}}}}
    table: {{box: [0.8, 1.0, 0.05], pose: {{xyz: [0.75, 0.0, 0.725]}}, friction: 0.4}}
  objects:
    book:
      box: [0.22, 0.16, 0.03]
      mass: 0.4
      pose: {{xyz: [0.7, -0.15, 0.765], rpy_deg: [0, 0, {yaw_deg}]}}
      friction: 0.4
{extra}
  regions:
    shelf_edge: {{center: [0.95, 0.2, {region_z}], size: [0.12, 0.12, 0.05]}}
goal:
  object_in_region: {{object: book, region: shelf_edge}}
skills: pkg:mosaic-spec/data/skills/tabletop.yaml
"""
CAN = """\
    can:
      cylinder: {radius: 0.03, length: 0.1}
      pose: {xyz: [0.82, -0.15, 0.8]}
"""


def own_scene(tmp_path: Path, *, yaw_deg: float = 0.0, extra: str = "",
              region_z: float = 0.765):
    """A slide skill on a scene of our own: a book, not the example's tray, on a table
    (the library is the shipped one, only so that the task loads; the skill is built
    here from the example's source)."""
    from mosaic_spec.sdk import SkillContext, load_task
    from mosaic_spec.spec.compile_conditions import compile_condition

    sys.path.insert(0, str(EXAMPLE))
    try:
        from mosaic_slide.declarations import SlideParams
        from mosaic_slide.slide import Slide
    finally:
        sys.path.remove(str(EXAMPLE))
    (tmp_path / ".mosaic-root").touch()
    path = tmp_path / "book.yaml"
    path.write_text(SCENE.format(name="book", yaw_deg=yaw_deg, extra=extra,
                                 region_z=region_z))
    loaded = load_task(path)
    context = SkillContext.for_task(loaded)
    skill = Slide("slide", context, SlideParams(), ("connector",))
    goal = compile_condition(loaded.task.goal, context.geometry)
    return skill, context, goal


@pytest.mark.slow
def test_a_turned_box_is_slid_to_a_state_along_its_own_axes(tmp_path: Path):
    from mosaic_spec.sdk import Reason

    skill, context, _ = own_scene(tmp_path, yaw_deg=25.0)
    assert (skill.obj, skill.fixture, skill.p.region) == ("book", "table", "shelf_edge")
    start = context.start_state()
    # A world-state target: the book 20 cm further out and 15 cm to the side.
    X = np.array(start.X_WO["book"])
    X[:2] += [0.2, 0.15]
    target = start.with_objects(book=X)
    result = skill.connect(start, target, {"x_first": 1.0}, np.random.default_rng(0))
    assert result.ok, (result.reason, result.message)
    assert result.end is not None and result.trajectory is not None
    miss = np.linalg.norm(result.end.position("book")[:2] - X[:2])
    assert miss < 2 * skill.p.tolerance_m, miss
    # The legs were joined into one command, and the record of states into one timeline.
    assert result.trajectory.duration == pytest.approx(result.cost)
    assert np.all(np.diff(result.times) >= 0)

    # Refused before any physics: the goal's region at a height no lying book reaches,
    # a target off the table, and a can in the way.
    high, _, high_goal = own_scene(tmp_path, region_z=0.9)
    refused = high.precheck(start, high_goal)
    assert refused is not None and refused[0] is Reason.NOT_APPLICABLE
    assert "a box lying on 'table' has its centre at z = 0.765 m" in refused[1]
    off = np.array(X)
    off[:2] = [1.2, 0.0]
    result = skill.connect(start, start.with_objects(book=off), {}, np.random.default_rng(0))
    assert result.reason is Reason.NOT_APPLICABLE and "on 'table'" in result.message
    blocked, blocked_context, blocked_goal = own_scene(tmp_path, extra=CAN)
    result = blocked.connect(blocked_context.start_state(), blocked_goal, {"x_first": 1.0},
                             np.random.default_rng(0))
    assert result.reason is Reason.NOT_APPLICABLE, result.message
    assert "'can' stands in the way of 'book'" in result.message
    assert result.trajectory is None and result.sim_wall_time_s == 0.0
