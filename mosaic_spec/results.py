"""The values at the planner boundary: what a skill call returns, and what it is called with.

These sit below both skills and planners: a skill returns a :class:`SkillResult`, a
planner reads one, and neither imports the other. ``Theta`` and its declared space
(:data:`ThetaSpace`) are the parameters a planner samples or searches over;
``Target`` is what a connector must reach; ``Role`` is the part a skill plays.
"""

from __future__ import annotations

import functools
import sysconfig
import traceback
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Literal

import numpy as np

from mosaic_spec.errors import MosaicError
from mosaic_spec.reasons import Reason
from mosaic_spec.spec.compile_conditions import CompiledCondition
from mosaic_spec.state import WorldState
from mosaic_spec.trajectory import JointTrajectory, concatenate

if TYPE_CHECKING:
    from mosaic_spec.sim.rollout import Rollout

__all__ = ["Role", "SkillCrash", "SkillId", "SkillResult", "Target", "Theta", "ThetaRange",
           "ThetaSpace"]

Role = Literal["generator", "connector"]
Theta = dict[str, float]
"""Sampled skill parameters, by name (SI units)."""


@dataclass(frozen=True)
class ThetaRange:
    """The range one entry of theta is drawn from.

    Attributes:
        low: Smallest value (SI units, as the entry itself).
        high: Largest value.
        integer: Whether the entry takes whole numbers only (an index, e.g. a table edge).
    """

    low: float
    high: float
    integer: bool = False


ThetaSpace = dict[str, ThetaRange]
"""A skill's declared parameter space: the range of every entry of theta, by name."""
Target = WorldState | CompiledCondition
"""What a connector must reach: a state (matched on objects and grasp) or a condition."""


@functools.total_ordering
@dataclass(frozen=True)
class SkillId:
    """Who a planner calls: a library skill, and the object it acts on when each call of the
    skill chooses its object (``transport[can]`` is ``transport`` acting on ``can``; an arm
    of the oracle, a key of the problem's skills).

    Built once, where the runtime builds the skills
    (:func:`~mosaic_spec.runtime.task.build_skills`);
    its text is read back only at a file's boundary (:meth:`parse`). ``str()`` gives the
    spelling plan files, traces and reports use, and ids sort as their spelling does.

    Attributes:
        skill: The skill's name in the library.
        object: The object this instance acts on; None for a skill that names its object
            in its params, or has none.
    """

    skill: str
    object: str | None = None

    def __str__(self) -> str:
        return self.skill if self.object is None else f"{self.skill}[{self.object}]"

    def __format__(self, spec: str) -> str:
        return format(str(self), spec)

    def __lt__(self, other: SkillId) -> bool:
        return str(self) < str(other)

    @classmethod
    def parse(cls, text: str) -> SkillId:
        """The id a spelling names (a plan file's or a trace's ``skill``): ``transport[can]``
        is ``SkillId("transport", "can")``, a plain name its own skill with no object."""
        if text.endswith("]") and "[" in text:
            skill, _, obj = text[:-1].partition("[")
            return cls(skill, obj)
        return cls(text)


# Packages whose frames are never the line to fix in a skill: the libraries skills call.
_LIBRARIES = frozenset({"pydantic", "pydantic_core", "numpy", "scipy", "pydrake", "torch",
                        "cvxpy", "yaml", "jinja2", "ray"})


@functools.lru_cache(maxsize=512)
def _library_file(filename: str) -> bool:
    """Whether a traceback's file belongs to Python itself or to one of ``_LIBRARIES``."""
    path = Path(filename).resolve()
    stdlib = Path(sysconfig.get_paths()["stdlib"]).resolve()
    if path.is_relative_to(stdlib) and "site-packages" not in path.parts:
        return True
    parts = path.parts
    return any(parts[i] in ("site-packages", "dist-packages") and parts[i + 1] in _LIBRARIES
               for i in range(len(parts) - 1))


@dataclass(frozen=True)
class SkillCrash:
    """What a skill call raised instead of returning a result: a bug or a configuration
    mistake, never an outcome of the physics.

    Attributes:
        error_type: The exception's class name, e.g. ``KeyError``.
        message: The exception's message.
        where: ``file:line`` of the innermost frame that raised it.
        traceback: The whole formatted traceback.
        mistake: Whether it is a ``MosaicError`` (a configuration mistake the user can
            fix); anything else is a bug.
    """

    error_type: str
    message: str
    where: str
    traceback: str
    mistake: bool = False

    @classmethod
    def of(cls, exc: BaseException) -> SkillCrash:
        """The crash an exception describes: where it was raised, and its traceback.

        ``where`` is the innermost frame of code that calls libraries, not of a library: a
        skill that passed pydantic or numpy a bad value is located at its own line (with
        the library's frame after it), since that is the line to fix."""
        frames = traceback.extract_tb(exc.__traceback__)
        if not frames:
            where = "?"
        else:
            last = frames[-1]
            own = next((f for f in reversed(frames) if not _library_file(f.filename)), last)
            where = f"{own.filename}:{own.lineno}"
            if own is not last:
                where += f" (raised in {last.filename}:{last.lineno})"
        return cls(type(exc).__name__, str(exc), where,
                   "".join(traceback.format_exception(exc)), isinstance(exc, MosaicError))

    @property
    def signature(self) -> tuple[str, str]:
        """What makes two crashes "the same": the exception type and where it was raised
        (the message may carry numbers that change from call to call)."""
        return self.error_type, self.where


@dataclass(kw_only=True)
class SkillResult:
    """The outcome of one skill call, successful or not; built with keywords only, or by
    :meth:`failure`, :meth:`rollout_failed`, :meth:`success` and :meth:`from_rollouts`.

    Attributes:
        skill: Name of the skill in the library.
        ok: Whether the simulated outcome is what the skill promised.
        reason: Why not, when not ok.
        message: Detail with the numbers behind the reason.
        start: The world the trajectory starts from.
        end: The simulated world at the end (None when nothing was simulated).
        trajectory: The commanded robot trajectory (None when planning failed).
        states: Simulated world states along the trajectory.
        times: Their times, seconds from the trajectory start.
        cost: Duration of the trajectory in seconds plus the skill's own penalty terms.
        theta: The parameters used.
        solve_time_s: Wall time spent in IK and trajectory optimisation.
        sim_wall_time_s: Wall time spent simulating (``Rollout.wall_time_s``; it was called
            ``sim_time_s`` here, the name ``Rollout`` gives simulated time).
        simulated_s: Simulated seconds (``Rollout.sim_time_s``).
        crash: What the call raised, when ``reason`` is ``internal``.
    """

    skill: str
    ok: bool
    reason: Reason | None
    message: str = ""
    start: WorldState
    end: WorldState | None = None
    trajectory: JointTrajectory | None = None
    states: list[WorldState] = field(default_factory=list)
    times: np.ndarray = field(default_factory=lambda: np.zeros(0))
    cost: float = float("inf")
    theta: Theta = field(default_factory=dict)
    solve_time_s: float = 0.0
    sim_wall_time_s: float = 0.0
    simulated_s: float = 0.0
    crash: SkillCrash | None = None

    @classmethod
    def failure(cls, skill: str, reason: Reason, message: str, start: WorldState,
                theta: Theta | None = None, solve_time_s: float = 0.0,
                rollout: Rollout | None = None,
                trajectory: JointTrajectory | None = None) -> SkillResult:
        """A failed result, keeping what was simulated for diagnosis."""
        result = cls(skill=skill, ok=False, reason=reason, message=message, start=start,
                     theta=dict(theta or {}), solve_time_s=solve_time_s, trajectory=trajectory)
        if rollout is not None:
            result.states, result.times = rollout.states, rollout.times
            result.end = rollout.end
            result.sim_wall_time_s, result.simulated_s = rollout.wall_time_s, rollout.sim_time_s
        return result

    @classmethod
    def rollout_failed(cls, skill: str, start: WorldState, theta: Theta, solve_time_s: float,
                       rollout: Rollout, trajectory: JointTrajectory | None) -> SkillResult:
        """A failed result carrying a failed rollout's reason and message (``rollout.ok`` is
        False, so it has a reason)."""
        assert rollout.reason is not None
        return cls.failure(skill, rollout.reason, rollout.message, start, theta, solve_time_s,
                           rollout, trajectory)

    @classmethod
    def success(cls, skill: str, start: WorldState, trajectory: JointTrajectory,
                rollout: Rollout, theta: Theta, solve_time_s: float,
                penalty: float = 0.0) -> SkillResult:
        """A successful result from its rollout."""
        return cls(skill=skill, ok=True, reason=None, start=start, end=rollout.end,
                   trajectory=trajectory, states=rollout.states, times=rollout.times,
                   cost=trajectory.duration + penalty, theta=dict(theta),
                   solve_time_s=solve_time_s, sim_wall_time_s=rollout.wall_time_s,
                   simulated_s=rollout.sim_time_s)

    @classmethod
    def from_rollouts(cls, *, skill: str, start: WorldState, theta: Theta,
                      commands: Sequence[JointTrajectory], rollouts: Sequence[Rollout],
                      solve_time_s: float, reason: Reason | None = None, message: str = "",
                      penalty: float = 0.0) -> SkillResult:
        """The result of a call that simulated several rollouts back to back (a leg after
        another, each planned from where the last one ended): their commands joined into
        the one trajectory the replay runs, their states on one timeline from the start.

        Args:
            skill: The skill's name.
            start: The world the first command starts from.
            theta: The parameters used.
            commands: Each rollout's command, in order (as many as ``rollouts``).
            rollouts: The rollouts, in order; the last one's end is the result's.
            solve_time_s: Wall time spent planning them all.
            reason: Why the call failed, or None for a success (which needs a rollout).
            message: The numbers behind ``reason``.
            penalty: Added to the joined command's duration in a success's cost.
        """
        if len(commands) != len(rollouts):
            raise ValueError(f"{len(commands)} commands for {len(rollouts)} rollouts")
        states: list[WorldState] = []
        times: list[float] = []
        for rollout in rollouts:
            offset = times[-1] if times else 0.0
            states += rollout.states
            times += [offset + float(t) for t in rollout.times]
        command = concatenate(list(commands)) if commands else None
        ok = reason is None and command is not None
        return cls(skill=skill, ok=ok, reason=reason, message=message, start=start,
                   end=rollouts[-1].end if rollouts else None, trajectory=command,
                   states=states, times=np.array(times),
                   cost=command.duration + penalty if ok and command is not None
                   else float("inf"),
                   theta=dict(theta), solve_time_s=solve_time_s,
                   sim_wall_time_s=sum(r.wall_time_s for r in rollouts),
                   simulated_s=sum(r.sim_time_s for r in rollouts))
