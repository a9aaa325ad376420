"""The jaws' stroke without Drake (the fit tests of `mosaic validate` need it): from the
description, else from the model file's first jaw joint, in each format a robot may use."""

from __future__ import annotations

from pathlib import Path

import pytest

from mosaic_spec.spec import load_task
from mosaic_spec.spec.jaw_stroke import jaw_stroke_m
from mosaic_spec.spec.robot_description import RobotDescription
from mosaic_spec.spec.task_geometry import TaskGeometry

REPO = Path(__file__).resolve().parents[2]

MODELS = {
    "arm.urdf": """<robot name="arm"><joint name="jaw" type="prismatic">
        <limit lower="0" upper="0.035" effort="50" velocity="1"/></joint></robot>""",
    "arm.sdf": """<sdf version="1.7"><model name="arm"><joint name="jaw" type="prismatic">
        <axis><xyz>0 1 0</xyz><limit><lower>0</lower><upper>0.035</upper></limit></axis>
        </joint></model></sdf>""",
    "arm.xml": """<mujoco><worldbody><body name="hand">
        <joint name="jaw" type="slide" range="0 0.035"/></body></worldbody></mujoco>""",
    # MJCF with the range in a default class, reached through a body's childclass.
    "classed.xml": """<mujoco><default><default class="finger">
        <joint type="slide" range="0 0.035"/></default></default>
        <worldbody><body name="hand" childclass="finger"><body name="left">
        <joint name="jaw"/></body></body></worldbody></mujoco>""",
    # A namespaced SDFormat file, and a URDF with a prefix it never declares (Drake's own
    # files write drake: tags so).
    "ns.sdf": """<sdf xmlns="http://sdformat.org" version="1.7"><model name="arm">
        <joint name="jaw" type="prismatic"><axis><limit><upper>0.035</upper></limit></axis>
        </joint></model></sdf>""",
    "prefixed.urdf": """<robot name="arm"><joint name="jaw" type="prismatic">
        <drake:gear_ratio value="1"/><limit lower="0" upper="0.035"/></joint></robot>""",
}


def _description(stroke_m: float | None = None) -> RobotDescription:
    return RobotDescription.model_validate({
        "name": "arm", "file": "arm.urdf", "base_link": "base", "arm_joints": ["j1"],
        "gripper": {"joints": ["jaw"], "stroke_m": stroke_m}, "tcp": {"frame": "hand"},
        "home_deg": [0.0]})


@pytest.mark.parametrize("name", list(MODELS))
def test_the_stroke_is_the_first_jaw_joints_upper_limit(tmp_path: Path, name: str):
    model = tmp_path / name
    model.write_text(MODELS[name])
    assert jaw_stroke_m(_description(), model) == pytest.approx(0.035)


def test_the_description_wins_and_an_unreadable_model_gives_none(tmp_path: Path):
    model = tmp_path / "arm.urdf"
    model.write_text(MODELS["arm.urdf"])
    assert jaw_stroke_m(_description(0.02), model) == 0.02
    broken = tmp_path / "broken.urdf"
    broken.write_text("<robot")
    assert jaw_stroke_m(_description(), broken) is None
    assert jaw_stroke_m(_description(), tmp_path / "missing.urdf") is None
    unlimited = tmp_path / "unlimited.xml"
    unlimited.write_text(MODELS["arm.xml"].replace('range="0 0.035"',
                                                   'range="0 0.035" limited="false"'))
    assert jaw_stroke_m(_description(), unlimited) is None
    other = tmp_path / "other.urdf"
    other.write_text(MODELS["arm.urdf"].replace('name="jaw"', 'name="wrist"'))
    assert jaw_stroke_m(_description(), other) is None


@pytest.mark.parametrize(("task", "stroke"), [("plate_transport.yaml", 0.05),
                                             ("panda_plate_transport.yaml", 0.04)])
def test_the_shipped_robots_strokes_reach_the_task_geometry(task: str, stroke: float):
    loaded = load_task(REPO / "tasks" / task)
    assert TaskGeometry.from_task(loaded.task, loaded.robot).jaw_stroke_m == stroke


def _with_can(task: str, radius_m: float) -> TaskGeometry:
    """A shipped task's geometry with a movable can of ``radius_m`` beside the plate."""
    loaded = load_task(REPO / "tasks" / task)
    can = {"cylinder": {"radius": radius_m, "length": 0.09}, "mass": 0.25, "movable": True,
           "pose": {"xyz": [0.5, 0.3, 0.8]}}
    objects = {**loaded.task.scene.objects,
               "can": type(next(iter(loaded.task.scene.objects.values()))).model_validate(can)}
    scene = loaded.task.scene.model_copy(update={"objects": objects})
    return TaskGeometry.from_task(loaded.task.model_copy(update={"scene": scene}),
                                  loaded.robot)


def test_rearrange_takes_what_the_robots_own_jaws_span():
    from mosaic_spec.skills.declarations import RearrangeParams
    from mosaic_spec.spec.skill_refs import fit_table

    # A 9 cm can: inside the UR10e gripper's 10 cm, wider than the Panda's 8 cm.
    assert fit_table(RearrangeParams(), _with_can("plate_transport.yaml", 0.045))["can"] is None
    refused = fit_table(RearrangeParams(), _with_can("panda_plate_transport.yaml", 0.045))
    assert "9.0 cm across" in str(refused["can"]) and "8.0 cm" in str(refused["can"])
    assert fit_table(RearrangeParams(),
                     _with_can("panda_plate_transport.yaml", 0.035))["can"] is None
    # A value in the library wins over the robot's span.
    assert fit_table(RearrangeParams(max_width_m=0.12),
                     _with_can("panda_plate_transport.yaml", 0.045))["can"] is None


def test_a_box_fits_across_its_shorter_side():
    from mosaic_spec.skills.declarations import RearrangeParams
    from mosaic_spec.spec.skill_refs import fit_table

    geometry = _with_can("panda_plate_transport.yaml", 0.03)
    objects = dict(geometry.task.scene.objects)
    box = objects["can"].model_copy(update={"cylinder": None, "box": (0.06, 0.12, 0.08)})
    scene = geometry.task.scene.model_copy(update={"objects": {**objects, "can": box}})
    loaded = load_task(REPO / "tasks" / "panda_plate_transport.yaml")
    boxed = TaskGeometry.from_task(geometry.task.model_copy(update={"scene": scene}),
                                   loaded.robot)
    # 6 cm across its short side (13.4 cm across the diagonal): the Panda's 8 cm jaws take it.
    assert fit_table(RearrangeParams(), boxed)["can"] is None
    wide = box.model_copy(update={"box": (0.09, 0.12, 0.08)})
    scene = scene.model_copy(update={"objects": {**objects, "can": wide}})
    refused = fit_table(RearrangeParams(), TaskGeometry.from_task(
        geometry.task.model_copy(update={"scene": scene}), loaded.robot))["can"]
    assert "9.0 cm across at its narrowest" in str(refused)
