"""A library serves the part of a task it can: skills with nothing to do are left out, and
a task is refused only for a part of its goal that no skill left could serve (a scene of
its own: a shelf board, a crate marked on it, a mug, a sugar cube and a coaster)."""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from mosaic_spec.spec.loader import load_task
from mosaic_spec.spec.skill_use import goal_parts, goal_service_issues, library_use
from mosaic_spec.spec.task_geometry import TaskGeometry
from mosaic_spec.validation import validate_file

SCENE = """\
mosaic: 1
name: shelf
scene:
  robot:
    model: ur10e_gripper
    base: {xyz: [0.0, 0.0, 0.6], rpy_deg: [0, 0, 180]}
  fixtures:
    stand: {box: [0.2, 0.2, 0.6], pose: {xyz: [0.0, 0.0, 0.3]}}
    board: {box: [0.5, 1.1, 0.04], pose: {xyz: [0.65, 0.0, 0.58]}}
  objects:
    mug: {cylinder: {radius: 0.035, length: 0.09}, mass: 0.25, pose: {xyz: [0.6, 0.3, 0.646]}}
    cube: {box: [0.04, 0.04, 0.04], mass: 0.05, pose: {xyz: [0.55, -0.2, 0.621]}}
    coaster: {cylinder: {radius: 0.09, length: 0.01}, mass: 0.1, pose: {xyz: [0.75, 0.0, 0.606]}}
  regions:
    crate: {center: [0.8, -0.35, 0.65], size: [0.18, 0.2, 0.1]}
GOAL
skills:
  library: mine
  skills:
SKILLS
planner: {algorithm: mosaic, time_limit_s: 30, seed: 0}
"""

ALL_SKILLS = """\
    slide: {type: push, roles: [generator, connector], params: {policy: scripted}}
    pinch: {type: edge_pick, roles: [generator]}
    carry: {type: transport, roles: [connector]}
    lift: {type: rearrange, roles: [generator, connector]}
"""

CUBE_GOAL = "goal: {object_in_region: {object: cube, region: crate}}"


def _task(tmp_path: Path, goal: str = CUBE_GOAL, skills: str = ALL_SKILLS) -> Path:
    path = tmp_path / "shelf.yaml"
    path.write_text(SCENE.replace("GOAL", goal).replace("SKILLS", textwrap.indent(
        textwrap.dedent(skills), "    ")))
    (tmp_path / ".mosaic-root").touch()
    return path


def _line_of(path: Path, text: str) -> int:
    return next(n for n, line in enumerate(path.read_text().splitlines(), 1) if text in line)


def _uses(path: Path):
    loaded = load_task(path)
    geometry = TaskGeometry.from_task(loaded.task)
    return loaded, geometry, library_use(loaded, geometry)


def test_skills_that_fit_no_goal_object_are_left_out_with_the_reason(tmp_path: Path) -> None:
    _, _, uses = _uses(_task(tmp_path))
    assert uses["slide"].left_out is not None and "'cube' is a box" in uses["slide"].left_out
    assert uses["pinch"].left_out is not None
    assert uses["carry"].objects == ("cube",) and uses["carry"].left_out is None
    # The top grasp may move anything it fits, the cube and the mug, but not the coaster.
    assert uses["lift"].objects == ("mug", "cube")


def test_a_task_a_library_serves_in_part_validates_without_scene(tmp_path: Path) -> None:
    report = validate_file(_task(tmp_path), scene_checks=False)
    assert report.ok, [str(i) for i in report.issues]


# A library whose skills take round plates only (a push and a rim pinch).
ONLY_PLATES = """\
    slide: {type: push, roles: [generator, connector], params: {policy: scripted}}
    pinch: {type: edge_pick, roles: [generator]}
"""


def test_a_goal_part_no_skill_can_serve_is_refused_at_its_line(tmp_path: Path) -> None:
    goal = ("goal:\n  all:\n    - object_in_region: {object: mug, region: crate}\n"
            "    - object_in_region: {object: coaster, region: crate}")
    path = _task(tmp_path, goal, ONLY_PLATES)
    report = validate_file(path, scene_checks=False)
    issues = [i for i in report.issues if i.code == "goal_part_unserved"]
    assert len(issues) == 1, [str(i) for i in report.issues]
    issue = issues[0]
    assert "'mug' in 'crate'" in issue.message and "slide:" in issue.message
    assert issue.location is not None and issue.location.line == _line_of(path, "object: mug")
    assert issue.key_path == ("goal", "all", 0)


def test_disabled_skills_are_left_out_everywhere(tmp_path: Path) -> None:
    skills = ALL_SKILLS.replace("lift: {type: rearrange,", "lift: {type: rearrange, "
                                "enabled: false,")
    skills = skills.replace("carry: {type: transport,", "carry: {type: transport, "
                            "enabled: false,")
    loaded, geometry, uses = _uses(_task(tmp_path, skills=skills))
    assert uses["lift"].left_out == "enabled: false"
    issues = goal_service_issues(loaded, geometry, uses)
    assert [i.code for i in issues] == ["goal_part_unserved"]
    assert "lift: enabled: false" in issues[0].message


def test_a_part_that_holds_at_the_start_needs_no_skill(tmp_path: Path) -> None:
    goal = ("goal:\n  all:\n    - object_in_region: {object: cube, region: crate}\n"
            "    - object_in_region: {object: coaster, region: board_top}")
    text = _task(tmp_path, goal).read_text().replace(
        "  regions:\n", "  regions:\n    board_top: {on: board}\n")
    path = tmp_path / "shelf.yaml"
    path.write_text(text)
    loaded, geometry, uses = _uses(path)
    assert [p.object for p in goal_parts(loaded.task)] == ["cube", "coaster"]
    assert goal_service_issues(loaded, geometry, uses) == []


@pytest.mark.slow
def test_a_region_beyond_the_arms_reach_is_refused_before_any_call(tmp_path: Path) -> None:
    path = _task(tmp_path)
    path.write_text(path.read_text().replace("center: [0.8, -0.35, 0.65]",
                                             "center: [2.9, -0.35, 0.65]"))
    report = validate_file(path)
    reach = [i for i in report.issues if i.code == "goal_out_of_reach"]
    assert len(reach) == 1, [str(i) for i in report.issues]
    assert "'cube' in 'crate'" in reach[0].message and "beyond its reach" in reach[0].message
    assert reach[0].location is not None and reach[0].location.line == _line_of(path, "goal:")


@pytest.mark.slow
def test_the_solve_builds_only_the_skills_the_task_uses(tmp_path: Path) -> None:
    from mosaic_spec.runtime.task import TaskRef, check_task, open_task

    ref = TaskRef.of(_task(tmp_path))
    check_task(ref)  # validate's full checks accept it
    assert sorted(str(key) for key in open_task(ref).skills) == ["carry", "lift"]


def test_a_goal_naming_a_body_of_the_directives_checks_without_drake(tmp_path: Path) -> None:
    # --no-scene cannot know the directives' bodies: the goal's part about one is left to
    # the full check, and nothing about it may raise.
    goal = ("goal:\n  all:\n    - object_in_region: {object: cube, region: crate}\n"
            "    - object_in_region: {object: wheel_cube, region: crate}")
    path = _task(tmp_path, goal)
    text = path.read_text().replace("  regions:\n", (
        "  directives:\n    - add_model:\n        name: wheel_cube\n        file: "
        "package://drake/examples/kuka_iiwa_arm/models/objects/simple_cuboid.urdf\n"
        "        default_free_body_pose:\n          base_link: {translation: [0.7, 0.3, "
        "0.631]}\n  regions:\n"))
    path.write_text(text)
    report = validate_file(path, scene_checks=False)
    assert report.ok, [str(i) for i in report.issues]


def test_a_library_with_nothing_to_do_is_refused_in_one_line(tmp_path: Path) -> None:
    ONLY_PLATES = """\
        slide: {type: push, roles: [generator, connector], params: {policy: scripted}}
    """
    goal = "goal: {object_near_pose: {object: cube, pose: {xyz: [0.7, 0.1, 0.62]}}}"
    report = validate_file(_task(tmp_path, goal, ONLY_PLATES), scene_checks=False)
    assert [i.code for i in report.issues] == ["library_unused"]
    assert "slide: the goal puts no object in a region" in report.issues[0].message


def test_a_carry_alone_does_not_serve_an_object_nothing_can_grasp(tmp_path: Path) -> None:
    carry_only = """\
        slide: {type: push, roles: [generator, connector], params: {policy: scripted}}
        carry: {type: transport, roles: [connector]}
    """
    report = validate_file(_task(tmp_path, skills=carry_only), scene_checks=False)
    [issue] = report.issues
    assert issue.code == "goal_part_unserved"
    assert "carry: acts on cube once another skill holds it" in issue.message


def test_an_any_is_refused_only_when_none_of_its_branches_can_be_served(tmp_path: Path
                                                                       ) -> None:
    neither = ("goal:\n  any:\n    - object_in_region: {object: mug, region: crate}\n"
               "    - object_in_region: {object: cube, region: crate}")
    path = _task(tmp_path, neither, ONLY_PLATES)
    issues = [i for i in validate_file(path, scene_checks=False).issues
              if i.code == "goal_part_unserved"]
    assert [i.key_path for i in issues] == [("goal", "any", 0), ("goal", "any", 1)]
    assert all("no branch of its 'any'" in i.message for i in issues)
    assert issues[1].location is not None
    assert issues[1].location.line == _line_of(path, "object: cube")

    one = ("goal:\n  any:\n    - object_in_region: {object: mug, region: crate}\n"
           "    - object_in_region: {object: coaster, region: crate}")
    path = _task(tmp_path, one, ONLY_PLATES)  # the coaster is flat: the slide serves it
    assert not [i for i in validate_file(path, scene_checks=False).issues
                if i.code == "goal_part_unserved"]
