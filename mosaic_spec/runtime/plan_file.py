"""The plan file, written and read here only: a solved (or partial) plan as JSON.

It holds the skill sequence with parameters, the commanded joint trajectories,
the expected states, the verification outcome, the planner's statistics and the
trace of every skill call;
a partial result (timeout, Ctrl-C) also carries the graph's summary. The file has
its own JSON Schema (``mosaic schema``). :func:`plan_file_from` writes a
``PlanResult`` into the record, :func:`load_plan` reads a file back, and
:func:`plan_chain` turns the record into the plain (trajectory, expected end) legs a replay
needs. States go
through one codec, :meth:`StateRecord.of` and :meth:`StateRecord.to_state`.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from mosaic_spec.errors import PlanFileError
from mosaic_spec.planners.base import PlanResult
from mosaic_spec.planners.trace import TracedCall, acted_on
from mosaic_spec.spec.schema import SCHEMA_BASE_URL
from mosaic_spec.state import WorldState
from mosaic_spec.trajectory import JointTrajectory

__all__ = ["PLAN_SCHEMAS", "PlanFile", "PlanStepRecord", "StateRecord", "TrajectoryRecord",
           "load_plan", "plan_chain", "plan_file_from"]


class _Record(BaseModel):
    model_config = ConfigDict(extra="forbid", use_attribute_docstrings=True)


class TrajectoryRecord(_Record):
    """A commanded joint trajectory: knot times and command vectors [arm..., gripper...]."""

    t: list[float]
    """Knot times, seconds from the step's start."""
    q: list[list[float]]
    """Command vector at each knot (radians for arm joints, metres for jaws)."""
    n_arm: int
    """How many leading entries of a command vector are arm joints."""
    linear: list[tuple[int, int]] | None = None
    """Runs ``[first, end)`` of the intervals between knots that are commanded as straight
    lines (a closed-loop skill's record); the others, or all when absent, by a
    shape-preserving cubic with zero end velocities."""


class StateRecord(_Record):
    """A world state."""

    q_arm: list[float]
    """Arm joints, radians."""
    q_gripper: list[float]
    """Gripper joints, metres."""
    X_WO: dict[str, list[float]]
    """Object poses [x, y, z, qw, qx, qy, qz] in the world."""
    grasped: str | None
    """The held object, if any."""

    @classmethod
    def of(cls, state: WorldState) -> StateRecord:
        """The record of a state."""
        return cls(**state.to_json())

    def to_state(self) -> WorldState:
        """The state a record holds."""
        return WorldState.from_json(self.model_dump())


class PlanStepRecord(_Record):
    """One skill trajectory of the plan."""

    skill: str
    """Skill name in the library."""
    object: str | None = None
    """The object the step acts on: the one its call chose (a skill the library leaves
    `object` out of, when the goal places several objects it fits), else the one that
    moved most in the step, else the one held. None in files written before it existed."""
    role: str
    """generator or connector."""
    theta: dict[str, float]
    """Parameters used."""
    cost: float
    """Step cost (trajectory seconds plus penalties)."""
    trajectory: TrajectoryRecord
    """The commanded trajectory."""
    start: StateRecord
    """World at the step's start."""
    expected_end: StateRecord
    """World at its end, as the skill's own rollout simulated it."""


class PlanFile(_Record):
    """A mosaic-spec plan (the output of `mosaic solve`)."""

    format: int = 1
    """Version of this file format."""
    task: str
    """Path of the task file, relative to the plan file when possible."""
    task_name: str
    """The task's name."""
    variables: dict[str, str] = {}
    """Template variables the task was rendered with."""
    planner: str
    """Planner algorithm."""
    seed: int
    """Planner seed."""
    solved: bool
    """Whether a path was found and passed the end-to-end re-simulation."""
    message: str
    """Why the solve ended."""
    interrupted: bool = False
    """Whether the solve was interrupted (Ctrl-C)."""
    cost: float | None = None
    """Total cost of the plan, if solved."""
    steps: list[PlanStepRecord] = []
    """The skill sequence, first to last."""
    verification: dict[str, Any] | None = None
    """Outcome of the end-to-end replay: ok, message, goal distance."""
    stats: dict[str, Any] = Field(default_factory=dict)
    """Evaluations per skill, failure reasons, wall-time split."""
    graph: dict[str, Any] | None = None
    """Summary of the final mosaic graph (nodes, edges, failed pairs)."""
    trace: list[TracedCall] = []
    """Every skill call of the solve, in the order the planner used its result: skill,
    role, object, boundaries, outcome, reason, wall time, and whether it is on the plan
    (`mosaic explain` reads it). Empty in files written before the trace existed."""
    error: dict[str, Any] | None = None
    """Why the solve was stopped early, if it was: the skill, its params, the exception,
    where it was raised, how often, and the traceback."""
    steps_found: int | None = None
    """How many steps the plan had when the search found it, before the shortcut."""
    shortcut_calls: int = 0
    """Skill calls the shortcut made: counted in `stats`, not in `trace`."""
    shortened: list[dict[str, Any]] = []
    """What the shortcut after the search removed or merged, in order: the kind
    (truncate, drop, merge), the steps (1-based, in the plan before the change), their
    skills, and the plan's cost before and after."""
    robot: str | None = None
    """Name of the robot the plan is for (its description's `name`)."""
    joints: list[str] = []
    """The joint of each entry of a command vector, in order: the arm joints (radians, or
    metres for a prismatic joint), then the jaw joints (metres from the centre). A
    controller reads each step's `trajectory` (knot times `t`, seconds) by these names."""
    task_files: dict[str, str] = {}
    """The sha256 of every file the task was read from (the task, its bases, its library,
    its directives file), by absolute path: `mosaic verify` and `replay` say so when one has
    changed since the plan was made. Empty in files written before it existed."""


def plan_file_from(result: PlanResult, *, task_path: Path, task_name: str, planner: str, seed: int,
                   variables: dict[str, str] | None = None,
                   relative_to: Path | None = None, robot: str | None = None,
                   joints: list[str] | None = None,
                   task_files: dict[str, str] | None = None) -> PlanFile:
    """Build the file record of a ``PlanResult``; ``robot`` and ``joints`` name the robot
    and the joint of each command entry."""
    task = str(Path(task_path).resolve())
    if relative_to is not None:
        task = os.path.relpath(task, relative_to.resolve())
    steps = []
    for step in result.steps:
        r = step.result
        if r.trajectory is None or r.end is None:
            raise PlanFileError(f"step '{step.skill}' of a plan has no trajectory or end state",
                                code="incomplete_step")
        steps.append(PlanStepRecord(
            skill=step.skill.skill, object=step.skill.object or acted_on(r.start, r.end),
            role=step.role,
            theta=dict(r.theta), cost=float(r.cost),
            trajectory=TrajectoryRecord(**r.trajectory.to_json()),
            start=StateRecord.of(r.start), expected_end=StateRecord.of(r.end)))
    verification = None
    if result.verification is not None:
        v = result.verification
        verification = {"ok": v.ok, "message": v.message,
                        "goal_distance": round(float(v.goal_distance), 6)}
    graph = result.graph.to_json() if result.graph is not None else None
    return PlanFile(task=task, task_name=task_name, variables=dict(variables or {}),
                    planner=planner, seed=seed, solved=result.solved, message=result.message,
                    interrupted=result.interrupted,
                    cost=float(result.cost) if result.solved else None, steps=steps,
                    verification=verification, stats=result.stats.to_json(), graph=graph,
                    trace=list(result.trace),
                    error=None if result.error is None else result.error.to_json(),
                    steps_found=result.steps_found, shortened=list(result.shortened),
                    shortcut_calls=result.shortcut_calls,
                    robot=robot,
                    joints=list(joints or []), task_files=dict(task_files or {}))


def load_plan(path: Path) -> PlanFile:
    """Read a plan file.

    Raises:
        PlanFileError: If it is missing, not JSON, or not a plan.
    """
    from mosaic_spec.errors import SpecError
    from mosaic_spec.spec._yaml_files import max_bytes, read_capped

    try:  # a plan carries trajectories and a trace: a larger cap than a spec file's
        text = read_capped(Path(path), what="plan file",
                           cap=max_bytes(64 << 20, "MOSAIC_MAX_PLAN_BYTES"),
                           env="MOSAIC_MAX_PLAN_BYTES").decode("utf-8")
        data = json.loads(text, parse_constant=_no_constant)
    except SpecError as exc:
        raise PlanFileError(str(exc.issues[0])) from exc
    except UnicodeDecodeError as exc:
        raise PlanFileError(f"{path}: the plan file is not UTF-8 JSON") from exc
    except RecursionError as exc:
        raise PlanFileError(f"{path}: not a mosaic-spec plan: it nests too deep") from exc
    except json.JSONDecodeError as exc:
        raise PlanFileError(f"{path}:{exc.lineno}:{exc.colno}: not JSON: {exc.msg}") from exc
    try:
        return PlanFile.model_validate(data)
    except ValidationError as exc:
        first = exc.errors()[0]
        where = ".".join(str(p) for p in first["loc"])
        raise PlanFileError(f"{path}: not a mosaic-spec plan: {where}: {first['msg']}") from exc


def _no_constant(name: str) -> Any:
    raise json.JSONDecodeError(f"{name} is not a number a plan may hold", name, 0)


def plan_chain(plan: PlanFile) -> list[tuple[JointTrajectory, WorldState]]:
    """The legs of a plan file, each its commanded trajectory and the state it is expected
    to end in: what a replay (:func:`mosaic_spec.sim.verify.verify_chain`) runs."""
    return [(JointTrajectory.from_json(record.trajectory.model_dump()),
             record.expected_end.to_state()) for record in plan.steps]


def _plan_schema() -> dict[str, Any]:
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": f"{SCHEMA_BASE_URL}/plan.schema.json",
        "title": "mosaic-spec plan",
        **PlanFile.model_json_schema(),
    }


PLAN_SCHEMAS: dict[str, Callable[[], dict[str, Any]]] = {"plan.schema.json": _plan_schema}
"""The plan file's schema, by file name, for ``mosaic schema`` (``render_schemas(extra=)``)."""
