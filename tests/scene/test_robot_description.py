"""Robot descriptions: registered, from a file through a package map, inline, renamed, wrong.

Every robot here is one mosaic-spec did not write its description code for: the
Panda of example-robot-data (the registered ``panda``, and the same model through
a task's own package map), and the shipped UR10e's URDF with every joint renamed
and the tcp given as an offset from the flange with other axes.
"""

from __future__ import annotations

import math
import textwrap
from pathlib import Path

import numpy as np
import pytest

from mosaic_spec.errors import MosaicError, SceneError
from mosaic_spec.scene.compiler import compile_scene
from mosaic_spec.scene.meshes import CACHE_ENV
from mosaic_spec.scene.robots import MODELS_DIR
from mosaic_spec.spec.loader import load_task

from ..conftest import REPO, TASKS


def _installed(distribution: str) -> bool:
    from importlib.metadata import PackageNotFoundError
    from importlib.metadata import distribution as find

    try:
        find(distribution)
    except PackageNotFoundError:
        return False
    return True


pytestmark = pytest.mark.skipif(not _installed("example-robot-data"),
                                reason="needs the robots extra (pip install '.[robots]')")

RENAMES = {"shoulder_pan_joint": "j1", "shoulder_lift_joint": "j2", "elbow_joint": "j3",
           "wrist_1_joint": "j4", "wrist_2_joint": "j5", "wrist_3_joint": "j6",
           "left_jaw_joint": "finger_a", "right_jaw_joint": "finger_b"}


@pytest.fixture(autouse=True)
def _cache(tmp_path_factory: pytest.TempPathFactory, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(CACHE_ENV, str(tmp_path_factory.getbasetemp() / "mesh-cache"))


def _task(folder: Path, robot_yaml: str, extra: str = "") -> Path:
    """Scenario (a)'s task with another robot block, in a folder of its own."""
    (folder / ".mosaic-root").touch()
    text = (TASKS / "plate_transport.yaml").read_text()
    start, end = text.index("  robot:\n"), text.index("  fixtures:\n")
    text = text[:start] + textwrap.indent(textwrap.dedent(robot_yaml), "  ") + text[end:]
    path = folder / "task.yaml"
    path.write_text(text + extra)
    return path


def _renamed_ur10e(folder: Path) -> Path:
    urdf = (MODELS_DIR / "ur10e_gripper.urdf").read_text()
    for old, new in RENAMES.items():
        urdf = urdf.replace(f'"{old}"', f'"{new}"')
    (folder / "arm.urdf").write_text(urdf)
    (folder / "arm.robot.yaml").write_text(textwrap.dedent("""\
        name: renamed_arm
        file: arm.urdf
        base_link: ur_base_link
        arm_joints: [j1, j2, j3, j4, j5, j6]
        gripper: {joints: [finger_a, finger_b], kp: 10000, kd: 150}
        # The tcp as an offset from the flange, in a frame turned 90 deg about x: its +y
        # is the flange's +z (the approach) and its -z the flange's +y (the closing axis).
        tcp: {frame: flange, xyz: [0, 0, 0.111], rpy_deg: [90, 0, 0]}
        approach_axis: "+y"
        closing_axis: "-z"
        ignore_collisions_within_joints: 1
        home_deg: [0, -90, 90, -90, -90, 0]
        gains:
          kp: [10000, 10000, 5000, 2000, 2000, 1000]
          kd: [700, 700, 300, 60, 50, 30]
        """))
    return folder / "arm.robot.yaml"


ROBOT_BLOCK = """\
robot:
  description: arm.robot.yaml
  base: {xyz: [0.0, 0.0, 0.75], rpy_deg: [0, 0, 180]}
"""


def test_the_registered_panda_compiles_with_what_its_model_says(tmp_path: Path) -> None:
    scene = compile_scene(load_task(TASKS / "panda_plate_transport.yaml"))
    robot = scene.robot
    assert robot.name == "panda" and len(robot.arm_joints) == 7
    assert robot.gripper_joints == ("panda_finger_joint1", "panda_finger_joint2")
    assert robot.stroke_m == pytest.approx(0.04)  # the finger joint's upper limit
    assert robot.mimic["panda_finger_joint2"].driver == "panda_finger_joint1"
    assert robot.tcp_frame == "panda_hand_tcp"
    # Derived gains: stiffer at the shoulder than at the wrist, critically damped.
    assert robot.arm_kp[1] > robot.arm_kp[5] > 0
    w = 2 * math.pi * 8.0
    np.testing.assert_allclose(np.array(robot.arm_kd) * w / 2, robot.arm_kp, rtol=1e-9)
    assert 0.85 < robot.reach_m < 1.1  # 0.855 m to the flange, plus the hand
    assert 0.005 < robot.jaw.tip_m < 0.02
    assert scene.start_state().q_gripper.tolist() == pytest.approx([0.032, 0.032])


def test_a_renamed_urdf_with_a_reoriented_tcp_gives_the_same_tool_frame(tmp_path: Path) -> None:
    _renamed_ur10e(tmp_path)
    renamed = compile_scene(load_task(_task(tmp_path, ROBOT_BLOCK)))
    original = compile_scene(load_task(TASKS / "plate_transport.yaml"))
    assert renamed.robot.arm_joints == ("j1", "j2", "j3", "j4", "j5", "j6")
    assert renamed.robot.tcp_frame == "mosaic_tcp"
    rng = np.random.default_rng(3)
    for _ in range(5):
        state = original.start_state().replace(q_arm=rng.uniform(-2, 2, 6))
        a, b = original.create_context(), renamed.create_context()
        original.write_state(a, state)
        renamed.write_state(b, state)
        np.testing.assert_allclose(renamed.X_WT(b).GetAsMatrix4(),
                                   original.X_WT(a).GetAsMatrix4(), atol=1e-12)


def test_every_name_the_model_lacks_is_one_located_issue(tmp_path: Path) -> None:
    path = _renamed_ur10e(tmp_path)
    text = path.read_text().replace("j5, j6]", "j5, j7]").replace("frame: flange", "frame: flang")
    path.write_text(text)
    loaded = load_task(_task(tmp_path, ROBOT_BLOCK))
    with pytest.raises(SceneError) as info:
        compile_scene(loaded)
    issues = {i.code: i for i in info.value.issues}
    assert set(issues) == {"unknown_joint", "unknown_frame"}
    joint = issues["unknown_joint"]
    assert str(joint.location) == f"{path}:4:34"
    assert "no joint 'j7'; did you mean 'j6'?" in joint.message
    frame = issues["unknown_frame"]
    assert "no frame 'flang'; did you mean 'flange'?" in frame.message
    assert str(frame.location) == f"{path}:8:14"


def test_a_task_package_map_reaches_a_distributions_model(tmp_path: Path) -> None:
    described = """\
    robot:
      description:
        name: my_panda
        file: package://example-robot-data/robots/panda_description/urdf/panda.urdf
        base_link: panda_link0
        arm_joints: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5,
                     panda_joint6, panda_joint7]
        gripper: {joints: [panda_finger_joint1, panda_finger_joint2]}
        tcp: {frame: panda_hand_tcp}
        home_deg: [0, -45, 0, -135, 0, 90, 45]
      base: {xyz: [0.0, 0.0, 0.75]}
    """
    packages = ("packages:\n  example-robot-data: {distribution: example-robot-data, "
                "path: cmeel.prefix/share/example-robot-data}\n")
    loaded = load_task(_task(tmp_path, described, packages))
    scene = compile_scene(loaded)
    assert scene.robot.name == "my_panda" and scene.n_arm == 7
    assert loaded.robot is not None and loaded.robot.model_file.name == "panda.urdf"


def test_the_model_file_of_a_task_stays_inside_the_root(tmp_path: Path) -> None:
    _renamed_ur10e(tmp_path)
    block = ROBOT_BLOCK + "  file: ../../elsewhere/arm.urdf\n"
    with pytest.raises(MosaicError) as info:
        load_task(_task(tmp_path, block))
    assert info.value.code == "path_outside_root"


DIRECTIVES = """
  directives:
    - add_model:
        name: crate
        file: {file}
        default_free_body_pose:
          box_link: {{translation: [0.6, -0.3, 0.78]}}
"""


@pytest.mark.parametrize("how", ["relative", "package"])
def test_a_free_directive_body_becomes_an_object(tmp_path: Path, how: str) -> None:
    (tmp_path / "models").mkdir()
    (tmp_path / "models" / "box.sdf").write_text(
        (REPO / "tests" / "scene" / "broken" / "box.sdf").read_text())
    name = "models/box.sdf" if how == "relative" else "package://props/box.sdf"
    text = (TASKS / "plate_transport.yaml").read_text()
    text = text.replace("  regions:\n", DIRECTIVES.format(file=name).lstrip("\n") + "  regions:\n")
    text += "packages:\n  props: models\n"
    (tmp_path / ".mosaic-root").touch()
    (tmp_path / "task.yaml").write_text(text)
    scene = compile_scene(load_task(tmp_path / "task.yaml"))
    assert scene.object_names == ("plate", "crate")
    start = scene.start_state()
    np.testing.assert_allclose(start.position("crate"), [0.6, -0.3, 0.78])
    assert scene.loaded.task.scene.objects["crate"].box == pytest.approx((0.06, 0.06, 0.06))
    # The planning plants weld it where a state puts it (this raised on a zero quaternion).
    from mosaic_spec.motion.planner import MotionPlanner

    motion = MotionPlanner(scene.loaded, scene.geometry)
    assert motion.clearance(start, start.q_arm)[0] > 0


def test_a_models_own_weld_to_world_is_replaced_by_the_base_pose() -> None:
    """example-robot-data's UR10 welds base_link to a link named "world" (Drake's world)."""
    from importlib.metadata import distribution

    from pydrake.math import RigidTransform
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant

    from mosaic_spec.scene._robot_plant import _weld_base
    from mosaic_spec.scene.meshes import model_with_drake_meshes

    share = Path(str(distribution("example-robot-data").locate_file(
        "cmeel.prefix/share/example-robot-data")))
    urdf = share / "robots" / "ur_description" / "urdf" / "ur10_robot.urdf"
    model = model_with_drake_meshes(
        urdf, lambda raw: share / raw.removeprefix("package://example-robot-data/"))
    plant = MultibodyPlant(2e-3)
    parser = Parser(plant)
    parser.package_map().Add("example-robot-data", str(share))
    (instance,) = parser.AddModels(str(model))
    X_WBase = RigidTransform([0.1, 0.2, 0.75])
    _weld_base(plant, instance, "base_link", X_WBase)
    plant.Finalize()
    context = plant.CreateDefaultContext()
    base = plant.GetBodyByName("base_link", instance)
    np.testing.assert_allclose(plant.EvalBodyPoseInWorld(context, base).translation(),
                               [0.1, 0.2, 0.75])
    assert plant.num_positions() == 6


@pytest.mark.slow
def test_the_derived_panda_gains_hold_home() -> None:
    """Gains from the mass matrix (no tuning) keep the Panda's tcp at home under gravity."""
    from mosaic_spec.sim.rollout import Simulation

    scene = compile_scene(load_task(TASKS / "panda_plate_transport.yaml"))
    start = scene.start_state()
    before = scene.create_context()
    end = Simulation(scene).hold(start, 1.0).end
    after = scene.create_context()
    scene.write_state(after, end)
    drift = np.linalg.norm(scene.X_WT(after).translation() - scene.X_WT(before).translation())
    assert drift < 2e-3, f"the tcp moved {drift * 1000:.2f} mm in 1 s at home"


def test_packages_register_robots_through_entry_points(tmp_path: Path, monkeypatch) -> None:
    from importlib.metadata import EntryPoint

    from mosaic_spec.spec import robots as registry

    described = _renamed_ur10e(tmp_path)
    module = tmp_path / "my_robots.py"
    module.write_text(f"from pathlib import Path\nARM = Path({str(described)!r})\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    point = EntryPoint("renamed_arm", "my_robots:ARM", registry.ROBOT_ENTRY_POINTS)
    monkeypatch.setattr("mosaic_spec.registry.entry_points",
                        lambda group: [point] if group == registry.ROBOT_ENTRY_POINTS else [])
    monkeypatch.setattr(registry.ROBOTS, "_loaded", False)
    monkeypatch.setattr(registry.ROBOTS, "_entries", dict(registry.ROBOTS._entries))
    path, origin = registry.robot_files()["renamed_arm"]
    assert path == described and "my_robots:ARM" in origin
    block = ROBOT_BLOCK.replace("description: arm.robot.yaml", "model: renamed_arm")
    scene = compile_scene(load_task(_task(tmp_path, block)))
    assert scene.robot.name == "renamed_arm"


def test_the_default_robots_home_is_the_one_its_description_gives(tmp_path: Path) -> None:
    # The spec model fills in no robot's home (it knows no robot): the loader reads it
    # from the description file of the robot the task names, the default one included.
    from mosaic_spec.spec.models import RobotSpec
    from mosaic_spec.spec.robots import load_robot_file, robot_file

    assert RobotSpec().home_deg == ()
    described = load_robot_file(robot_file("ur10e_gripper")).description
    block = "robot:\n  base: {xyz: [0.0, 0.0, 0.75], rpy_deg: [0, 0, 180]}\n"  # no model, no home
    loaded = load_task(_task(tmp_path, block))
    assert loaded.task.scene.robot.home_deg == tuple(described.home_deg)
