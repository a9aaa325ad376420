"""The task language: YAML tasks and skill libraries, validated without Drake.

* :mod:`~mosaic_spec.spec.models` and :mod:`~mosaic_spec.spec.conditions`: the
  pydantic models of a task, a skill library and a boundary condition;
* :mod:`~mosaic_spec.spec.loader`: loading, merging (``extends``) and validating
  files, every problem located at ``file:line:col``;
* :mod:`~mosaic_spec.spec.task_geometry`: the scene's poses, regions and top faces
  as numbers;
* :mod:`~mosaic_spec.spec.compile_conditions`: a condition as ``holds(state)`` and
  ``distance(state)``;
* :mod:`~mosaic_spec.spec.schema` and :mod:`~mosaic_spec.spec.reference`: the JSON
  Schemas and ``docs/spec-reference.md``.

This package imports neither pydrake nor torch. The names below are imported
from their submodule on first use, so that importing one submodule does not
load the others (the loader brings Jinja2 and the YAML parser).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from mosaic_spec._lazy import lazy_getattr

if TYPE_CHECKING:
    from mosaic_spec.spec.compile_conditions import CompiledCondition, compile_condition
    from mosaic_spec.spec.conditions import CONDITION_KEYS, Condition
    from mosaic_spec.spec.loader import (
        LoadedTask,
        SourceMap,
        find_root,
        load_library,
        load_task,
        parse_set_options,
    )
    from mosaic_spec.spec.models import (
        SPEC_VERSION,
        Body,
        BoxRegion,
        Capsule,
        Cylinder,
        FixtureSpec,
        Inertia,
        Mesh,
        ObjectSpec,
        OnRegion,
        OpenBox,
        PhysicsConfig,
        PlannerConfig,
        Pose,
        Region,
        RobotSpec,
        Scene,
        SkillLibrary,
        SkillSpec,
        Sphere,
        StartState,
        Task,
    )
    from mosaic_spec.spec.reference import render_reference
    from mosaic_spec.spec.schema import render_schemas, write_schemas
    from mosaic_spec.spec.task_geometry import (
        AxisAlignedBox,
        TaskGeometry,
        TopFace,
        body_points,
        pose_vector,
    )

_HOME_OF = {
    "SPEC_VERSION": "mosaic_spec.spec.models",
    "Body": "mosaic_spec.spec.models",
    "BoxRegion": "mosaic_spec.spec.models",
    "Capsule": "mosaic_spec.spec.models",
    "Cylinder": "mosaic_spec.spec.models",
    "FixtureSpec": "mosaic_spec.spec.models",
    "Inertia": "mosaic_spec.spec.models",
    "Mesh": "mosaic_spec.spec.models",
    "ObjectSpec": "mosaic_spec.spec.models",
    "OnRegion": "mosaic_spec.spec.models",
    "OpenBox": "mosaic_spec.spec.models",
    "PhysicsConfig": "mosaic_spec.spec.models",
    "PlannerConfig": "mosaic_spec.spec.models",
    "Pose": "mosaic_spec.spec.models",
    "Region": "mosaic_spec.spec.models",
    "RobotSpec": "mosaic_spec.spec.models",
    "Scene": "mosaic_spec.spec.models",
    "SkillLibrary": "mosaic_spec.spec.models",
    "SkillSpec": "mosaic_spec.spec.models",
    "Sphere": "mosaic_spec.spec.models",
    "StartState": "mosaic_spec.spec.models",
    "Task": "mosaic_spec.spec.models",
    "CONDITION_KEYS": "mosaic_spec.spec.conditions",
    "Condition": "mosaic_spec.spec.conditions",
    "LoadedTask": "mosaic_spec.spec.loader",
    "SourceMap": "mosaic_spec.spec.loader",
    "find_root": "mosaic_spec.spec.loader",
    "load_library": "mosaic_spec.spec.loader",
    "load_task": "mosaic_spec.spec.loader",
    "parse_set_options": "mosaic_spec.spec.loader",
    "AxisAlignedBox": "mosaic_spec.spec.task_geometry",
    "TaskGeometry": "mosaic_spec.spec.task_geometry",
    "TopFace": "mosaic_spec.spec.task_geometry",
    "body_points": "mosaic_spec.spec.task_geometry",
    "pose_vector": "mosaic_spec.spec.task_geometry",
    "CompiledCondition": "mosaic_spec.spec.compile_conditions",
    "compile_condition": "mosaic_spec.spec.compile_conditions",
    "render_schemas": "mosaic_spec.spec.schema",
    "write_schemas": "mosaic_spec.spec.schema",
    "render_reference": "mosaic_spec.spec.reference",
}

__all__ = [
    "CONDITION_KEYS",
    "SPEC_VERSION",
    "AxisAlignedBox",
    "Body",
    "BoxRegion",
    "Capsule",
    "CompiledCondition",
    "Condition",
    "Cylinder",
    "FixtureSpec",
    "Inertia",
    "LoadedTask",
    "Mesh",
    "ObjectSpec",
    "OnRegion",
    "OpenBox",
    "PhysicsConfig",
    "PlannerConfig",
    "Pose",
    "Region",
    "RobotSpec",
    "Scene",
    "SkillLibrary",
    "SkillSpec",
    "SourceMap",
    "Sphere",
    "StartState",
    "Task",
    "TaskGeometry",
    "TopFace",
    "body_points",
    "compile_condition",
    "find_root",
    "load_library",
    "load_task",
    "parse_set_options",
    "pose_vector",
    "render_reference",
    "render_schemas",
    "write_schemas",
]


__getattr__ = lazy_getattr(__name__, _HOME_OF)
