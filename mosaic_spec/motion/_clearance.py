"""Clearance of arm configurations and straight joint-space segments in one planning plant.

A :class:`ClearanceChecker` is bound to one :class:`PlanningPlant` (one world), so a
path check sets positions and asks the scene graph for near pairs without looking
the plant up again for every sample: the cache lookup (rounding and hashing every
object pose) cost more than the distance query itself (measured: 0.46 ms of the
0.64 ms a sample took).
"""

from __future__ import annotations

import math

import numpy as np

from mosaic_spec.geometry import FloatArray
from mosaic_spec.motion._planning_plant import PlanningPlant

__all__ = ["ClearanceChecker", "SegmentCheck"]


class SegmentCheck:
    """The outcome of a segment check: the first sample below the clearance, if any.

    Attributes:
        ok: Whether every sample kept its clearance.
        distance_m: The smallest distance seen, metres (capped at the query's range).
        pair: The owners of the closest pair, "robot / table".
        fraction: Where along the segment the first violation is (0 start, 1 end).
    """

    __slots__ = ("distance_m", "fraction", "ok", "pair")

    def __init__(self, ok: bool, distance_m: float, pair: str, fraction: float) -> None:
        self.ok, self.distance_m, self.pair, self.fraction = ok, distance_m, pair, fraction


class ClearanceChecker:
    """Signed distances between the robot (and what it carries) and everything else.

    Args:
        planning: The planning plant of one world (objects welded, a held object on the tool).
        q_gripper: The gripper joints, which stay fixed during arm motions.
    """

    def __init__(self, planning: PlanningPlant, q_gripper: FloatArray) -> None:
        self._planning = planning
        self._plant = planning.plant
        self._plant_context = planning.plant_context
        scene_graph = planning.parts.scene_graph
        self._query_port = scene_graph.get_query_output_port()
        self._sg_context = scene_graph.GetMyContextFromRoot(planning.context)
        self._owner = planning.parts.geometry_owner
        self._arm_idx = planning.arm_indices()
        self._q_template = planning.q_full(np.zeros(len(self._arm_idx)), q_gripper)

    def clearance(self, q_arm: FloatArray, max_distance_m: float) -> tuple[float, str]:
        """The smallest signed distance at ``q_arm`` (capped at ``max_distance_m``) and its pair."""
        q = self._q_template.copy()
        q[self._arm_idx] = q_arm
        self._plant.SetPositions(self._plant_context, q)
        query = self._query_port.Eval(self._sg_context)
        best, pair = max_distance_m, ""
        for d in query.ComputeSignedDistancePairwiseClosestPoints(max_distance_m):
            if d.distance < best:
                best = d.distance
                pair = f"{self._owner.get(d.id_A, '?')} / {self._owner.get(d.id_B, '?')}"
        return float(best), pair

    def segment(self, q_a: FloatArray, q_b: FloatArray, *, clearance_m: float,
                end_clearance_m: float, end_zone_rad: float, step_rad: float,
                relax_start: bool = True, relax_end: bool = True) -> SegmentCheck:
        """Check the straight joint-space segment from ``q_a`` to ``q_b``.

        Samples are at most ``step_rad`` apart in every joint. Within ``end_zone_rad`` of
        a relaxed end (max-norm) the smaller ``end_clearance_m`` is enough: a motion starts
        next to what the last one touched (a released plate, a grasped rim), and ends where
        IK put it.
        """
        q_a, q_b = np.asarray(q_a, dtype=float), np.asarray(q_b, dtype=float)
        span = float(np.max(np.abs(q_b - q_a))) if len(q_a) else 0.0
        n = max(2, math.ceil(span / step_rad) + 1)
        worst = (math.inf, "")
        for s in np.linspace(0.0, 1.0, n):
            q = q_a + s * (q_b - q_a)
            near_end = ((relax_start and s * span <= end_zone_rad)
                        or (relax_end and (1.0 - s) * span <= end_zone_rad))
            need = end_clearance_m if near_end else clearance_m
            d, pair = self.clearance(q, max_distance_m=max(need, 1e-4) * 2.0)
            if d < worst[0]:
                worst = (d, pair)
            if d < need:
                return SegmentCheck(False, d, pair, float(s))
        return SegmentCheck(True, worst[0], worst[1], 1.0)

    def path(self, waypoints: list[FloatArray], *, clearance_m: float, end_clearance_m: float,
             end_zone_rad: float, step_rad: float) -> SegmentCheck:
        """Check a piecewise-linear joint path segment by segment (see :meth:`segment`);
        only the path's own two ends are relaxed."""
        worst = SegmentCheck(True, math.inf, "", 1.0)
        last = len(waypoints) - 2
        for k in range(last + 1):
            check = self.segment(waypoints[k], waypoints[k + 1], clearance_m=clearance_m,
                                 end_clearance_m=end_clearance_m, end_zone_rad=end_zone_rad,
                                 step_rad=step_rad, relax_start=k == 0, relax_end=k == last)
            if not check.ok:
                check.fraction = (k + check.fraction) / (len(waypoints) - 1)
                return check
            if check.distance_m < worst.distance_m:
                worst = check
        return worst
