"""The scripted expert pusher: plate-pose feedback and a contact-angle MPC solved as a QP.

It makes the demonstrations the diffusion policy learns from, and it is the
``policy: scripted`` variant of the Push skill.

Model (quasi-static pusher on a disc). A disc's contact normal always passes
through its centre, so the plate moves along ``n``, the unit vector from the
pusher to the plate centre, at about the push speed ``v``; the pusher steers by
sliding round the rim, turning ``n`` at a rate ``omega``. With ``theta`` the angle
of ``n`` from the line plate -> target and ``y`` the plate's offset from that line,
linearised for small angles over a horizon of ``N`` ticks of ``dt``::

    theta[k+1] = theta[k] + dt * omega[k]
    y[k+1]     = y[k] + v * dt * theta[k]
    minimise   sum w_y y^2 + w_theta theta^2 + w_omega omega^2 + w_jerk (omega[k] - omega[k-1])^2
    subject to |omega[k]| <= kappa_max * v,  theta[0] = measured angle,  y[0] = 0

The turn rate is bounded per metre pushed (``kappa_max``), not per second: turning
fast while the plate barely moves only drags it sideways.

The line is re-drawn from the plate's current position every tick (receding
horizon), so only the first ``omega`` is used. It aims at a point ``aim_past_m``
beyond the target along the current push direction: close to the target the
direction to the target itself swings wildly with millimetres of offset, and
steering after it knocked the plate sideways. When the contact angle is beyond
``reapproach_angle_deg``, the target lies behind the push, or the pusher has lost
the plate, the expert names the contact point behind the plate instead; the
executor reaches it by lifting over. The expert keeps no memory: its action is a
function of the latest observation, which is what the policy can imitate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cvxpy as cp
import numpy as np

from mosaic_spec.geometry import FloatArray

__all__ = ["ContactAngleMpc", "ExpertConfig", "ScriptedExpert"]


@dataclass(frozen=True)
class ExpertConfig:
    """Gains and limits of the scripted expert.

    Attributes:
        dt_s: Control period.
        horizon: MPC ticks (1 s: about the time a steering correction takes).
        speed_gain_per_s: Push speed per metre of remaining distance, so it slows down.
        min_speed_m_s: Slowest push; the plate stops within 1-2 mm of the pusher stopping.
        max_speed_m_s: Fastest push.
        max_step_m: Longest named move per tick, as the executor clips.
        closing_speed_m_s: Fastest approach to the rim on top of the push speed; a
            1.5 cm/tick approach knocked the plate 1.6 cm in one tick.
        aim_past_m: How far past the target, along the push, the expert aims.
        push_depth_m: How far the named point lies inside the contact, for contact force.
        approach_gap_m: Gap to the rim at a (re-)approach point.
        reapproach_angle_deg: Contact angle beyond which the expert re-approaches.
        lost_contact_m: Gap to the rim beyond which the expert re-approaches.
        max_turn_per_m: Sharpest steering, rad per metre pushed (at 0.1 m/s: 1.2 rad/s, a
            slide round the rim of 16 cm/s).
        w_lateral: Weight of lateral offset, per m^2.
        w_angle: Weight of contact angle, per rad^2.
        w_turn: Weight of turn rate, per (rad/s)^2.
        w_jerk: Weight of turn-rate change, per (rad/s)^2.
    """

    dt_s: float = 0.1
    horizon: int = 10
    speed_gain_per_s: float = 0.8
    min_speed_m_s: float = 0.015
    max_speed_m_s: float = 0.1
    max_step_m: float = 0.015
    closing_speed_m_s: float = 0.03
    aim_past_m: float = 0.05
    push_depth_m: float = 0.004
    approach_gap_m: float = 0.015
    reapproach_angle_deg: float = 40.0
    lost_contact_m: float = 0.03
    max_turn_per_m: float = 12.0
    w_lateral: float = 1.0e4
    w_angle: float = 10.0
    w_turn: float = 0.5
    w_jerk: float = 0.5


class ContactAngleMpc:
    """The steering QP of the module docstring, built once and re-solved with new parameters.

    Args:
        config: Horizon, limits and weights.
    """

    def __init__(self, config: ExpertConfig) -> None:
        self.config = config
        n, dt = config.horizon, config.dt_s
        self.theta0 = cp.Parameter(name="theta0")
        self.v_dt = cp.Parameter(nonneg=True, name="v_dt")
        self.omega_max = cp.Parameter(nonneg=True, name="omega_max")
        self.omega = cp.Variable(n, name="omega")
        theta = cp.Variable(n + 1, name="theta")
        y = cp.Variable(n + 1, name="y")
        constraints = [theta[0] == self.theta0, y[0] == 0,
                       theta[1:] == theta[:-1] + dt * self.omega,
                       y[1:] == y[:-1] + self.v_dt * theta[:-1],
                       cp.abs(self.omega) <= self.omega_max]
        cost = (config.w_lateral * cp.sum_squares(y[1:])
                + config.w_angle * cp.sum_squares(theta[1:])
                + config.w_turn * cp.sum_squares(self.omega)
                + config.w_jerk * cp.sum_squares(cp.diff(self.omega)))
        self.problem = cp.Problem(cp.Minimize(cost), constraints)
        if not self.problem.is_dpp():
            raise RuntimeError("the steering QP must be DPP so that it compiles once")

    def solve(self, theta0: float, speed_m_s: float, dt_s: float) -> FloatArray:
        """Turn rates over the horizon, rad/s, shape (horizon,).

        Args:
            theta0: Current contact angle from the line to the target, rad.
            speed_m_s: Push speed assumed over the horizon.
            dt_s: Tick length.

        Returns:
            The optimal turn rates; zeros if the solver fails (then the expert pushes straight).
        """
        self.theta0.value = float(theta0)
        self.v_dt.value = float(speed_m_s * dt_s)
        self.omega_max.value = float(self.config.max_turn_per_m * speed_m_s)
        self.problem.solve(solver=cp.CLARABEL)
        if self.omega.value is None:
            return np.zeros(self.omega.shape)
        return np.asarray(self.omega.value, dtype=float)


def _signed_angle(a: FloatArray, b: FloatArray) -> float:
    """Angle from unit vector ``a`` to unit vector ``b``, rad, in (-pi, pi]."""
    return math.atan2(a[0] * b[1] - a[1] * b[0], a[0] * b[0] + a[1] * b[1])


def _rotate(v: FloatArray, angle: float) -> FloatArray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])


class ScriptedExpert:
    """Names the next pusher position from the latest observation (a ``PushController``).

    Args:
        config: Gains and limits (the defaults when omitted).
        contact_distance_m: Plate radius plus the pusher's half width, read from the scene
            and the robot's jaws (``PushExecutor.contact_distance``); no default, since it
            is a fact of the task, not of the expert.
    """

    def __init__(self, config: ExpertConfig | None = None, *,
                 contact_distance_m: float) -> None:
        config = config if config is not None else ExpertConfig()
        self.config = config
        self.contact_distance_m = contact_distance_m
        self.mpc = ContactAngleMpc(config)

    def reset(self, rng: np.random.Generator) -> None:
        """Nothing to reset: the expert is a function of the latest observation."""

    def act(self, history: FloatArray) -> FloatArray:
        """The next pusher position, world x-y, shape (1, 2).

        Args:
            history: The last two observations, oldest first, shape (2, 10).
        """
        c = self.config
        obs = np.asarray(history[-1], dtype=float)
        plate, target, pusher = obs[0:2], obs[4:6], obs[8:10]
        to_target = target - plate
        distance = float(np.linalg.norm(to_target))
        u = to_target / max(distance, 1e-9)
        offset = plate - pusher
        gap = float(np.linalg.norm(offset)) - self.contact_distance_m
        n = offset / max(float(np.linalg.norm(offset)), 1e-9)
        aim = to_target + c.aim_past_m * n
        theta = _signed_angle(aim / float(np.linalg.norm(aim)), n)
        behind = float(np.dot(to_target, n)) < 0.0
        if (gap > c.lost_contact_m or behind
                or abs(theta) > math.radians(c.reapproach_angle_deg)):
            return (plate - (self.contact_distance_m + c.approach_gap_m) * u)[None, :]
        aim_dir = _rotate(n, -theta)
        speed = float(np.clip(c.speed_gain_per_s * distance, c.min_speed_m_s, c.max_speed_m_s))
        omega = self.mpc.solve(theta, speed, c.dt_s)
        n_next = _rotate(aim_dir, theta + c.dt_s * float(omega[0]))
        plate_next = plate + speed * c.dt_s * n
        point = plate_next - (self.contact_distance_m - c.push_depth_m) * n_next
        step = point - pusher
        closing = float(np.dot(step, n))
        limit = (speed + c.closing_speed_m_s) * c.dt_s
        if closing > limit:
            step -= (closing - limit) * n
        length = float(np.linalg.norm(step))
        if length > c.max_step_m:
            step *= c.max_step_m / length
        point = pusher + step
        return point[None, :]
