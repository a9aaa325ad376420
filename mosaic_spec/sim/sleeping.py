"""Sleeping bodies: the objects a rollout does not act on, welded where they lie.

A rollout simulates every free object, and each resting one costs the contact solver
its resting contacts and six velocities at every step. Most of them are nowhere near
what the robot does. Game engines put such bodies to sleep (simulation islands in
PhysX, Bullet); Drake has no such thing, so here a sleeping object is welded to a
frame on the world whose pose is a parameter of the context
(:meth:`~mosaic_spec.scene.compiler.CompiledScene.with_sleeping`): Drake drops it from
the velocities and filters its contacts with the fixtures and the other sleepers (one
welded group). One plant per set of sleepers serves every pose of them.

:class:`SleepPlanner` chooses who sleeps in a rollout; the rollout
(:mod:`~mosaic_spec.sim.rollout`) wakes them. The rules:

* **Never asleep**: what the call acts on (the objects the robot may touch, and the held
  one), objects that come from directives, and anything not at rest at the start (a
  short free probe of the start, :data:`REST_SPEED_M_S`, remembered per pose).
* **Asleep by default**: every other object farther than :data:`CLEARANCE_M` from the
  robot's swept path (bounding spheres of its links along the commanded joints, the
  tool's carrying what the call acts on), from the start poses of the objects acted on,
  and from every object left awake (to a fixed point: a can standing on a free plate
  stays awake with it). A closed-loop rollout knows only its first segment: it sleeps
  what is far from that and from the acted objects, and relies on waking for the rest.
* **Woken**: at every monitor sample, a sleeper that anything touches, or that anything
  awake comes within ``wake_margin_m`` plus the distance it covers in the next sample
  period at its present speed, is woken, and the rollout is run again from its start
  with that body free. So a verdict is the one the free model gives, and
  ``Rollout.woken`` says what was woken.
"""

from __future__ import annotations

from collections.abc import Callable, Collection, Mapping, Sequence

import numpy as np
from pydrake.geometry import Capsule, Cylinder, Sphere
from pydrake.multibody.tree import BodyIndex

from mosaic_spec.geometry import FloatArray
from mosaic_spec.scene._directives import DirectiveObject
from mosaic_spec.scene._robot_geometry import shape_points
from mosaic_spec.scene.compiler import CompiledScene
from mosaic_spec.state import WorldState

__all__ = ["CLEARANCE_M", "REST_SPEED_M_S", "SleepPlanner"]

CLEARANCE_M = 0.06
"""A sleeper is at least this far (bounding spheres, metres) from the swept path, the acted
objects and every object awake: more than a wake margin plus the arm's tracking error, so
that sleeping seldom costs a second run."""

REST_SPEED_M_S = 0.005
"""An object is at rest at a start when no point of it moves faster than this after
:data:`_PROBE_S` of the free model holding the robot still."""

_PROBE_S = 0.05
# Robot configurations along a command are taken this often (simulated seconds).
_SWEEP_PERIOD_S = 0.1


def _bounding(scene: CompiledScene, body: object) -> list[tuple[FloatArray, float]]:
    """A body's collision geometries as bounding spheres (centre in the body frame, radius):
    a long shape (a link's capsule) as a row of spheres along its longest side."""
    plant = scene.plant
    inspector = scene.scene_graph.model_inspector()
    out = []
    for gid in plant.GetCollisionGeometriesForBody(body):
        shape = inspector.GetShape(gid)
        X_BG = inspector.GetPoseInFrame(gid)
        if isinstance(shape, Sphere):
            out.append((X_BG.translation(), shape.radius()))
            continue
        local = shape_points(shape, inspector, gid)
        if local is None:
            continue
        lo, hi = local.min(axis=0), local.max(axis=0)
        size = hi - lo
        axis = int(np.argmax(size))
        cross = 0.5 * float(np.linalg.norm(np.delete(size, axis)))
        n = int(min(8, max(1, np.ceil(size[axis] / max(2 * cross, 1e-6)))))
        half = 0.5 * size[axis] / n
        radius = float(np.hypot(half, cross))
        for k in range(n):
            centre = 0.5 * (lo + hi)
            centre[axis] = lo[axis] + (2 * k + 1) * half
            out.append((X_BG.multiply(centre), radius))
    return out


def _extent(scene: CompiledScene, body: object) -> float:
    """The farthest point of a body's collision geometry from its origin, metres."""
    inspector = scene.scene_graph.model_inspector()
    far = 0.0
    for gid in scene.plant.GetCollisionGeometriesForBody(body):
        shape = inspector.GetShape(gid)
        p = float(np.linalg.norm(inspector.GetPoseInFrame(gid).translation()))
        if isinstance(shape, Sphere):
            far = max(far, p + shape.radius())
        elif isinstance(shape, Cylinder):
            far = max(far, p + float(np.hypot(shape.radius(), shape.length() / 2)))
        elif isinstance(shape, Capsule):
            far = max(far, p + shape.radius() + shape.length() / 2)
        else:
            local = shape_points(shape, inspector, gid)
            if local is not None:
                far = max(far, p + float(np.linalg.norm(local, axis=1).max()))
    return far


class SleepPlanner:
    """Chooses the sleepers of a rollout on one compiled scene (module docstring).

    Args:
        scene: The free scene.
        probe: ``probe(start, duration)``: the free model from ``start`` with the robot
            held still for ``duration`` simulated seconds; the fastest speed of any point of
            each object then (m/s).
    """

    def __init__(self, scene: CompiledScene,
                 probe: Callable[[WorldState, float], Mapping[str, float]]) -> None:
        self.scene, self.probe = scene, probe
        plant = scene.plant
        self._context = plant.CreateDefaultContext()
        objects = scene.loaded.task.scene.objects
        self.eligible = frozenset(n for n in scene.object_names
                                  if not isinstance(objects.get(n), DirectiveObject))
        # Each object as one sphere about its body origin.
        self._radius = {name: _extent(scene, rb) for name, rb in scene.parts.object_bodies.items()}
        inst = scene.parts.robot_instance
        self._robot: list[tuple[BodyIndex, FloatArray, float]] = []
        for b in plant.GetBodyIndices(inst):
            for centre, r in _bounding(scene, plant.get_body(b)):
                self._robot.append((b, centre, r))
        # The same as arrays: body index (into the plant's body list), centre in the body
        # frame, radius.
        self.robot_body = np.array([int(b) for b, _, _ in self._robot], dtype=int)
        self.robot_centre = np.array([c for _, c, _ in self._robot]).reshape(-1, 3)
        self.robot_radius = np.array([r for _, _, r in self._robot])
        self._robot_bodies = sorted(set(self.robot_body.tolist()))
        self._robot_slot = np.array([self._robot_bodies.index(b) for b in self.robot_body])
        self._tcp = plant.GetFrameByName(scene.robot.tcp_frame, inst)
        self._at_rest: dict[tuple, bool] = {}
        self.probes = 0

    def radius(self, name: str) -> float:
        """Radius of an object's bounding sphere about its origin, metres."""
        return self._radius.get(name, 0.0)

    # -- the swept path ---------------------------------------------------------------------

    def swept(self, q_samples: FloatArray, carried_radius: float) -> tuple[FloatArray, FloatArray]:
        """Bounding spheres of the robot at each joint sample (rows of ``[arm, gripper]``),
        and one about the tool of ``carried_radius``: centres (k, 3) and radii (k,)."""
        scene, plant, ctx = self.scene, self.scene.plant, self._context
        idx = scene.robot_position_indices
        q = plant.GetPositions(ctx)
        port = plant.get_body_poses_output_port()
        centres, radii = [], []
        for row in np.atleast_2d(q_samples):
            q[idx] = row
            plant.SetPositions(ctx, q)
            poses = port.Eval(ctx)
            centres.append(self.robot_centres(poses))
            radii.append(self.robot_radius)
            if carried_radius > 0:
                centres.append(self._tcp.CalcPoseInWorld(ctx).translation()[None, :])
                radii.append(np.array([carried_radius]))
        return np.vstack(centres), np.concatenate(radii)

    def robot_centres(self, poses: Sequence[object]) -> FloatArray:
        """World centres of the robot's bounding spheres, given every body's pose."""
        bodies = self._robot_bodies
        R = np.array([poses[b].rotation().matrix() for b in bodies])
        p = np.array([poses[b].translation() for b in bodies])
        k = self._robot_slot
        return np.einsum("kij,kj->ki", R[k], self.robot_centre) + p[k]

    # -- choosing ---------------------------------------------------------------------------

    def choose(self, start: WorldState, acted: Collection[str], commands: Sequence[FloatArray]
               ) -> frozenset[str]:
        """The objects of ``start`` that may sleep in a rollout.

        Args:
            start: The world at t = 0.
            acted: What the call acts on: the objects the robot may touch (the held one is
                added here).
            commands: Joint samples along the command (rows of ``[arm, gripper]``), as far
                as it is known.
        """
        awake = set(acted) | ({start.grasped} if start.grasped else set())
        candidates = {n for n in start.X_WO if n in self.eligible and n not in awake}
        if not candidates:
            return frozenset()
        carried = max((self.radius(n) for n in awake if n in start.X_WO), default=0.0)
        centres, radii = self.swept(np.vstack(commands), carried)
        for name in sorted(candidates):
            p, r = start.X_WO[name][:3], self.radius(name)
            gap = np.linalg.norm(centres - p, axis=1) - radii - r
            if gap.size and gap.min() < CLEARANCE_M:
                candidates.discard(name)
        # Far from everything awake, to a fixed point.
        changed = True
        while changed:
            changed = False
            awake_now = [n for n in start.X_WO if n not in candidates]
            for name in sorted(candidates):
                p, r = start.X_WO[name][:3], self.radius(name)
                if any(np.linalg.norm(start.X_WO[o][:3] - p) - r - self.radius(o) < CLEARANCE_M
                       for o in awake_now):
                    candidates.discard(name)
                    changed = True
        return frozenset(n for n in candidates if self.at_rest(start, n))

    # -- at rest ----------------------------------------------------------------------------

    def _key(self, start: WorldState, name: str) -> tuple:
        """An object's pose and the poses of the objects near it (what could support it)."""
        p, r = start.X_WO[name][:3], self.radius(name)
        near = tuple(sorted((o, start.X_WO[o].tobytes()) for o in start.X_WO
                            if o != name and np.linalg.norm(start.X_WO[o][:3] - p)
                            - r - self.radius(o) < CLEARANCE_M))
        return name, start.X_WO[name].tobytes(), near

    def at_rest(self, start: WorldState, name: str) -> bool:
        """Whether an object is at rest at ``start`` (free probe, remembered per pose)."""
        key = self._key(start, name)
        if key not in self._at_rest:
            self._probe(start)
        return self._at_rest.get(key, False)

    def _probe(self, start: WorldState) -> None:
        """Hold the robot still for a moment in the free model; record who is at rest."""
        self.probes += 1
        speeds = self.probe(start, _PROBE_S)
        for name, speed in speeds.items():
            if name in self.eligible:
                self._at_rest[self._key(start, name)] = speed < REST_SPEED_M_S

    def remember(self, states: Mapping[str, bool], start: WorldState) -> None:
        """Record what is known to be at rest in ``start`` (tests)."""
        for name, rest in states.items():
            self._at_rest[self._key(start, name)] = rest
