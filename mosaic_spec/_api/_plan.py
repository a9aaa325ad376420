"""``Plan``: a solve's outcome as an object, over the plan file that records it.

A :class:`Plan` holds the plan file's record (:class:`~mosaic_spec.runtime.plan_file.PlanFile`)
with its task's path made absolute, so that :meth:`Plan.save` can write it relative to
wherever it goes; everything a plan file carries is read from that record, and the
record is what is written. A plan made by :func:`~mosaic_spec._api._solve.solve` also
keeps its statistics and its end-to-end replay in memory.
"""

from __future__ import annotations

import os
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from mosaic_spec._api._task import Task
from mosaic_spec.errors import PlanFileError
from mosaic_spec.planners.stats import SkillStats, Stats
from mosaic_spec.planners.trace import TracedCall
from mosaic_spec.runtime.explain import Explanation, explain_record
from mosaic_spec.runtime.plan_file import PlanFile, PlanStepRecord, load_plan, plan_chain
from mosaic_spec.trajectory import JointTrajectory, concatenate
from mosaic_spec.verification import Verification

if TYPE_CHECKING:
    from pydrake.trajectories import PiecewisePolynomial

__all__ = ["Plan", "PlanTrajectory", "stats_from_json"]


@dataclass(frozen=True, eq=False)
class PlanTrajectory:
    """The plan's commanded joint trajectory, every step on one clock, as a robot takes it.

    Attributes:
        joint_names: The joint of each column of ``positions``: the arm joints, then the jaw
            joints.
        times: Knot times, seconds from the plan's start, strictly increasing, shape (N,).
        positions: Commanded position at each knot, shape (N, len(joint_names)): radians
            for revolute arm joints (metres for a prismatic one), metres from the centre
            for a jaw.
        n_arm: How many leading columns are arm joints.
        step_starts: When each step begins, seconds from the plan's start, shape (steps,).
        linear: One flag per interval between knots, shape (N-1,): True where the step
            commanded straight lines between its knots (a closed-loop skill's record)
            rather than the shape-preserving cubic; all False when empty.
    """

    joint_names: tuple[str, ...]
    times: np.ndarray
    positions: np.ndarray
    n_arm: int
    step_starts: np.ndarray = field(default_factory=lambda: np.zeros(0))
    linear: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=bool))

    @property
    def duration(self) -> float:
        """Length of the plan's motion, seconds."""
        return float(self.times[-1] - self.times[0])

    def position_of(self, joint: str) -> np.ndarray:
        """The column of one joint, shape (N,).

        Raises:
            KeyError: If the plan commands no such joint (the message names those it does).
        """
        if joint not in self.joint_names:
            raise KeyError(f"no joint '{joint}'; the plan commands {list(self.joint_names)}")
        return self.positions[:, self.joint_names.index(joint)]

    def to_piecewise_polynomial(self) -> PiecewisePolynomial:
        """The trajectory as the simulation tracks it: a shape-preserving cubic through the
        knots with zero end velocities, straight lines over the ``linear`` intervals
        (pydrake's ``PiecewisePolynomial``; a row per joint), ready for a
        ``TrajectorySource``."""
        from mosaic_spec.sim.rollout import command_polynomial

        return command_polynomial(JointTrajectory(self.times, self.positions, self.n_arm,
                                                  self.linear if len(self.linear) else False))


def stats_from_json(data: dict[str, Any]) -> Stats:
    """The :class:`~mosaic_spec.planners.stats.Stats` a plan file's ``stats`` was written
    from (the inverse of ``Stats.to_json``, to its rounding)."""
    per_skill = {
        name: SkillStats(calls=int(s.get("calls", 0)), successes=int(s.get("successes", 0)),
                         reasons=Counter(s.get("failure_reasons", {})),
                         solve_time_s=float(s.get("solve_time_s", 0.0)),
                         sim_time_s=float(s.get("sim_time_s", 0.0)),
                         simulated_s=float(s.get("simulated_s", 0.0)))
        for name, s in data.get("per_skill", {}).items()}
    split = data.get("time_split_s", {})
    return Stats(per_skill=per_skill, wall_time_s=float(data.get("wall_time_s", 0.0)),
                 evaluation_wall_s=float(split.get("evaluation_wall", 0.0)),
                 verifications=int(data.get("verifications", 0)),
                 verification_failures=list(data.get("verification_failures", [])))


class Plan:
    """A solve's outcome: the skill sequence, its trajectory, statistics and trace.

    Made by :func:`mosaic_spec.solve` or read by :meth:`Plan.load`. An unsolved plan is a
    plan too: it has no steps, and its :attr:`message`, :attr:`stats` and :attr:`trace` say
    what the solve tried.
    """

    def __init__(self, record: PlanFile, task_path: Path, *, allow_outside: bool = False,
                 stats: Stats | None = None, verification: Verification | None = None) -> None:
        """Wrap a plan record; ``task_path`` is where its task file is (absolute, or
        relative to the current folder). Use :func:`mosaic_spec.solve` or
        :meth:`Plan.load` rather than this."""
        self._task_path = Path(task_path).resolve()
        self.record: PlanFile = record.model_copy(update={"task": str(self._task_path)})
        """The plan file's record, the task's path absolute (``mosaic_spec.runtime.plan_file``)."""
        self._allow_outside = allow_outside
        self._stats = stats
        self._verification = verification

    @classmethod
    def load(cls, path: str | Path, *, allow_outside: bool = False) -> Plan:
        """Read a plan file (``mosaic solve --out``, or :meth:`save`).

        Args:
            path: The plan file.
            allow_outside: Let its task name files outside its library root, as the solve
                that made it did.

        Raises:
            PlanFileError: If it is missing, not JSON, or not a plan.
        """
        path = Path(path)
        record = load_plan(path)
        task = Path(record.task)
        if not task.is_absolute():
            task = path.parent / task
        return cls(record, task, allow_outside=allow_outside)

    def save(self, path: str | Path) -> Path:
        """Write the plan file (JSON; its schema is ``plan.schema.json``). The task is named
        relative to the file's folder, so a folder holding both can move.

        Returns:
            The path written.
        """
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        task = os.path.relpath(self._task_path, path.parent.resolve())
        record = self.record.model_copy(update={"task": task})
        path.write_text(record.model_dump_json(indent=1), encoding="utf-8")
        return path

    @property
    def task(self) -> Task:
        """The task the plan is for, with the template variables it was solved with."""
        return Task(self._task_path, dict(self.record.variables), self._allow_outside)

    @property
    def solved(self) -> bool:
        """Whether a path was found and passed the end-to-end re-simulation."""
        return self.record.solved

    @property
    def message(self) -> str:
        """Why the solve ended."""
        return self.record.message

    @property
    def cost(self) -> float | None:
        """Total cost of the steps (trajectory seconds plus penalties); None if unsolved."""
        return self.record.cost

    @property
    def planner(self) -> str:
        """The planner algorithm that made it."""
        return self.record.planner

    @property
    def seed(self) -> int:
        """The planner's seed."""
        return self.record.seed

    @property
    def interrupted(self) -> bool:
        """Whether the solve was stopped early (Ctrl-C, or a ``StopToken``)."""
        return self.record.interrupted

    @property
    def error(self) -> dict[str, Any] | None:
        """Why a skill's crash stopped the solve, with its traceback; None otherwise."""
        return self.record.error

    @property
    def steps(self) -> list[PlanStepRecord]:
        """The skill sequence, first to last: each step's skill, object, role, parameters
        (``theta``), cost, commanded trajectory and start and expected end states."""
        return list(self.record.steps)

    @property
    def stats(self) -> Stats:
        """What the solve spent: calls per skill and their failure reasons, wall time."""
        if self._stats is None:
            self._stats = stats_from_json(self.record.stats)
        return self._stats

    @property
    def trace(self) -> list[TracedCall]:
        """Every skill call of the solve, in the order the planner used its result."""
        return list(self.record.trace)

    def verify(self) -> Verification:
        """Replay the plan open loop in a fresh simulation of its task and test the goal
        (what ``mosaic verify`` does).

        Returns:
            The replay: ``ok``, its ``message``, the goal's distance, and every replayed
            state with its time.

        Raises:
            PlanFileError: If the task file is gone, or is now another task.
            MosaicError: If the task no longer loads or compiles.
        """
        from mosaic_spec.runtime.evaluator import verify_chain_of

        if not self._task_path.exists():
            raise PlanFileError(f"the plan's task {self._task_path} does not exist")
        task = self.task
        if task.name != self.record.task_name:
            raise PlanFileError(f"the plan is for task '{self.record.task_name}', but "
                                f"{self._task_path} is task '{task.name}'")
        self._verification = verify_chain_of(task.compiled(), plan_chain(self.record))
        return self._verification

    def explain(self) -> Explanation:
        """Where the solve's skill calls went: on the path, or off it by kind (what
        ``mosaic explain`` prints; ``print(plan.explain())``).

        Raises:
            PlanFileError: If the plan holds no trace although the solve made calls.
        """
        return explain_record(self.record, f"plan of {self.record.task_name}")

    def trajectory(self) -> PlanTrajectory:
        """Every step's commanded trajectory joined end to start, as the replay runs them.

        Raises:
            PlanFileError: If the plan has no steps.
        """
        if not self.record.steps:
            raise PlanFileError(f"the plan of {self.record.task_name} has no steps "
                                f"({self.message})")
        parts = [leg for leg, _ in plan_chain(self.record)]
        joined = concatenate(parts)
        starts = np.cumsum([0.0, *(p.duration for p in parts[:-1])])
        names = tuple(self.record.joints) or tuple(
            [f"arm_{i}" for i in range(joined.n_arm)]
            + [f"jaw_{i}" for i in range(joined.q.shape[1] - joined.n_arm)])
        return PlanTrajectory(names, np.array(joined.t), np.array(joined.q), joined.n_arm,
                              starts, np.array(joined.linear_mask))

    def _replayed(self) -> Verification:
        if self._verification is None or not self._verification.states:
            return self.verify()
        return self._verification

    def show(self, meshcat: Any) -> None:
        """Animate the plan, as the physics replays it, in a live Meshcat: one that you
        started with pydrake's ``StartMeshcat()`` (its play controls run the animation).
        A solve's own replay is shown; a loaded plan is replayed first (:meth:`verify`).

        Raises:
            PlanFileError: If the plan has no steps, or its task cannot be opened.
        """
        from mosaic_spec.viz.meshcat import animate_states

        replay = self._checked_replay()
        animate_states(meshcat, self.task.loaded, replay.times, replay.states)

    def to_html(self) -> str:
        """A standalone HTML page animating the replayed plan (``mosaic replay``'s page).

        Raises:
            PlanFileError: As :meth:`show`.
        """
        from mosaic_spec.viz.meshcat import animate_states_html

        replay = self._checked_replay()
        return animate_states_html(self.task.loaded, replay.times, replay.states)

    def _checked_replay(self) -> Verification:
        if not self.record.steps:
            raise PlanFileError(f"the plan of {self.record.task_name} has no steps to show "
                                f"({self.message})")
        return self._replayed()

    def __repr__(self) -> str:
        if not self.solved:
            return (f"<Plan {self.record.task_name}: not solved ({self.message}), "
                    f"{self.stats.evaluations} calls>")
        chain = " -> ".join(s.skill for s in self.record.steps)
        return (f"<Plan {self.record.task_name}: solved, {chain}, cost {self.cost:.1f}, "
                f"{self.stats.evaluations} calls in {self.stats.wall_time_s:.1f} s>")
