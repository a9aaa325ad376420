"""A task compiled into a Drake scene, and the checks a compiled scene must pass.

* :mod:`~mosaic_spec.scene.compiler`: the simulation diagram (plant, scene graph,
  joint command sources) and the planning plants of motion queries;
* :mod:`~mosaic_spec.scene.robots`: the compiled robot (``RobotModel``): names checked
  against its model, gains, reach and jaw geometry;
* :mod:`~mosaic_spec.scene.meshes`: meshes Drake cannot read, converted to OBJ and cached;
* :mod:`~mosaic_spec.scene.checks`: start penetration, joint limits, objects at rest;
* :mod:`~mosaic_spec.scene.describe`: a text summary of a compiled scene.

The names below are imported from their submodule on first use: most need
pydrake, which ``mosaic --help`` and ``mosaic validate --no-scene`` never load.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from mosaic_spec._lazy import lazy_getattr

if TYPE_CHECKING:
    from mosaic_spec.scene._robot_plant import get_model
    from mosaic_spec.scene.checks import (
        SceneChecks,
        check_home_configuration,
        check_objects_at_rest,
        check_start_penetration,
    )
    from mosaic_spec.scene.compiler import (
        CompiledScene,
        HeldObject,
        PlantParts,
        build_planning_plant,
        compile_scene,
        pose_to_rigid_transform,
        rigid_transform_to_pose,
    )
    from mosaic_spec.scene.describe import describe_scene
    from mosaic_spec.scene.robots import MODELS_DIR, RobotModel, shipped_models

_HOME_OF = {
    "CompiledScene": "mosaic_spec.scene.compiler",
    "HeldObject": "mosaic_spec.scene.compiler",
    "PlantParts": "mosaic_spec.scene.compiler",
    "build_planning_plant": "mosaic_spec.scene.compiler",
    "compile_scene": "mosaic_spec.scene.compiler",
    "pose_to_rigid_transform": "mosaic_spec.scene.compiler",
    "rigid_transform_to_pose": "mosaic_spec.scene.compiler",
    "MODELS_DIR": "mosaic_spec.scene.robots",
    "RobotModel": "mosaic_spec.scene.robots",
    "get_model": "mosaic_spec.scene._robot_plant",
    "shipped_models": "mosaic_spec.scene.robots",
    "SceneChecks": "mosaic_spec.scene.checks",
    "check_home_configuration": "mosaic_spec.scene.checks",
    "check_objects_at_rest": "mosaic_spec.scene.checks",
    "check_start_penetration": "mosaic_spec.scene.checks",
    "describe_scene": "mosaic_spec.scene.describe",
}

__all__ = [
    "MODELS_DIR",
    "CompiledScene",
    "HeldObject",
    "PlantParts",
    "RobotModel",
    "SceneChecks",
    "build_planning_plant",
    "check_home_configuration",
    "check_objects_at_rest",
    "check_start_penetration",
    "compile_scene",
    "describe_scene",
    "get_model",
    "pose_to_rigid_transform",
    "rigid_transform_to_pose",
    "shipped_models",
]


__getattr__ = lazy_getattr(__name__, _HOME_OF)
