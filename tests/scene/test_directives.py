"""Directives as Drake users write them: package://drake, .dmd.yaml files, nesting, frames.

The scenes compile for real (Drake's own table and cube from the wheel); what is
checked is what the spec makes of them: the welded table a fixture with its top
where Drake puts it, the cube an object at the pose Drake gives it, names that
leave their folder refused where they are written.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from mosaic_spec.errors import MosaicError, SpecError
from mosaic_spec.scene.compiler import compile_scene
from mosaic_spec.spec.loader import load_task
from mosaic_spec.validation import validate_file

from ..conftest import REPO

DATA = REPO / "tests" / "data"
TABLE = "package://drake/examples/kuka_iiwa_arm/models/table/" \
        "extra_heavy_duty_table_surface_only_collision.sdf"
CUBE = "package://drake/examples/kuka_iiwa_arm/models/objects/simple_cuboid.urdf"


def _yaw_deg(quaternion_wxyz: tuple[float, ...]) -> float:
    w, x, y, z = quaternion_wxyz
    return math.degrees(math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)))


@pytest.mark.parametrize("name", ["drake_table.yaml", "drake_table_file.yaml"])
def test_a_drake_wheel_table_and_cube_validate_inline_and_from_a_file(name: str):
    report = validate_file(DATA / name)
    assert report.ok, [str(i) for i in report.issues]
    scene = compile_scene(load_task(DATA / name))
    table = scene.loaded.task.scene.fixtures["table"]
    assert table.box == pytest.approx((0.7112, 0.762, 0.057))
    assert scene.geometry.top_faces["table"].z == pytest.approx(0.75)
    cube = scene.loaded.task.scene.objects["cube"]
    assert cube.box == pytest.approx((0.06, 0.06, 0.06), abs=1e-6)
    assert np.allclose(cube.pose.xyz, (0.75, 0.2, 0.78))
    # The file gives the cube's pose relative to the table's top frame, turned 30 degrees.
    assert _yaw_deg(cube.pose.quaternion_wxyz) == pytest.approx(
        30.0 if name == "drake_table_file.yaml" else 0.0, abs=1e-6)
    assert set(scene.start_state().X_WO) == {"plate", "cube"}


def _task(root: Path, directives: str, goal: str = "") -> Path:
    """A task in its own library root: the corpus's valid base scene plus ``directives``."""
    (root / ".mosaic-root").write_text("")
    (root / "base.yaml").write_text((REPO / "tests/scene/broken/base.yaml").read_text())
    task = root / "task.yaml"
    task.write_text(f"""\
extends: base.yaml
name: directives
scene:
  directives: {directives}
{goal}""")
    return task


def _one_issue(task: Path, code: str) -> str:
    report = validate_file(task, allow_outside=False)
    assert [i.code for i in report.issues] == [code], [str(i) for i in report.issues]
    return str(report.issues[0])


def test_nested_directives_through_a_package_with_a_namespace_and_a_goal_naming_them(
        tmp_path: Path):
    models = tmp_path / "models"
    models.mkdir()
    (models / "cube.dmd.yaml").write_text(f"""\
directives:
  - add_model:
      name: cube
      file: {CUBE}
      default_free_body_pose:
        base_link:
          base_frame: world
          translation: [0.6, -0.3, 0.78]
          rotation: !AngleAxis {{angle_deg: 90, axis: [0, 0, 1]}}
""")
    (tmp_path / "scene.dmd.yaml").write_text("""\
directives:
  - add_model_instance: {name: shop}
  - add_directives:
      file: package://shop/cube.dmd.yaml
      model_namespace: shop
""")
    # The base library's rim pick names the plate: left to the goal it would resolve to the
    # cube, a box, which validate refuses for a rim pick.
    task = _task(tmp_path, "scene.dmd.yaml", goal="""\
packages: {shop: models}
goal: {object_in_region: {object: "shop::cube", region: table_top}}
skills: {skills: {pick: {params: {object: plate}}}}
""")
    report = validate_file(task)
    assert report.ok, [str(i) for i in report.issues]
    cube = compile_scene(load_task(task)).loaded.task.scene.objects["shop::cube"]
    assert _yaw_deg(cube.pose.quaternion_wxyz) == pytest.approx(90.0, abs=1e-6)


def test_a_nested_file_that_leaves_the_root_is_refused_where_it_is_named(tmp_path: Path):
    root = tmp_path / "lib"
    root.mkdir()
    (tmp_path / "outside.sdf").write_text("<sdf version='1.7'><model name='m'/></sdf>")
    (root / "inner.dmd.yaml").write_text("""\
directives:
  - add_model:
      name: m
      file: ../outside.sdf
""")
    (root / "scene.dmd.yaml").write_text(
        "directives:\n  - add_directives: {file: inner.dmd.yaml}\n")
    line = _one_issue(_task(root, "scene.dmd.yaml"), "path_outside_root")
    assert line.startswith(f"{root / 'inner.dmd.yaml'}:4:13: "), line


def test_a_mesh_a_directive_model_names_outside_the_root_is_refused(tmp_path: Path):
    root = tmp_path / "lib"
    root.mkdir()
    (tmp_path / "secret.obj").write_text("v 0 0 0\n")
    (root / "m.sdf").write_text("""<sdf version='1.7'><model name='m'><link name='l'>
<visual name='v'><geometry><mesh><uri>../secret.obj</uri></mesh></geometry></visual>
</link></model></sdf>""")
    line = _one_issue(_task(root, "[{add_model: {name: m, file: m.sdf}}]"), "path_outside_root")
    assert "../secret.obj" in line and "outside the library root" in line


def test_a_directives_file_that_includes_itself_is_refused(tmp_path: Path):
    (tmp_path / "a.dmd.yaml").write_text("directives:\n  - add_directives: {file: b.dmd.yaml}\n")
    (tmp_path / "b.dmd.yaml").write_text("directives:\n  - add_directives: {file: a.dmd.yaml}\n")
    line = _one_issue(_task(tmp_path, "a.dmd.yaml"), "directives_cycle")
    assert "a.dmd.yaml -> b.dmd.yaml -> a.dmd.yaml" in line


def test_a_file_that_is_no_directives_file_says_what_it_needs(tmp_path: Path):
    (tmp_path / "scene.dmd.yaml").write_text("add_model: {name: m, file: m.sdf}\n")
    line = _one_issue(_task(tmp_path, "scene.dmd.yaml"), "not_a_directives_file")
    assert "top-level 'directives:' list" in line


def test_drake_models_is_refused_in_one_line_without_a_download():
    from mosaic_spec.spec._packages import PackageMap

    with pytest.raises(SpecError) as caught:
        PackageMap().resolve("package://drake_models/ycb/sdf/003_cracker_box.sdf",
                             what="directive model file", location=None)
    (issue,) = caught.value.issues
    assert issue.code == "remote_package"
    assert "packages: {drake_models: path/to/models}" in issue.message


def test_package_drake_is_the_wheels_share_folder_and_stays_inside_it():
    from pydrake.multibody.parsing import PackageMap as DrakePackageMap

    from mosaic_spec.spec._packages import PackageMap

    share = Path(DrakePackageMap().GetPath("drake")).resolve()
    assert PackageMap().resolve(TABLE, what="model", location=None) == \
        share / TABLE.removeprefix("package://drake/")
    with pytest.raises(MosaicError, match="outside"):
        PackageMap().resolve("package://drake/../../../etc/passwd", what="model",
                             location=None)


def test_without_the_scene_names_the_directives_may_add_are_left_to_the_full_check():
    for name in ("drake_table.yaml", "drake_table_file.yaml"):
        report = validate_file(DATA / name, scene_checks=False)
        assert report.ok, [str(i) for i in report.issues]
    misspelt = validate_file(REPO / "tests/scene/broken/skill_object_misspelt.yaml",
                             scene_checks=False)
    assert [i.code for i in misspelt.issues] == ["unknown_object"]  # no directives there


def test_inline_directives_may_carry_drakes_rotation_tags(tmp_path: Path):
    task = _task(tmp_path, f"""
    - add_model: {{name: drake_table, file: "{TABLE}"}}
    - add_weld:
        parent: world
        child: drake_table::link
        X_PC:
          translation: [0.75, 0.0, -0.0145]
          rotation: !Rpy {{deg: [0, 0, 90]}}
    - add_model:
        name: cube
        file: {CUBE}
        default_free_body_pose:
          base_link:
            base_frame: drake_table::top_center
            translation: [0.1, 0.0, 0.03]
            rotation: !AngleAxis {{angle_deg: 45, axis: [0, 0, 1]}}""")
    scene = compile_scene(load_task(task))
    table = scene.geometry.top_faces["drake_table"]  # turned 90 degrees: x and y swap
    assert table.hi - table.lo == pytest.approx((0.762, 0.7112))
    cube = scene.loaded.task.scene.objects["cube"]
    assert np.allclose(cube.pose.xyz, (0.75, 0.1, 0.78))
    assert _yaw_deg(cube.pose.quaternion_wxyz) == pytest.approx(135.0, abs=1e-6)
