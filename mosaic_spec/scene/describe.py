"""A plain-text description of a compiled scene, for ``mosaic show``."""

from __future__ import annotations

import numpy as np

from mosaic_spec.scene.compiler import CompiledScene
from mosaic_spec.spec.compile_conditions import compile_condition
from mosaic_spec.spec.skill_refs import library_fits, library_resolutions
from mosaic_spec.spec.skill_use import library_use

__all__ = ["describe_scene"]


def _xyz(v: np.ndarray) -> str:
    return "[" + ", ".join(f"{x:.3f}" for x in v) + "]"


def describe_scene(scene: CompiledScene) -> str:
    """Robot joints and limits, fixtures, objects, regions and the goal, one per line."""
    task = scene.loaded.task
    plant, inst = scene.plant, scene.parts.robot_instance
    lines = [f"task {task.name}: {task.description.strip()}", "",
             f"robot {scene.robot.name} ({scene.robot.file.name}), "
             f"{plant.num_positions()} positions in the plant, time step "
             f"{plant.time_step()} s, contact model {task.scene.physics.contact_model}"]
    start = scene.start_state()
    q_cmd = np.concatenate([start.q_arm, start.q_gripper])
    for name, q in zip((*scene.robot.arm_joints, *scene.robot.gripper_joints), q_cmd,
                       strict=True):
        joint = plant.GetJointByName(name, inst)
        lo, hi = joint.position_lower_limits()[0], joint.position_upper_limits()[0]
        revolute = name in scene.robot.arm_joints
        unit, f = ("deg", np.degrees) if revolute else ("m", lambda x: x)
        lines.append(f"  joint {name:22s} start {f(q):8.3f} {unit}   limits "
                     f"[{f(lo):.3f}, {f(hi):.3f}] {unit}")
    lines.append("fixtures (welded):")
    for name, X in scene.geometry.X_WF.items():
        lines.append(f"  {name:12s} {task.scene.fixtures[name].shape_kind:9s} at {_xyz(X[:3])}")
    lines.append("objects (free):")
    for name in scene.object_names:
        spec = task.scene.objects[name]
        lines.append(f"  {name:12s} {spec.shape_kind:9s} {spec.mass:.3f} kg at "
                     f"{_xyz(start.position(name))}{'' if spec.movable else '  (not movable)'}")
    lines.append("regions:")
    for name, box in scene.geometry.regions.items():
        lines.append(f"  {name:12s} from {_xyz(box.lo)} to {_xyz(box.hi)}")
    goal = compile_condition(task.goal, scene.geometry)
    lines.append(f"goal: {goal.text}")
    lines.append(f"  holds at the start: {goal.holds(start)}, distance "
                 f"{goal.distance(start):.3f}")
    library = task.library()
    lines.append(f"skills ({library.library}):")
    chosen = library_resolutions(scene.loaded, scene.geometry)
    fits = library_fits(scene.loaded, scene.geometry)
    uses = library_use(scene.loaded, scene.geometry)
    for name, skill in library.skills.items():
        lines.append(f"  {name:12s} {skill.type:12s} {', '.join(skill.roles)}")
        use = uses.get(name)
        if use is not None and use.left_out is not None:
            lines.append(f"    left out of this task (never called): {use.left_out}")
            continue
        if use is not None:
            lines.append(f"    acts on: {', '.join(use.objects)}")
        lines += [f"    {resolution}" for resolution in chosen.get(name, [])]
        table = fits.get(name, {})
        if table:
            fitting = [obj for obj, why in table.items() if why is None]
            lines.append(f"    fits: {', '.join(fitting) if fitting else 'no object'}")
            lines += [f"    does not fit {obj}: {why}" for obj, why in table.items()
                      if why is not None]
    return "\n".join(lines)
