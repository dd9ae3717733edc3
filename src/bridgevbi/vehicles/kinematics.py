"""Longitudinal motion of the vehicles: where each front axle is at every time step.

Three forms, all giving the front-axle position x_f(t) [m] in deck coordinates and its
signed velocity ẋ_f(t) [m/s]:

* constant speed: x_f = x_0 + d v t, d = ±1 the direction of travel;
* constant acceleration a [m/s²] along the direction of travel:
  x_f = x_0 + d (v t + a t²/2), until the vehicle stops (a < 0), where it then stays;
* a trajectory (time [s], position [m]) from a traffic model: a monotone cubic (PCHIP)
  interpolant, so position and velocity are continuous and no step of a cellular-automaton
  cell reaches the vehicle model as a jump; beyond its ends the vehicle moves on at its
  end velocity.

Contacts follow rigidly: x_c = x_f + d × offset_c with offset_c ≤ 0 behind the front axle.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt
import scipy.interpolate
from numpy.typing import NDArray

from bridgevbi.config.schema import schema_default
from bridgevbi.errors import ScenarioError, warn_input
from bridgevbi.validate import number

FloatArray = NDArray[np.float64]

#: A vehicle entry's ``direction`` and ``acceleration`` when it leaves them out (the
#: scenario schema's defaults).
DEFAULT_DIRECTION: int = schema_default("scenario", "vehicles.direction")
DEFAULT_ACCELERATION: float = schema_default("scenario", "vehicles.acceleration")


@dataclass(frozen=True)
class VehicleKinematics:
    """Front-axle motion of one vehicle.

    Attributes
    ----------
    position : float
        x_f(0) [m].
    speed : float
        |ẋ_f(0)| [m/s].
    direction : int
        +1 travels towards +x, −1 towards −x.
    acceleration : float
        [m/s²] along the direction of travel (negative brakes).
    trajectory_time, trajectory_position : ndarray or None
        Samples of a prescribed trajectory [s], [m]; when given they override the rest.
    """

    position: float
    speed: float
    direction: int = 1
    acceleration: float = 0.0
    trajectory_time: FloatArray | None = None
    trajectory_position: FloatArray | None = None

    def evaluate(self, t: npt.ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Front-axle position [m] and signed velocity [m/s] at times ``t`` [s]."""
        ts = np.asarray(t, dtype=float)
        if self.trajectory_time is not None:
            tt, xx = self.trajectory_time, self.trajectory_position
            # kinematics_from_spec sets the two samples together
            assert xx is not None
            spline = scipy.interpolate.PchipInterpolator(tt, xx, extrapolate=False)
            x = spline(np.clip(ts, tt[0], tt[-1]))
            v = spline.derivative()(np.clip(ts, tt[0], tt[-1]))
            v0, v1 = float(spline.derivative()(tt[0])), float(spline.derivative()(tt[-1]))
            before, after = ts < tt[0], ts > tt[-1]
            x = np.where(before, xx[0] + v0 * (ts - tt[0]), x)
            x = np.where(after, xx[-1] + v1 * (ts - tt[-1]), x)
            v = np.where(before, v0, np.where(after, v1, v))
            return x, v
        v0, a, d = self.speed, self.acceleration, self.direction
        if a < 0:
            t_stop = v0 / -a
            tc = np.minimum(ts, t_stop)
        else:
            tc = ts
        s = v0 * tc + 0.5 * a * tc**2
        v = np.where(ts <= tc, v0 + a * tc, 0.0) if a < 0 else v0 + a * ts
        return self.position + d * s, d * v


def kinematics_from_spec(spec: Mapping[str, Any], key: str) -> VehicleKinematics:
    """Read ``speed``, ``position``, ``direction``, ``acceleration`` or ``trajectory``."""
    direction = spec.get("direction", DEFAULT_DIRECTION)
    if direction not in (1, -1):
        raise ScenarioError(f"{key}.direction", f"expected 1 (towards +x) or -1, got {direction!r}")
    traj = spec.get("trajectory")
    if traj is not None:
        ignored = [k for k in ("speed", "position", "acceleration") if k in spec]
        if ignored:
            raise ScenarioError(
                f"{key}.{ignored[0]}",
                "a trajectory prescribes the whole motion; "
                "give either the trajectory or speed, position "
                "and acceleration",
            )
        if not isinstance(traj, dict) or "time" not in traj or "position" not in traj:
            raise ScenarioError(f"{key}.trajectory", "expected a mapping {time: [s], position: [m]}")
        try:
            tt = np.asarray(traj["time"], dtype=float)
            xx = np.asarray(traj["position"], dtype=float)
        except (TypeError, ValueError):
            raise ScenarioError(f"{key}.trajectory", "time and position must be lists of numbers") from None
        if tt.ndim != 1 or tt.shape != xx.shape or tt.size < 2:
            raise ScenarioError(f"{key}.trajectory", "time and position must be equal-length lists (≥ 2)")
        if not (np.all(np.isfinite(tt)) and np.all(np.isfinite(xx))):
            raise ScenarioError(f"{key}.trajectory", "values must be finite")
        if np.any(np.diff(tt) <= 0):
            raise ScenarioError(f"{key}.trajectory.time", "must be strictly increasing [s]")
        return VehicleKinematics(float(xx[0]), 0.0, direction, 0.0, tt, xx)
    for name in ("speed", "position"):
        if name not in spec:
            raise ScenarioError(
                f"{key}.{name}",
                "missing (expected a number: speed [m/s] > 0, position [m] of the front axle at t = 0)",
            )
    speed = number(spec["speed"], f"{key}.speed", "m/s")
    if speed < 0:
        raise ScenarioError(f"{key}.speed", f"expected a speed >= 0 [m/s]; use direction for -x, got {speed}")
    position = number(spec["position"], f"{key}.position", "m")
    accel = number(spec.get("acceleration", DEFAULT_ACCELERATION), f"{key}.acceleration", "m/s^2")
    if abs(accel) > MAX_TYRE_ACCELERATION:
        warn_input(
            f"{key}.acceleration",
            f"{accel:g} m/s^2 is beyond what tyres can transmit on a dry road (about "
            f"{MAX_TYRE_ACCELERATION:g} m/s^2, friction coefficient 0.8 times g)",
        )
    return VehicleKinematics(position, speed, direction, accel)


#: Largest longitudinal acceleration a tyre transmits: a peak friction coefficient of 0.8,
#: the low end of the usual values for dry asphalt (0.8-0.9), times g [m/s²].
MAX_TYRE_ACCELERATION = 0.8 * 9.81


def activity(
    front_position: FloatArray, direction: FloatArray, vehicle_length: FloatArray, enter: float, leave: float
) -> NDArray[np.bool_]:
    """Whether each vehicle takes part in each step.

    A vehicle travelling towards +x is active from when its front axle passes ``enter``
    until its rear axle passes ``leave`` (mirror image for −x).

    Parameters
    ----------
    front_position : ndarray (n_t, V) [m]
    direction : ndarray (V,)
    vehicle_length : ndarray (V,) [m]
    enter, leave : float
        The ends of the simulated road (approach start and exit end for +x travel) [m].
    """
    d = direction[None, :]
    lead = front_position
    trail = front_position - d * vehicle_length[None, :]
    forward = (lead >= enter) & (trail <= leave)
    backward = (lead <= leave) & (trail >= enter)
    return np.where(d > 0, forward, backward)


def exit_time(
    kinematics: Sequence[VehicleKinematics],
    vehicle_length: Iterable[float],
    bridge_start: float,
    bridge_end: float,
    horizon: float = 7200.0,
    step: float = 0.05,
) -> float | None:
    """Earliest time [s] from which every vehicle's rear axle has left the deck, or None
    (some vehicle still on or before the deck after ``horizon`` [s]).

    The latest of the vehicles' own exit times: in closed form for constant speed or
    acceleration, on a grid of ``step`` refined by bisection to 1e-9 s for a trajectory.
    """
    times: list[float] = []
    for kin, length in zip(kinematics, vehicle_length):
        if kin.trajectory_time is None:
            t = _uniform_motion_exit(kin, float(length), bridge_start, bridge_end)
        else:
            t = _searched_exit([kin], [length], bridge_start, bridge_end, horizon, step)
        if t is None or t > horizon:
            return None
        times.append(t)
    return float(max(times)) if times else 0.0


def _uniform_motion_exit(
    kin: VehicleKinematics, length: float, bridge_start: float, bridge_end: float
) -> float | None:
    """Time [s] at which the rear axle passes the exit end: travelled distance
    s(t) = v t + a t²/2 (held once a braking vehicle stops) equal to the distance D from
    the rear axle at t = 0 to the exit end; 0 if it is already past it, None if a braking
    vehicle stops before."""
    if kin.direction > 0:
        distance = bridge_end + length - kin.position
    else:
        distance = kin.position + length - bridge_start
    if distance < 0:
        return 0.0
    v, a = kin.speed, kin.acceleration
    if a == 0.0:
        return distance / v if v > 0 else None
    if a < 0 and v * v / (-2.0 * a) <= distance:  # stops before: distance to standstill
        return None
    # the smaller root of a t²/2 + v t - D = 0, written without the cancellation of
    # (-v + sqrt(v² + 2 a D)) / a for small |a|
    root = np.sqrt(max(v * v + 2.0 * a * distance, 0.0))
    return 2.0 * distance / (v + root) if v + root > 0 else None


def _searched_exit(
    kinematics: Sequence[VehicleKinematics],
    vehicle_length: Sequence[float],
    bridge_start: float,
    bridge_end: float,
    horizon: float,
    step: float,
) -> float | None:
    def gone(times: npt.ArrayLike) -> NDArray[np.bool_]:
        t = np.atleast_1d(np.asarray(times, float))
        out = np.ones(t.size, dtype=bool)
        for kin, length in zip(kinematics, vehicle_length):
            x, _ = kin.evaluate(t)
            trail = x - kin.direction * length
            out &= trail > bridge_end if kin.direction > 0 else trail < bridge_start
        return out

    t = np.arange(0.0, horizon + step, step)
    g = gone(t)
    not_gone = np.nonzero(~g)[0]
    if not_gone.size == 0:
        return 0.0
    k = not_gone[-1]
    if k + 1 >= t.size:
        return None
    lo, hi = t[k], t[k + 1]
    while hi - lo > 1e-9:
        mid = 0.5 * (lo + hi)
        if gone(mid)[0]:
            hi = mid
        else:
            lo = mid
    return float(hi)
