"""The face for skill authors: everything a skill needs, from one module.

A skill library imports ``mosaic_spec.sdk`` and nothing else of mosaic-spec::

    from mosaic_spec.sdk import (Connector, Free, Grip, Motion, SceneRef, SkillDeclaration,
                                 SkillParams, Straight, ThetaRange, from_task)

    class NudgeParams(SkillParams):
        object: Annotated[str, SceneRef("object", resolve="goal_object")] = from_task()
        distance_m: float = 0.05

    # declarations.py: read without Drake by `mosaic skills list` and `validate`
    NUDGE = SkillDeclaration(implementation="my_pkg.nudge:Nudge", params=NudgeParams,
                             roles=("connector",), summary="Nudge a plate.",
                             theta_space=lambda p: {"u": ThetaRange(0.0, 1.0)})

    # nudge.py: the stages of a call, which the template method connect() runs
    class Nudge(Connector[NudgeParams]):
        def precheck(self, start, target): ...           # a refusal, or None
        def motion(self, start, target, theta, rng):     # the keyframes
            return Motion.compose(self.context, start, [Grip(...), Free(...), ...], rng,
                                  touching=(self.p.object,))
        def judge(self, start, target, motion, end): ... # a reason, or None

and registers it with one entry point, ``[project.entry-points."mosaic_spec.skills"]
nudge = "my_pkg.declarations:NUDGE"``. The declaration says once what the type is
(params, roles, summary, parameter space, checkpoint files); the base class validates
and resolves the params before the skill sees them (``self.p.object`` is a ``str``),
the roles follow from the base classes, ``theta_space()`` and ``sample_theta()``
default to the declared space, and the template methods ``generate`` and ``connect``
run the stages: precheck, motion, rollout, judgement, ending in a keyword-only
``SkillResult``.

What it holds:

* the base classes :class:`Generator`, :class:`Connector`, :class:`SkillParams`, the
  declaration :class:`SkillDeclaration`, and :func:`from_task`, the default of a param
  the base class resolves (a :class:`SceneRef` with a rule, or a :class:`RobotDefault`);
* the values at the planner boundary: :class:`SkillResult`, :data:`Theta`,
  :class:`ThetaRange`, :data:`ThetaSpace`, :data:`Target`, :data:`Role`, :class:`Reason`,
  :class:`WorldState`, :class:`JointTrajectory`, and conditions (:class:`CompiledCondition`);
* :class:`SceneRef`, which marks a params field that names an object, fixture or region;
* the scene services of :class:`SkillContext` (poses, free space, IK, motion, rollouts,
  held objects) and the robot model they read (``context.robot``);
* the motion table: :func:`compose` turns keyframes (:class:`Free`, :class:`Straight`)
  and timings (:class:`Grip`, :class:`Grasp`, :class:`Release`, :class:`Hold`,
  :class:`Attach`, :class:`Detach`) into one arm-and-gripper command, or a
  :class:`Failure` with a typed reason; :class:`Motion` is that command with its
  rollout's contact rules, what a skill's motion stage returns; :func:`concatenate`
  joins the commands of successive rollouts (``SkillResult.from_rollouts`` does it for
  a result);
* pose helpers: :func:`tool_down` (the tool pointing down at a yaw) and :func:`yaw_of`
  (a body's heading from its quaternion);
* pose helpers that need Drake (``RigidTransform``, ``RotationMatrix``,
  ``pose_to_rigid_transform``, ``rigid_transform_to_pose``), imported on first use;
* the types the services answer with, for annotations: :class:`TaskGeometry` (with
  :class:`TopFace` and :class:`AxisAlignedBox`), and, imported on first use,
  :class:`Rollout`, :class:`IkResult` and :class:`MotionResult`;
* :class:`CheckpointError`, what a declaration's ``check_checkpoint`` raises for a file
  the skill cannot load;
* for tests and demonstrations, :func:`load_task` (a task file, as ``mosaic`` reads it:
  ``SkillContext.for_task(load_task(path))``), and pydantic's ``Field`` for params.

Importing this module imports neither pydrake nor torch.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from pydantic import Field

from mosaic_spec._lazy import lazy_getattr
from mosaic_spec.errors import CheckpointError
from mosaic_spec.reasons import Reason
from mosaic_spec.registry import SKILLS, Declaration
from mosaic_spec.results import (
    Role,
    SkillResult,
    Target,
    Theta,
    ThetaRange,
    ThetaSpace,
)
from mosaic_spec.sdk._base import Connector, Generator, Skill, SkillParams
from mosaic_spec.sdk._commands import CommandBuilder
from mosaic_spec.sdk._declaration import SkillDeclaration, from_task
from mosaic_spec.sdk._motions import (
    Attach,
    Composed,
    Detach,
    Failure,
    Free,
    Grasp,
    Grip,
    Hold,
    Motion,
    Release,
    Step,
    Straight,
    compose,
)
from mosaic_spec.sdk._poses import tool_down, yaw_of
from mosaic_spec.sdk._services import SkillContext
from mosaic_spec.spec.compile_conditions import CompiledCondition
from mosaic_spec.spec.free_space import Footprint
from mosaic_spec.spec.loader import load_task
from mosaic_spec.spec.scene_markers import RobotDefault, SceneRef
from mosaic_spec.spec.task_geometry import AxisAlignedBox, TaskGeometry, TopFace
from mosaic_spec.state import WorldState, state_distance
from mosaic_spec.trajectory import JointTrajectory, concatenate

if TYPE_CHECKING:
    from pydrake.math import RigidTransform, RotationMatrix

    from mosaic_spec.motion.planner import IkResult, MotionResult
    from mosaic_spec.scene.compiler import (
        HeldObject,
        pose_to_rigid_transform,
        rigid_transform_to_pose,
    )
    from mosaic_spec.scene.robots import RobotModel
    from mosaic_spec.sim.rollout import ContactRules, Rollout

__all__ = [
    "Attach",
    "AxisAlignedBox",
    "CheckpointError",
    "CommandBuilder",
    "CompiledCondition",
    "Composed",
    "Connector",
    "ContactRules",
    "Detach",
    "Failure",
    "Field",
    "Footprint",
    "Free",
    "Generator",
    "Grasp",
    "Grip",
    "HeldObject",
    "Hold",
    "IkResult",
    "JointTrajectory",
    "Motion",
    "MotionResult",
    "Reason",
    "Release",
    "RigidTransform",
    "RobotDefault",
    "RobotModel",
    "Role",
    "Rollout",
    "RotationMatrix",
    "SceneRef",
    "Skill",
    "SkillContext",
    "SkillDeclaration",
    "SkillParams",
    "SkillResult",
    "Step",
    "Straight",
    "Target",
    "TaskGeometry",
    "Theta",
    "ThetaRange",
    "ThetaSpace",
    "TopFace",
    "WorldState",
    "builtin_skill",
    "compose",
    "concatenate",
    "from_task",
    "load_task",
    "pose_to_rigid_transform",
    "rigid_transform_to_pose",
    "state_distance",
    "tool_down",
    "yaw_of",
]


def builtin_skill(name: str) -> Declaration:
    """A built-in skill type's declaration (``"edge_pick"``), to build a type on it: its
    params model to extend, its implementation to reuse. Loads no plug-in, so a plug-in's
    declarations module may call it while it is being loaded.

    Raises:
        PluginError: ``name`` is not a built-in skill type.
    """
    return SKILLS.builtin(name)


__getattr__ = lazy_getattr(__name__, {
    "RigidTransform": "pydrake.math",
    "RotationMatrix": "pydrake.math",
    "HeldObject": "mosaic_spec.scene.compiler",
    "pose_to_rigid_transform": "mosaic_spec.scene.compiler",
    "rigid_transform_to_pose": "mosaic_spec.scene.compiler",
    "RobotModel": "mosaic_spec.scene.robots",
    "ContactRules": "mosaic_spec.sim.rollout",
    "Rollout": "mosaic_spec.sim.rollout",
    "IkResult": "mosaic_spec.motion.planner",
    "MotionResult": "mosaic_spec.motion.planner",
})
