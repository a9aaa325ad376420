"""A skill's motion as a table: keyframes and timings in, one arm-and-gripper command out.

A skill lists its steps (free moves to tool poses, straight moves, jaw moves, holds,
and when an object rides in the gripper) and :func:`compose` plans each in turn from
where the last one ended::

    steps = [Grip(0.02, 0.3),
             Free("above", X_above),
             Straight("down", X_touch, speed_m_s=0.05),
             Straight("drag", X_end, speed_m_s=0.08),
             Straight("up", X_up, speed_m_s=0.1),
             Hold(0.2)]
    plan = compose(context, state, steps, rng)
    if isinstance(plan, Failure): ...   # plan.reason, plan.message name the step

A free move solves a collision-free IK of its keyframe and a collision-free motion
to it (``ik_failed`` / ``trajopt_failed``); a straight move follows the tool line
(``ik_failed`` where it breaks off). Planning sees the jaws where the last
:class:`Grip` put them and an :class:`Attach`-ed object welded to the tool.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from mosaic_spec.reasons import Reason
from mosaic_spec.sdk._commands import CommandBuilder
from mosaic_spec.state import WorldState
from mosaic_spec.trajectory import JointTrajectory

if TYPE_CHECKING:
    from pydrake.math import RigidTransform

    from mosaic_spec.scene.compiler import HeldObject
    from mosaic_spec.sdk._services import SkillContext

__all__ = ["Attach", "Composed", "Detach", "Failure", "Free", "Grip", "Hold", "Step",
           "Straight", "compose"]


@dataclass(frozen=True)
class Free:
    """A collision-free move to a tool pose (IK of the keyframe, then trajectory
    optimisation from where the arm is).

    Attributes:
        name: The keyframe's name, for messages ("pre-grasp").
        X_WT: The tool's pose in the world.
    """

    name: str
    X_WT: RigidTransform


@dataclass(frozen=True)
class Straight:
    """A straight tool-frame line to a pose.

    Attributes:
        name: The keyframe's name, for messages.
        X_WT: The tool's pose in the world at the end of the line.
        speed_m_s: Tool speed along the line, m/s.
    """

    name: str
    X_WT: RigidTransform
    speed_m_s: float = 0.05


@dataclass(frozen=True)
class Grip:
    """Every jaw to ``opening_m`` (metres from the centre) over ``duration_s``; arm still."""

    opening_m: float
    duration_s: float


@dataclass(frozen=True)
class Hold:
    """Keep the last command for ``duration_s`` seconds."""

    duration_s: float


@dataclass(frozen=True)
class Attach:
    """From here on, plan with ``obj`` welded to the tool where it is now (it is held)."""

    obj: str


@dataclass(frozen=True)
class Detach:
    """From here on, plan without a held object (it was let go at ``X_WO``, a 7-vector
    pose, or where the planning world has it when None)."""

    X_WO: np.ndarray | None = None


Step = Free | Straight | Grip | Hold | Attach | Detach
"""One row of a motion table."""


@dataclass(frozen=True)
class Failure:
    """Why a motion table could not be planned: a typed reason and which step.

    Attributes:
        reason: ``ik_failed`` or ``trajopt_failed``.
        message: The step's name and the planner's numbers.
        solve_time_s: Wall time spent planning before it failed.
    """

    reason: Reason
    message: str
    solve_time_s: float


@dataclass(frozen=True)
class Composed:
    """A planned motion table.

    Attributes:
        command: The commanded arm and gripper trajectory, from the start state's joints.
        solve_time_s: Wall time spent in IK and trajectory optimisation.
    """

    command: JointTrajectory
    solve_time_s: float


def compose(context: SkillContext, state: WorldState, steps: Sequence[Step],
            rng: np.random.Generator) -> Composed | Failure:
    """Plan a motion table from ``state``: each step starts where the last one ended.

    Args:
        context: The scene services.
        state: The world the motion starts from (arm, jaws, objects).
        steps: The table.
        rng: Source of IK restarts.

    Returns:
        The command, or the first step that failed with its reason.
    """
    t0 = time.perf_counter()
    builder = CommandBuilder(state.q_arm, state.q_gripper)
    world = state
    held: HeldObject | None = context.held(state)
    for step in steps:
        if isinstance(step, Grip):
            builder.grip(step.opening_m, step.duration_s)
            world = world.replace(q_gripper=np.full(len(world.q_gripper), step.opening_m))
        elif isinstance(step, Hold):
            builder.hold(step.duration_s)
        elif isinstance(step, Attach):
            world = world.replace(q_arm=builder.q_arm, grasped=step.obj)
            held = context.held(world)
        elif isinstance(step, Detach):
            if held is not None and step.X_WO is not None:
                world = world.with_objects(**{held.name: step.X_WO})
            world, held = world.replace(grasped=None), None
        elif isinstance(step, Free):
            answer = context.ik(world, step.X_WT, rng, held=held, q_seed=builder.q_arm)
            if answer.q_arm is None:
                return Failure(answer.reason or Reason.IK_FAILED,
                               f"{step.name}: {answer.message}", time.perf_counter() - t0)
            motion = context.plan(world, answer.q_arm, held=held, q_start=builder.q_arm)
            if motion.trajectory is None:
                return Failure(motion.reason or Reason.TRAJOPT_FAILED,
                               f"to {step.name}: {motion.message}", time.perf_counter() - t0)
            builder.move(motion.trajectory)
        else:
            motion = context.straight(world, builder.q_arm, step.X_WT,
                                      speed_m_s=step.speed_m_s, held=held)
            if motion.trajectory is None:
                return Failure(motion.reason or Reason.IK_FAILED,
                               f"{step.name}: {motion.message}", time.perf_counter() - t0)
            builder.move(motion.trajectory)
    return Composed(builder.build(), time.perf_counter() - t0)
