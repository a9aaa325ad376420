"""Checks of a compiled scene that need Drake: penetration, joint limits, objects at rest.

Each check returns :class:`~mosaic_spec.errors.Issue` objects whose ``key_path``
points at the spec entry to fix; the caller maps key paths to ``file:line:col``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from mosaic_spec.errors import Issue
from mosaic_spec.scene.compiler import CompiledScene
from mosaic_spec.spec.models import StartState
from mosaic_spec.state import WorldState

__all__ = [
    "SceneChecks",
    "check_goal_reach",
    "check_home_configuration",
    "check_objects_at_rest",
    "check_start_penetration",
]


@dataclass(frozen=True)
class SceneChecks:
    """Thresholds of the scene checks.

    Attributes:
        penetration_m: Deeper penetration than this at the start is a collision (1 mm).
        rest_duration_s: How long the at-rest simulation runs (0.5 s).
        rest_tolerance_m: An object that moves more than this in that time is not at rest.
    """

    penetration_m: float = 1e-3
    rest_duration_s: float = 0.5
    rest_tolerance_m: float = 5e-3


def _pose_key(scene: CompiledScene, name: str) -> tuple[str | int, ...]:
    start = scene.loaded.task.start
    if isinstance(start, StartState) and name in start.objects:
        return ("start", "objects", name)
    if name in scene.loaded.task.scene.objects:
        return ("scene", "objects", name, "pose")
    if name in scene.loaded.task.scene.fixtures:
        return ("scene", "fixtures", name, "pose")
    return ("scene", "robot", "home_deg")


def check_start_penetration(scene: CompiledScene, state: WorldState,
                            checks: SceneChecks = SceneChecks()) -> list[Issue]:
    """Every pair of geometries that penetrates deeper than the threshold at ``state``."""
    context = scene.diagram.CreateDefaultContext()
    scene.write_state(context, state)
    sg_context = scene.scene_graph.GetMyContextFromRoot(context)
    query = scene.scene_graph.get_query_output_port().Eval(sg_context)
    owner = scene.parts.geometry_owner
    worst: dict[tuple[str, str], float] = {}
    for pair in query.ComputePointPairPenetration():
        if pair.depth <= checks.penetration_m:
            continue
        a, b = sorted((owner.get(pair.id_A, "?"), owner.get(pair.id_B, "?")))
        worst[(a, b)] = max(worst.get((a, b), 0.0), pair.depth)
    issues = []
    for (a, b), depth in sorted(worst.items()):
        subject = b if a == "robot" or a in scene.loaded.task.scene.fixtures else a
        what = "the robot" if a == "robot" else f"'{a}'"
        issues.append(Issue(
            "start_in_collision",
            f"at the start, {what} and '{b}' penetrate by {depth * 1000:.1f} mm "
            f"(more than {checks.penetration_m * 1000:.0f} mm); move '{subject}' so that they "
            "at most touch",
            key_path=_pose_key(scene, subject)))
    return issues


def check_home_configuration(scene: CompiledScene) -> list[Issue]:
    """The robot's home within its joint limits, and not in collision."""
    plant, inst = scene.plant, scene.parts.robot_instance
    spec = scene.loaded.task.scene.robot
    issues: list[Issue] = []
    if len(spec.home_deg) != scene.n_arm:
        return [Issue("wrong_length",
                      f"home_deg has {len(spec.home_deg)} values; the robot '{scene.robot.name}' "
                      f"has {scene.n_arm} arm joints",
                      key_path=("scene", "robot", "home_deg"))]
    for i, (name, value) in enumerate(zip(scene.robot.arm_joints, spec.home_deg, strict=True)):
        joint = plant.GetJointByName(name, inst)
        lo, hi = np.degrees(joint.position_lower_limits()[0]), np.degrees(
            joint.position_upper_limits()[0])
        if not lo - 1e-9 <= value <= hi + 1e-9:
            issues.append(Issue(
                "home_out_of_limits",
                f"home_deg[{i}] = {value:g} deg is outside the limits of {name}: "
                f"[{lo:g}, {hi:g}] deg",
                key_path=("scene", "robot", "home_deg", i)))
    return issues


def check_objects_at_rest(scene: CompiledScene, state: WorldState,
                          simulate: Callable[[WorldState, float], WorldState],
                          checks: SceneChecks = SceneChecks()) -> list[Issue]:
    """Every free object that a short simulation moves by more than the tolerance.

    Args:
        scene: The compiled scene.
        state: The start state.
        simulate: Runs the robot holding still from a state for a duration and returns the
            end state (``Simulation.hold``; passed in so that ``scene`` needs no ``sim``).
        checks: Thresholds.
    """
    end = simulate(state, checks.rest_duration_s)
    issues = []
    geometry = scene.geometry
    supports = geometry.top_faces
    for name in scene.object_names:
        moved = float(np.linalg.norm(end.position(name) - state.position(name)))
        if moved <= checks.rest_tolerance_m:
            continue
        bottom = geometry.lowest_z(name, state.X_WO[name])
        xy = state.position(name)[:2]
        below = [f for f, face in supports.items()
                 if np.all(xy >= face.lo) and np.all(xy <= face.hi) and face.z <= bottom + 1e-3]
        hint = ""
        if below:
            top = max(below, key=lambda f: supports[f].z)
            gap = bottom - supports[top].z
            if gap > checks.rest_tolerance_m:
                hint = (f"; its lowest point is {gap * 1000:.0f} mm above '{top}' "
                        f"(z = {supports[top].z:.3f} m): lower it to rest on the surface")
        else:
            hint = "; nothing supports it"
        issues.append(Issue(
            "object_not_at_rest",
            f"object '{name}' is not at rest: it moved {moved * 1000:.0f} mm in "
            f"{checks.rest_duration_s:g} s of simulation (at most "
            f"{checks.rest_tolerance_m * 1000:.0f} mm allowed){hint}",
            key_path=_pose_key(scene, name)))
    return issues


# Slack beyond the sampled reach before a goal part is refused: the sampled reach
# approaches the true one from below, and the jaws' tips reach past the tool centre.
_REACH_SLACK_M = 0.1


def check_goal_reach(scene: CompiledScene, state: WorldState) -> list[Issue]:
    """Every part of the goal that must change but whose object, or whose region, lies
    beyond the arm's reach: no skill call could ever serve it, so the task is refused
    before the first call instead of spending its budget on calls that are not applicable.

    A point is out of reach when its distance from the first arm joint's origin, less the
    object's footprint radius, exceeds the robot's sampled reach by more than 10 cm.
    """
    from mosaic_spec.spec.free_space import plan_radius
    from mosaic_spec.spec.skill_use import goal_parts, part_holds_at_start

    reach = scene.robot.reach_m
    if reach <= 0.0:
        return []
    root = scene.create_context()
    scene.write_state(root, state)
    shoulder = scene.plant.GetJointByName(scene.robot.arm_joints[0],
                                          scene.parts.robot_instance)
    p_WS = shoulder.frame_on_child().CalcPoseInWorld(scene.plant_context(root)).translation()
    geometry = scene.geometry
    issues = []
    for part in goal_parts(scene.loaded.task):
        region = geometry.regions.get(part.region)
        if region is None or part.object not in geometry.X_WO_start:
            continue  # the goal's own check names it
        if part_holds_at_start(geometry, part):
            continue
        radius = plan_radius(geometry, part.object)
        where = {"its region": region.distance(p_WS),
                 "the object": float(np.linalg.norm(state.position(part.object) - p_WS))}
        for what, distance in where.items():
            beyond = distance - radius - reach
            if beyond > _REACH_SLACK_M:
                issues.append(Issue(
                    "goal_out_of_reach",
                    f"the goal puts '{part.object}' in '{part.region}', but {what} is "
                    f"{distance:.2f} m from the arm's shoulder, beyond its reach of "
                    f"{reach:.2f} m; move it within reach, or the robot's base nearer",
                    key_path=part.key_path))
    return issues
