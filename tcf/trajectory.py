"""Joint-space trajectory following shared by the simulated robot backends.

A backend's ``execute_trajectory`` checks the waypoints against the arm's limits, then
follows the piecewise-linear joint path from the current configuration through them, timed
by one minimum-jerk profile over the whole length (smooth start and stop, no stop at the
waypoints), with velocity feed-forward; a ``duration`` that would exceed the peak joint
speed is lengthened (said in the message). After the nominal time the last waypoint is held
for at most ``settle_timeout`` s until the error is within ``reach_tolerance``. Only the
engine calls differ between backends, so they come in as callables.

Units: radians, rad/s, seconds of simulated time.
"""

from __future__ import annotations

import math
from typing import Callable

import numpy as np

from tcf.errors import RobotError
from tcf.interfaces.robot import ArmModel, TrajectoryResult


def min_jerk(tau: float) -> tuple[float, float]:
    """Minimum-jerk time scaling s(tau) in [0, 1] and ds/dtau for tau in [0, 1]."""
    tau = min(max(tau, 0.0), 1.0)
    s = tau**3 * (10.0 - 15.0 * tau + 6.0 * tau * tau)
    ds = 30.0 * tau * tau * (1.0 - tau) ** 2
    return s, ds


def checked_waypoints(waypoints: np.ndarray, arm: ArmModel, backend: str) -> np.ndarray:
    """(K, dof) waypoints (rad) within ``arm``'s limits (1 mrad of slack, then clipped).

    Raises:
        RobotError: wrong shape, NaN/inf, or a joint outside its limits (named, with the fix).
    """
    dof = len(arm.joint_names)
    wp = np.asarray(waypoints, dtype=float)
    if wp.ndim == 1:
        wp = wp[None, :]
    if wp.ndim != 2 or wp.shape[1] != dof or wp.shape[0] == 0:
        raise RobotError(f"{backend} robot: waypoints must be (K, {dof}) joint values in rad, got shape {wp.shape}")
    if not np.all(np.isfinite(wp)):
        raise RobotError(f"{backend} robot: waypoints contain NaN or inf")
    lo, hi = np.asarray(arm.lower, float), np.asarray(arm.upper, float)
    bad = np.argwhere((wp < lo - 1e-3) | (wp > hi + 1e-3))
    if bad.size:
        k, j = bad[0]
        raise RobotError(
            f"{backend} robot: waypoint {k} joint {arm.joint_names[j]} = {wp[k, j]:.4f} rad is outside "
            f"[{lo[j]:.4f}, {hi[j]:.4f}]",
            "plan within the joint limits of arm.lower/arm.upper",
        )
    return np.clip(wp, lo, hi)


def follow_joint_path(
    q0: np.ndarray,
    waypoints: np.ndarray,
    duration: float,
    dt: float,
    max_joint_velocity: float,
    reach_tolerance: float,
    settle_timeout: float,
    command: Callable[[np.ndarray, np.ndarray], None],
    step: Callable[[], None],
    joint_positions: Callable[[], np.ndarray],
) -> TrajectoryResult:
    """Follow ``waypoints`` (checked, (K, dof) rad) from ``q0`` over ``duration`` s (module docstring).

    ``command(q, qd)`` sets the joint drive targets (rad, rad/s), ``step()`` advances the
    physics by ``dt`` s, ``joint_positions()`` reads the arm (rad). ``final_error`` is
    max |q - q_goal| (rad), ``duration`` the simulated time used (s).
    """
    path = np.vstack([np.asarray(q0, float), waypoints])
    dof = path.shape[1]
    seg = np.abs(np.diff(path, axis=0)).max(axis=1)  # inf-norm length of each segment (rad)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    length = float(cum[-1])
    message = ""
    # Peak speed of a minimum-jerk profile is 1.875 * length / T.
    t_min = 1.875 * length / max_joint_velocity
    total = float(duration)
    if total < t_min:
        message = f"duration {duration:.3f} s lengthened to {t_min:.3f} s (max_joint_velocity)"
        total = t_min
    steps = 0
    n = int(math.ceil(total / dt - 1e-9)) if length > 0 else int(round(max(total, 0.0) / dt))
    for k in range(1, n + 1):
        if length > 0:
            s, ds = min_jerk(k * dt / total)
            arc = s * length
            i = min(int(np.searchsorted(cum, arc, side="right")) - 1, len(seg) - 1)
            while i > 0 and seg[i] == 0.0:
                i -= 1
            frac = 0.0 if seg[i] == 0.0 else (arc - cum[i]) / seg[i]
            direction = (path[i + 1] - path[i]) / seg[i] if seg[i] > 0 else np.zeros(dof)
            q = path[i] + frac * (path[i + 1] - path[i])
            qd = direction * ds * length / total
        else:
            q, qd = path[-1], np.zeros(dof)
        command(q, qd)
        step()
        steps += 1
    goal = path[-1]
    command(goal, np.zeros(dof))
    err = float(np.abs(joint_positions() - goal).max())
    settle_steps = int(round(settle_timeout / dt))
    while err > reach_tolerance and settle_steps > 0:
        step()
        steps += 1
        settle_steps -= 1
        err = float(np.abs(joint_positions() - goal).max())
    reached = err <= reach_tolerance
    if not reached:
        message = (message + "; " if message else "") + (
            f"joint error {err:.4f} rad above reach_tolerance {reach_tolerance} (blocked or too heavy?)"
        )
    return TrajectoryResult(reached, err, steps * dt, message)
