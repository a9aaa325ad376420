"""Goals over several objects on real physics, in a scene of our own: a jar to drop into a
bin and a block to set down in a tray area marked on the table, with one library that
names no object."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest

from mosaic_spec.reasons import Reason
from mosaic_spec.results import SkillId

pytestmark = pytest.mark.slow

TASK = """
name: jar_and_block
scene:
  robot:
    model: ur10e_gripper
    base: {xyz: [0.0, 0.0, 0.75], rpy_deg: [0, 0, 180]}
    home_deg: [0, -90, 90, -90, -90, 0]
  fixtures:
    pedestal: {box: [0.2, 0.2, 0.75], pose: {xyz: [0.0, 0.0, 0.375]}}
    table: {box: [0.7, 0.9, 0.05], pose: {xyz: [0.7, 0.0, 0.725]}, friction: 0.4}
    bin_stand: {box: [0.44, 0.44, 0.4], pose: {xyz: [0.3, -0.8, 0.2]}}
    bin: {open_box: {size: [0.44, 0.44, 0.2], wall: 0.01}, pose: {xyz: [0.3, -0.8, 0.4]}}
  objects:
    jar: {cylinder: {radius: 0.035, length: 0.1}, mass: 0.25, pose: {xyz: [0.6, -0.2, 0.8]}}
    block: {box: [0.05, 0.05, 0.08], mass: 0.2, pose: {xyz: [0.6, 0.2, 0.79]}}
  regions:
    bin_interior: {center: [0.3, -0.8, 0.51], size: [0.42, 0.42, 0.2]}
    tray: {center: [0.8, 0.05, 0.8], size: [0.16, 0.2, 0.1]}
goal:
  all:
    - object_in_region: {object: jar, region: bin_interior}
    - object_in_region: {object: block, region: tray}
skills:
  library: lib
  skills:
    carry: {type: transport, roles: [connector]}
    tidy: {type: rearrange, roles: [generator, connector]}
"""


@pytest.fixture(scope="module")
def task(tmp_path_factory: pytest.TempPathFactory):
    from mosaic_spec.runtime.task import TaskRef, open_task

    root: Path = tmp_path_factory.mktemp("jar_and_block")
    (root / ".mosaic-root").touch()
    path = root / "task.yaml"
    path.write_text(textwrap.dedent(TASK))
    return open_task(TaskRef.of(path))


def test_a_skill_that_leaves_the_object_out_is_one_instance_per_object(task) -> None:
    assert [str(key) for key in task.skills] == ["carry[jar]", "carry[block]", "tidy"]
    assert task.skills[SkillId("carry", "block")].p.region == "tray"
    assert task.skills[SkillId("carry", "jar")].library_name == "carry"
    # Transport carries only what is held: nothing is, so both instances refuse.
    refused = task.skills[SkillId("carry", "jar")].precheck(task.start, task.goal)
    assert refused is not None and refused[0] is Reason.NOT_APPLICABLE


@pytest.mark.parametrize(("index", "obj", "region"), [(0, "jar", "bin_interior"),
                                                      (1, "block", "tray")])
def test_rearrange_puts_one_object_into_its_goal_region_per_call(task, index, obj, region):
    tidy = task.skills[SkillId("tidy")]
    other = "block" if obj == "jar" else "jar"
    assert tidy.precheck(task.start, task.goal) is None
    results = []
    for seed in range(3):
        rng = np.random.default_rng(seed)
        theta = {**tidy.sample_theta(rng), "object": float(index)}
        results.append(tidy.connect(task.start, task.goal, theta, rng))
        if results[-1].ok:
            break
    done = results[-1]
    assert done.ok, [r.message for r in results]
    assert task.scene.geometry.regions[region].contains(done.end.position(obj))
    assert task.goal.about(obj).holds(done.end) and not task.goal.holds(done.end)
    assert np.linalg.norm(done.end.position(other) - task.start.position(other)) < 0.005
    # From there the object is placed: only the other one is left to do.
    assert tidy._to_place(done.end, task.goal) == [other]
