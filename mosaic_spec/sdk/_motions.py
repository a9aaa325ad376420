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

A free move solves a collision-free IK of its keyframe (or takes the joints it is
given) and a collision-free motion to it (``ik_failed`` / ``trajopt_failed``); a
straight move follows the tool line (``ik_failed`` where it breaks off). Each move
starts at the joints the last one reached: a free move's keyframe joints, a line's
last point. Planning sees the jaws where the last :class:`Grip` put them (a
:class:`Grasp` or :class:`Release` on an object leaves them as they were) and an
:class:`Attach`-ed object welded to the tool.

A skill's motion stage returns the composed table as a :class:`Motion`, with the
contact rules of its rollout; the base class simulates it and asks the skill's
judgement (``mosaic_spec.sdk.Skill.run``).
"""

from __future__ import annotations

import time
from collections.abc import Collection, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from mosaic_spec.reasons import Reason
from mosaic_spec.results import Theta
from mosaic_spec.sdk._commands import CommandBuilder
from mosaic_spec.state import WorldState
from mosaic_spec.trajectory import JointTrajectory

if TYPE_CHECKING:
    from pydrake.math import RigidTransform

    from mosaic_spec.scene.compiler import HeldObject
    from mosaic_spec.sdk._services import SkillContext

__all__ = ["Attach", "Composed", "Detach", "Failure", "Free", "Grasp", "Grip", "Hold", "Motion",
           "Release", "Step", "Straight", "compose"]


@dataclass(frozen=True)
class Free:
    """A collision-free move to a tool pose (IK of the keyframe, then a collision-free
    motion from where the arm is), or to given arm joints.

    Attributes:
        name: The keyframe's name, for messages ("pre-grasp").
        X_WT: The tool's pose in the world (None when ``q_arm`` is given).
        q_arm: The arm joints to move to, radians, when the skill solved them itself (a
            release configuration found by ``context.ik_in_box``); no IK is run then.
    """

    name: str
    X_WT: RigidTransform | None = None
    q_arm: np.ndarray | None = None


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
class Grasp:
    """Close the jaws on the object between them: every jaw commanded to ``opening_m``
    over ``duration_s``, arm still. The jaws stop at the object, so the motions after it
    are planned with the jaws where they were (the envelope they stay inside); the object
    rides along in planning only once :class:`Attach`-ed."""

    duration_s: float
    opening_m: float = 0.0


@dataclass(frozen=True)
class Release:
    """Open the jaws off a held object: every jaw commanded to ``opening_m`` over
    ``duration_s``, arm still. The motions after it are planned with the jaws as they were
    (the object drops away from them); :class:`Detach` says where it was let go."""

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


Step = Free | Straight | Grip | Grasp | Release | Hold | Attach | Detach
"""One row of a motion table."""


@dataclass(frozen=True)
class Failure:
    """Why a call's motion could not be planned: a typed reason and which step, or why the
    call is refused before planning.

    Attributes:
        reason: ``ik_failed`` or ``trajopt_failed`` for a step of a table;
            ``not_applicable`` for a refusal.
        message: The step's name and the planner's numbers.
        solve_time_s: Wall time spent planning before it failed.
        theta: The parameters as the call used them, when it added to them (what it
            chose); the call's own when None.
        start: The world the call was refused in, when not the one it was given (a
            generator's island).
    """

    reason: Reason
    message: str
    solve_time_s: float = 0.0
    theta: Theta | None = None
    start: WorldState | None = None


@dataclass(frozen=True)
class Composed:
    """A planned motion table.

    Attributes:
        command: The commanded arm and gripper trajectory, from the start state's joints.
        solve_time_s: Wall time spent in IK and trajectory optimisation.
    """

    command: JointTrajectory
    solve_time_s: float


@dataclass(frozen=True)
class Motion:
    """A call's motion, planned and not yet simulated: what a skill's motion stage returns.

    Attributes:
        command: The commanded arm and gripper trajectory, from ``start``'s joints.
        solve_time_s: Wall time spent planning it.
        touching: Objects the robot may touch in the rollout; any other contact fails it as
            ``collision``.
        still: Objects that must not move in the rollout (``collision`` if they do).
        theta: The parameters as the call used them, when it added to them (what it chose
            from them, e.g. ``target_x``): the result records these; the call's own when
            None.
        start: The world the command starts from when the stage chose it (a generator's
            island); the call's start when None.
        expect: What the judgement checks, as the skill computed it while planning (its
            own type; None when the judgement needs nothing).
    """

    command: JointTrajectory
    solve_time_s: float = 0.0
    touching: tuple[str, ...] = ()
    still: tuple[str, ...] = ()
    theta: Theta | None = None
    start: WorldState | None = None
    expect: Any = None

    @classmethod
    def compose(cls, context: SkillContext, start: WorldState, steps: Sequence[Step],
                rng: np.random.Generator, *, touching: Collection[str] = (),
                still: Collection[str] = (), theta: Theta | None = None,
                island: WorldState | None = None, expect: Any = None) -> Motion | Failure:
        """The motion of a table of steps from ``start`` (:func:`compose`), with the
        contact rules of its rollout; or the step that failed (carrying ``theta`` and
        ``island``, so that the result records them).

        Args:
            context: The scene services.
            start: The world the motion starts from.
            steps: The table.
            rng: Source of IK restarts.
            touching: Objects the robot may touch.
            still: Objects that must not move.
            theta: The parameters as the call used them, if it added to them.
            island: ``start`` when the stage chose it (a generator's island), so that the
                result starts there.
            expect: What the judgement checks.
        """
        planned = compose(context, start, steps, rng)
        if isinstance(planned, Failure):
            return Failure(planned.reason, planned.message, planned.solve_time_s, theta,
                           island)
        return cls(planned.command, planned.solve_time_s, tuple(touching), tuple(still),
                   theta, island, expect)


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
    # Where the next move starts: the joints the last one reached (a free move's keyframe,
    # not the last knot of its timed path, which reaches it to rounding).
    q_arm = np.asarray(state.q_arm)
    for step in steps:
        if isinstance(step, Grip):
            builder.grip(step.opening_m, step.duration_s)
            world = world.replace(q_gripper=np.full(len(world.q_gripper), step.opening_m))
        elif isinstance(step, Grasp | Release):
            builder.grip(step.opening_m, step.duration_s)
        elif isinstance(step, Hold):
            builder.hold(step.duration_s)
        elif isinstance(step, Attach):
            world = world.replace(q_arm=q_arm, grasped=step.obj)
            held = context.held(world)
        elif isinstance(step, Detach):
            if held is not None and step.X_WO is not None:
                world = world.with_objects(**{held.name: step.X_WO})
            world, held = world.replace(grasped=None), None
        elif isinstance(step, Free):
            q_goal = step.q_arm
            if q_goal is None:
                if step.X_WT is None:
                    raise ValueError(f"free move '{step.name}' names neither a pose nor joints")
                answer = context.ik(world, step.X_WT, rng, held=held, q_seed=q_arm)
                if answer.q_arm is None:
                    return Failure(answer.reason or Reason.IK_FAILED,
                                   f"{step.name}: {answer.message}", time.perf_counter() - t0)
                q_goal = answer.q_arm
            motion = context.plan(world, q_goal, held=held, q_start=q_arm)
            if motion.trajectory is None:
                return Failure(motion.reason or Reason.TRAJOPT_FAILED,
                               f"to {step.name}: {motion.message}", time.perf_counter() - t0)
            builder.move(motion.trajectory)
            q_arm = np.asarray(q_goal)
        else:
            motion = context.straight(world, q_arm, step.X_WT,
                                      speed_m_s=step.speed_m_s, held=held)
            if motion.trajectory is None:
                return Failure(motion.reason or Reason.IK_FAILED,
                               f"{step.name}: {motion.message}", time.perf_counter() - t0)
            builder.move(motion.trajectory)
            q_arm = builder.q_arm
    return Composed(builder.build(), time.perf_counter() - t0)
