"""Names inside model files: confined to the package or distribution they were reached through."""

from __future__ import annotations

import subprocess
import sys

import pytest

from mosaic_spec.errors import SpecError
from mosaic_spec.spec._packages import PackageMap, resolve_in_model
from mosaic_spec.spec._paths import distribution_root
from mosaic_spec.spec.loader import load_task

from ..conftest import REPO


def test_a_relative_name_in_a_model_stays_in_the_folder_it_was_reached_through(tmp_path):
    package = tmp_path / "pkg"
    (package / "urdf").mkdir(parents=True)
    model = package / "urdf" / "arm.urdf"
    inside = resolve_in_model("../meshes/link.obj", model=model, packages=PackageMap(),
                              root=package, allow_outside=False, location=None)
    assert inside == package / "meshes" / "link.obj"
    with pytest.raises(SpecError) as caught:
        resolve_in_model("../../secret.obj", model=model, packages=PackageMap(), root=package,
                         allow_outside=False, location=None)
    assert caught.value.issues[0].code == "path_outside_root"
    assert resolve_in_model("../../secret.obj", model=model, packages=PackageMap(),
                            root=package, allow_outside=True, location=None) == \
        tmp_path / "secret.obj"


def test_a_robot_description_reached_through_pkg_is_confined_to_its_distribution(tmp_path):
    (tmp_path / ".mosaic-root").write_text("")
    task = tmp_path / "task.yaml"
    task.write_text(f"""\
extends: {REPO / 'tests' / 'scene' / 'broken' / 'base.yaml'}
name: pkg_robot
scene:
  robot:
    description: pkg:mosaic-spec/scene/models/ur10e_gripper.robot.yaml
""")
    loaded = load_task(task, allow_outside=True)  # the base lies outside tmp_path
    assert loaded.robot is not None
    assert loaded.robot.root == distribution_root("mosaic-spec")


def test_a_task_whose_directives_name_package_drake_loads_without_drake():
    code = ("import sys\nfrom mosaic_spec.spec.loader import load_task\n"
            f"load_task({str(REPO / 'tests' / 'data' / 'drake_table.yaml')!r})\n"
            "print('pydrake' in sys.modules)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          cwd=REPO)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "False"
