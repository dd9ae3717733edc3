r"""Smooth front-axle trajectories from cellular-automaton traffic.

Why
---
A Nagel–Schreckenberg vehicle jumps by whole 7.5 m cells once a second: its speed changes
by 7.5 m/s in one step when it accelerates (7.5 m/s²) and by up to v_max cells per step when
it brakes (up to 37.5 m/s²).  The engine moves each vehicle along a monotone cubic (PCHIP)
interpolant of the ``trajectory`` samples it is given, so those samples must describe a
motion a vehicle can perform: position non-decreasing along the direction of travel,
continuous speed, bounded acceleration — and no two vehicles in a lane may overlap.

Method (:func:`smooth_trajectory`)
----------------------------------
The reference is the CA position interpolated linearly between the steps, :math:`r(t)`
(the CA vehicle moving at its step speed :math:`\dot r` during each step).  On a uniform
output grid :math:`t_j = t_0 + jh` (:math:`h` = ``dt_out``) the smoothed motion has a
constant acceleration :math:`a_j` in each interval, so it is a C¹ piecewise quadratic,
sampled exactly.  The accelerations are chosen forward in time:

1. *tracking* of a target :math:`z` (the reference, or the bound below when that is lower):
   :math:`a_j^\ast = \ddot z_j + \omega^2 (z_j - x_j) + 2\omega(\dot z_j - v_j)`, critically
   damped (:math:`\omega` = ``tracking_frequency`` [rad/s]) with the target's acceleration
   fed forward, so that a follower copies its leader's motion instead of amplifying it;
2. *limits*: :math:`-D(v_j) \le a_j \le A(v_j)` and :math:`|a_j - a_{j-1}| \le J h`
   (jerk limit :math:`J` = ``max_jerk``), where

   * :math:`A \le a_\max - Jh/2` and :math:`D \le d_\max - Jh/2`: a PCHIP through samples of
     a piecewise quadratic overshoots an acceleration jump :math:`\Delta a` by about
     :math:`\Delta a / 2 \le Jh/2`;
   * :math:`a + 1.5\,a^2 h / v \le (1 + \tau) L - Jh/2` (:math:`L` the limit,
     :math:`\tau` = 5 %): at a node PCHIP takes the harmonic mean of the neighbouring
     secants :math:`v \mp a h/2`, i.e. :math:`v - a^2h^2/(4v)`, and that error of the slope
     puts about :math:`1.5\,a^2 h / v` on PCHIP's second derivative — large at low speed;
   * :math:`D(v)` also lets the vehicle come to rest at the jerk limit (the brake is
     released by :math:`Jh` per step so that speed and acceleration reach 0 together), so
     stopping needs no jump of the acceleration;

3. *safety*: :math:`a_j` is lowered (bisection) until, from the next state, the hardest
   allowed braking (the lowest trajectory any later choice can give) stays below the upper
   bound :math:`U` at every later grid point and, once at rest, below the minimum of
   :math:`U` over the rest of the time.  Taking that hardest braking keeps this true, so by
   induction :math:`x_j \le U_j` at every grid point, less a margin :math:`d_\max h^2/8` for
   the bulge of the parabola between grid points.  The future of :math:`U` is known (the
   smoothing is off-line), so the vehicle starts braking early for a CA stop it could not
   make in one step.

For one vehicle :math:`U = r +` ``max_lead`` (and ``upper`` when given): with ``max_lead
= 0`` it is never ahead of its CA self, so never closer to the CA vehicle in front.  The
price is a lag: the smoothed vehicle can neither accelerate nor brake like the CA, so it
falls behind after every stop and catches up while the CA vehicle is slowed (in the
default traffic 25–35 m on average, up to about 180 m after a stop).

The acceleration of the piecewise quadratic never exceeds the limits; the PCHIP of the
samples reproduces it to within a centimetre and its acceleration stays within the limits
plus about 5 % (the tests allow 6 %).

All vehicles of a direction (:func:`smooth_lane`)
--------------------------------------------------
Vehicles smoothed one by one could run into each other when a leader lags more than its
follower, and coupling them through their whole smoothed paths (each bounded by the path of
the one ahead) does not settle: on a ring every vehicle is ultimately its own leader and the
lags grow lap after lap.  :func:`smooth_lane` therefore moves all vehicles of a direction
together, step by step — a causal microsimulation driven by the automaton:

* each vehicle tracks the lower of its reference and the rear of the vehicle ahead in its
  (smoothed) lane less ``time_gap`` × speed, with that vehicle's acceleration fed forward;
* *safety*: its acceleration is limited (as in step 3 above) so that its own hardest
  braking stays behind the **hardest braking of the vehicle ahead from that vehicle's
  present state**, less its length and ``min_gap``.  Whatever the vehicle ahead does
  next, it cannot come lower than that curve (its reachable motions from its next state
  are a subset of those from the present one), so the property is kept from step to step
  and the clear gap is never negative;
* a lane change of the automaton is made as soon as it is safe in the same sense for the
  vehicle (behind its new leader) and for its new follower; until then it waits, so a
  lane change may come a little later than in the automaton (or not at all if the
  automaton changes back first).  Leaving a lane never makes the old follower unsafe
  (it was behind the changer, which was behind its leader);
* at the start, vehicles that could not stop behind their leader are slowed down.

Lengths are the automaton cell footprints unless given.  On the default busy traffic the
smoothed vehicles keep the automaton's mean speed to within 2 % and lag it by 20–60 m on
average (a few hundred metres at worst for a vehicle held up behind one the automaton
lets it pass, whose lane change had to wait).

The smoothed trajectories become engine vehicles in :mod:`bridgevbi.traffic.vehicles`.

Sources
-------
Nagel & Schreckenberg (1992), J. Phys. I France 2, 2221; Fritsch & Carlson (1980), SIAM J.
Numer. Anal. 17, 238, and scipy's ``PchipInterpolator`` (the monotone cubic the engine
uses).
"""

from __future__ import annotations

import math
from typing import cast

import numba
import numpy as np
import pandas as pd

from bridgevbi._jit import JIT as _JIT
from bridgevbi.errors import ScenarioError
from bridgevbi.validate import number

#: Relative overshoot of PCHIP's acceleration that the speed-dependent limits allow for.
PCHIP_TOLERANCE = 0.05


@numba.njit(**_JIT)
def _pchip_limit(v, limit, h, jerk, tol):
    """Largest |a| at speed v whose PCHIP image stays within (1 + tol) limit (module doc)."""
    cap = limit - 0.5 * jerk * h
    if v <= 0.0:
        return 0.0
    lp = (1.0 + tol) * limit - 0.5 * jerk * h
    b = (math.sqrt(1.0 + 6.0 * h * lp / v) - 1.0) * v / (3.0 * h)
    return b if b < cap else cap


@numba.njit(**_JIT)
def _hardest_braking(v, a_prev, h, dec, jerk, tol):
    """Lowest acceleration allowed in the next interval from speed v after a_prev."""
    # largest deceleration from which the braking can still be released at the jerk limit
    # in steps of J h so that speed and acceleration reach 0 together:
    # v = J h^2 sum_{i=0}^{f} (m - i), f = floor(m)
    q = v / (jerk * h * h)
    f = math.floor((math.sqrt(1.0 + 8.0 * q) - 1.0) / 2.0)
    dv = (q / (f + 1.0) + f / 2.0) * jerk * h
    pb = _pchip_limit(v, dec, h, jerk, tol)
    if dv > pb:
        dv = pb
    a = a_prev - jerk * h
    if a < -dv:
        a = -dv
    if a > a_prev + jerk * h:
        a = a_prev + jerk * h
    if v + a * h < 0.0:
        a = -v / h
    return a


@numba.njit(**_JIT)
def _braking_step(x, v, a_prev, h, dec, jerk, tol):
    """One grid step of the hardest braking: new position, speed and acceleration (the
    vehicle stops at v = 0 and does not reverse)."""
    a = _hardest_braking(v, a_prev, h, dec, jerk, tol)
    x += v * h + 0.5 * a * h * h
    v += a * h
    if v < 0.0:
        v = 0.0
    if v == 0.0 and a < 0.0:
        a = 0.0
    return x, v, a


@numba.njit(**_JIT)
def _feasible(j, x, v, a_prev, upper, upper_suffix_min, h, dec, jerk, tol, margin):
    """Whether the hardest braking from (x, v) at grid point j stays below the bound."""
    n = upper.size
    if x > upper[j] - margin:
        return False
    k = j
    while True:
        if v <= 0.0 and a_prev >= 0.0:
            return x <= upper_suffix_min[k] - margin
        x, v, a_prev = _braking_step(x, v, a_prev, h, dec, jerk, tol)
        k += 1
        if k >= n:
            return True  # no bound is known beyond the grid
        if x > upper[k] - margin:
            return False


@numba.njit(**_JIT)
def _track(target, target_speed, target_acc, upper, x0, v0, h, acc, dec, jerk, omega, tol, margin):
    n = target.size
    x = np.empty(n)
    v = np.empty(n)
    a_out = np.zeros(n)
    suffix = upper.copy()
    for k in range(n - 2, -1, -1):
        if suffix[k + 1] < suffix[k]:
            suffix[k] = suffix[k + 1]
    # a start the bound allows: the reference state, else slower, else further back
    a_prev = 0.0
    if not _feasible(0, x0, v0, 0.0, upper, suffix, h, dec, jerk, tol, margin):
        lo, hi = 0.0, v0
        if _feasible(0, x0, 0.0, 0.0, upper, suffix, h, dec, jerk, tol, margin):
            for _ in range(50):
                mid = 0.5 * (lo + hi)
                if _feasible(0, x0, mid, 0.0, upper, suffix, h, dec, jerk, tol, margin):
                    lo = mid
                else:
                    hi = mid
            v0 = lo
        else:
            v0 = 0.0
            x0 = suffix[0] - 2.0 * margin
    x[0] = x0
    v[0] = v0
    for j in range(n - 1):
        xj = x[j]
        vj = v[j]
        # critically damped tracking of the target, with its acceleration fed forward
        want = target_acc[j] + omega * omega * (target[j] - xj) + 2.0 * omega * (target_speed[j] - vj)
        lo = _hardest_braking(vj, a_prev, h, dec, jerk, tol)
        hi = a_prev + jerk * h
        top = _pchip_limit(vj, acc, h, jerk, tol)
        if top < 0.3 * jerk * h:
            top = 0.3 * jerk * h  # lets a vehicle at rest start
        if hi > top:
            hi = top
        if hi < lo:
            hi = lo
        a = want
        if a > hi:
            a = hi
        if a < lo:
            a = lo
        if not _feasible(
            j + 1,
            xj + vj * h + 0.5 * a * h * h,
            max(vj + a * h, 0.0),
            a,
            upper,
            suffix,
            h,
            dec,
            jerk,
            tol,
            margin,
        ):
            b_lo, b_hi = lo, a
            for _ in range(24):
                mid = 0.5 * (b_lo + b_hi)
                if _feasible(
                    j + 1,
                    xj + vj * h + 0.5 * mid * h * h,
                    max(vj + mid * h, 0.0),
                    mid,
                    upper,
                    suffix,
                    h,
                    dec,
                    jerk,
                    tol,
                    margin,
                ):
                    b_lo = mid
                else:
                    b_hi = mid
            a = b_lo
        if vj + a * h < 0.0:
            a = -vj / h
        a_out[j] = a
        a_prev = a
        x[j + 1] = xj + vj * h + 0.5 * a * h * h
        v[j + 1] = vj + a * h
        if v[j + 1] < 0.0:
            v[j + 1] = 0.0
    a_out[n - 1] = a_prev
    return x, v, a_out


@numba.njit(**_JIT)
def _braking_curve(x, v, a_prev, h, dec, jerk, tol, out):
    """Positions of the hardest braking from (x, v) after a_prev at out.size grid points."""
    out[0] = x
    for m in range(1, out.size):
        if v <= 0.0 and a_prev >= 0.0:
            out[m] = x
            continue
        x, v, a_prev = _braking_step(x, v, a_prev, h, dec, jerk, tol)
        out[m] = x


@numba.njit(**_JIT)
def _safe(g, m0, x, v, a_prev, own, own_min, lead_curve, lead_shift, has_leader, h, dec, jerk, tol, margin):
    """Whether the hardest braking from (x, v) at grid point g stays below both bounds.

    own, own_min: the vehicle's own bound and its suffix minimum on the grid; lead_curve:
    the leader's hardest braking from the current step (index m0 is grid point g), shifted
    by lead_shift (frame offset minus the leader's length and the minimum gap).
    """
    n = own.size
    last = lead_curve.size - 1
    m = m0
    while True:
        if g >= n:
            return True  # nothing is known beyond the grid
        b = own[g]
        if has_leader:
            lb = lead_curve[m if m < last else last] + lead_shift
            if lb < b:
                b = lb
        if x > b - margin:
            return False
        if v <= 0.0 and a_prev >= 0.0:
            # at rest from here on; the leader's curve is non-decreasing and at rest by its end
            b = own_min[g]
            if has_leader:
                lb = lead_curve[last] + lead_shift
                if lb < b:
                    b = lb
            return x <= b - margin
        x, v, a_prev = _braking_step(x, v, a_prev, h, dec, jerk, tol)
        g += 1
        m += 1


@numba.njit(**_JIT)
def _neighbours(x, lane, n_lanes, L):
    """Per lane, vehicles sorted by wrapped front position: (order, start of each lane)."""
    n = x.size
    key = np.empty(n)
    for i in range(n):
        w = x[i] - math.floor(x[i] / L) * L
        key[i] = lane[i] * 4.0 * L + w
    order = np.argsort(key)
    start = np.zeros(n_lanes + 1, np.int64)
    for i in range(n):
        start[lane[i] + 1] += 1
    for k in range(n_lanes):
        start[k + 1] += start[k]
    return order, start


@numba.njit(**_JIT)
def _ahead(i, x, order, start, lane_k, L):
    """(vehicle ahead of i's front in lane_k, distance of its front ahead of i's front [m]),
    and the one behind (vehicle, distance), cyclic; -1 if none other."""
    s0, s1 = start[lane_k], start[lane_k + 1]
    best_a, da = -1, 1e300
    best_b, db = -1, 1e300
    for p in range(s0, s1):
        q = order[p]
        if q == i:
            continue
        d = (x[q] - x[i]) - math.floor((x[q] - x[i]) / L) * L  # in [0, L)
        if d < da:
            best_a, da = q, d
        dbk = L - d if d > 0.0 else 0.0
        if dbk < db:
            best_b, db = q, dbk
    return best_a, da, best_b, db


@numba.njit(**_JIT)
def _ring(
    ref,
    ref_speed,
    own,
    own_min,
    ca_lane,
    back,
    n_lanes,
    L,
    h,
    acc,
    dec,
    jerk,
    omega,
    tol,
    margin,
    clearance,
    time_gap,
    horizon,
):
    """Move all vehicles together (see smooth_lane); ref, ref_speed, ca_lane are
    (grid, vehicle), own and own_min (vehicle, grid)."""
    n_g, n = ref.shape
    x = np.empty((n_g, n))
    v = np.empty((n_g, n))
    a = np.zeros((n_g, n))
    lane = np.empty((n_g, n), np.int64)
    gap = np.full((n_g, n), np.nan)
    curve = np.empty((n, horizon + 1))
    xs = ref[0].copy() - margin
    vs = np.maximum(ref_speed[0].copy(), 0.0)
    ap = np.zeros(n)
    ln = ca_lane[0].copy()
    leader = np.full(n, -1, np.int64)
    shift = np.zeros(n)
    stats = np.zeros(3, np.int64)  # lane changes made, steps a change waited, starts slowed

    for _sweep in range(n + 2):
        # the start: slow down (then move back) vehicles that could not stop behind their leader
        order, start = _neighbours(xs, ln, n_lanes, L)
        for i in range(n):
            _braking_curve(xs[i], vs[i], ap[i], h, dec, jerk, tol, curve[i])
        changed = False
        for i in range(n):
            q, d, _, _ = _ahead(i, xs, order, start, ln[i], L)
            sh = xs[i] + d - xs[q] - back[q] if q >= 0 else 0.0
            if _safe(
                0,
                0,
                xs[i],
                vs[i],
                ap[i],
                own[i],
                own_min[i],
                curve[max(q, 0)],
                sh,
                q >= 0,
                h,
                dec,
                jerk,
                tol,
                margin,
            ):
                continue
            lo, hi = 0.0, vs[i]
            if _safe(
                0,
                0,
                xs[i],
                0.0,
                0.0,
                own[i],
                own_min[i],
                curve[max(q, 0)],
                sh,
                q >= 0,
                h,
                dec,
                jerk,
                tol,
                margin,
            ):
                for _ in range(50):
                    mid = 0.5 * (lo + hi)
                    if _safe(
                        0,
                        0,
                        xs[i],
                        mid,
                        0.0,
                        own[i],
                        own_min[i],
                        curve[max(q, 0)],
                        sh,
                        q >= 0,
                        h,
                        dec,
                        jerk,
                        tol,
                        margin,
                    ):
                        lo = mid
                    else:
                        hi = mid
                vs[i] = lo
            else:
                vs[i] = 0.0
                lim = own_min[i, 0]
                if q >= 0 and curve[q, 0] + sh < lim:  # the leader's curve is lowest now
                    lim = curve[q, 0] + sh
                xs[i] = min(xs[i], lim - 2.0 * margin)
            stats[2] += 1
            changed = True
        if not changed:
            break

    for j in range(n_g):
        # ---- lane changes towards the automaton lane, when safe for both new neighbours ----
        if j > 0 and n_lanes > 1:
            for i in range(n):
                want = ca_lane[min(j + 1, n_g - 1), i]
                if want == ln[i]:
                    continue
                order, start = _neighbours(xs, ln, n_lanes, L)
                tgt = ln[i] + 1 if want > ln[i] else ln[i] - 1
                qa, da, qb, db = _ahead(i, xs, order, start, tgt, L)
                ok = True
                tmp = curve[i]
                _braking_curve(xs[i], vs[i], ap[i], h, dec, jerk, tol, tmp)
                if qa >= 0:
                    lc = np.empty(horizon + 1)
                    _braking_curve(xs[qa], vs[qa], ap[qa], h, dec, jerk, tol, lc)
                    sh = xs[i] + da - xs[qa] - back[qa]
                    ok = _safe(
                        j, 0, xs[i], vs[i], ap[i], own[i], own_min[i], lc, sh, True, h, dec, jerk, tol, margin
                    )
                if ok and qb >= 0:
                    sh = xs[qb] + db - xs[i] - back[i]
                    ok = _safe(
                        j,
                        0,
                        xs[qb],
                        vs[qb],
                        ap[qb],
                        own[qb],
                        own_min[qb],
                        tmp,
                        sh,
                        True,
                        h,
                        dec,
                        jerk,
                        tol,
                        margin,
                    )
                if ok:
                    ln[i] = tgt
                    stats[0] += 1
                else:
                    stats[1] += 1
        # ---- leaders and their hardest braking from now ----
        order, start = _neighbours(xs, ln, n_lanes, L)
        for i in range(n):
            _braking_curve(xs[i], vs[i], ap[i], h, dec, jerk, tol, curve[i])
        for i in range(n):
            q, d, _, _ = _ahead(i, xs, order, start, ln[i], L)
            leader[i] = q
            shift[i] = xs[i] + d - xs[q] - back[q] if q >= 0 else 0.0
        # ---- record the state at t_j ----
        for i in range(n):
            x[j, i] = xs[i]
            v[j, i] = vs[i]
            lane[j, i] = ln[i]
            if leader[i] >= 0:
                gap[j, i] = xs[leader[i]] + shift[i] - xs[i]  # distance to the bound
        if j == n_g - 1:
            break
        # ---- accelerations (parallel: every check uses the states at t_j) ----
        for i in range(n):
            q = leader[i]
            xi, vi = xs[i], vs[i]
            tz, tv, ta = ref[j, i], ref_speed[j, i], 0.0
            if q >= 0:
                # follow the leader at a time gap (like the automaton's v <= gap), never closer
                lz = xs[q] + shift[i] - clearance - time_gap * vi
                if lz < tz:
                    tz, tv, ta = lz, vs[q], ap[q]
            want = ta + omega * omega * (tz - xi) + 2.0 * omega * (tv - vi)
            lo = _hardest_braking(vi, ap[i], h, dec, jerk, tol)
            hi = ap[i] + jerk * h
            top = _pchip_limit(vi, acc, h, jerk, tol)
            if top < 0.3 * jerk * h:
                top = 0.3 * jerk * h
            if hi > top:
                hi = top
            if hi < lo:
                hi = lo
            ai = min(max(want, lo), hi)
            lc = curve[max(q, 0)]
            if not _safe(
                j + 1,
                1,
                xi + vi * h + 0.5 * ai * h * h,
                max(vi + ai * h, 0.0),
                ai,
                own[i],
                own_min[i],
                lc,
                shift[i],
                q >= 0,
                h,
                dec,
                jerk,
                tol,
                margin,
            ):
                b_lo, b_hi = lo, ai
                for _ in range(24):
                    mid = 0.5 * (b_lo + b_hi)
                    if _safe(
                        j + 1,
                        1,
                        xi + vi * h + 0.5 * mid * h * h,
                        max(vi + mid * h, 0.0),
                        mid,
                        own[i],
                        own_min[i],
                        lc,
                        shift[i],
                        q >= 0,
                        h,
                        dec,
                        jerk,
                        tol,
                        margin,
                    ):
                        b_lo = mid
                    else:
                        b_hi = mid
                ai = b_lo
            if vi + ai * h < 0.0:
                ai = -vi / h
            a[j, i] = ai
        for i in range(n):
            ai = a[j, i]
            xs[i] += vs[i] * h + 0.5 * ai * h * h
            vs[i] = max(vs[i] + ai * h, 0.0)
            ap[i] = ai
    return x, v, a, lane, gap, stats


#: How far below a bound the tracking target is kept [m], so that following a leader does
#: not ride the safety limit (which would brake at the last moment).
TARGET_CLEARANCE = 0.1


def output_grid(time, dt_out: float) -> np.ndarray:
    """The output times t_0 + j dt_out ≤ t_last [s] of :func:`smooth_trajectory`."""
    time = np.asarray(time, dtype=float)
    n = math.floor((time[-1] - time[0]) / dt_out + 1e-9) + 1
    return time[0] + dt_out * np.arange(n)


def _reference(time, position, grid):
    ref = np.interp(grid, time, position)
    slope = np.diff(position) / np.diff(time)
    k = np.clip(np.searchsorted(time, grid, side="right") - 1, 0, slope.size - 1)
    return ref, slope[k]


def _check_limits(max_acceleration, max_deceleration, dt_out, max_jerk, tracking_frequency=1.0):
    for key, val, unit in (
        ("max_acceleration", max_acceleration, "m/s^2"),
        ("max_deceleration", max_deceleration, "m/s^2"),
        ("dt_out", dt_out, "s"),
        ("max_jerk", max_jerk, "m/s^3"),
        ("tracking_frequency", tracking_frequency, "rad/s"),
    ):
        number(val, key, unit, positive=True)
    for key, val in (("max_acceleration", max_acceleration), ("max_deceleration", max_deceleration)):
        if max_jerk * dt_out >= val:
            raise ScenarioError(
                "dt_out", f"max_jerk * dt_out must be below {key} ({max_jerk} * {dt_out} >= {val}) [m/s^2]"
            )


def _check_trajectory(time, position):
    try:
        t = np.asarray(time, dtype=float)
        s = np.asarray(position, dtype=float)
    except (TypeError, ValueError):
        raise ScenarioError("trajectory", "time [s] and position [m] must be sequences of numbers") from None
    if t.ndim != 1 or t.shape != s.shape or t.size < 2:
        raise ScenarioError("trajectory", "time and position must be equal-length 1-d sequences (>= 2)")
    if not (np.isfinite(t).all() and np.isfinite(s).all()):
        raise ScenarioError("trajectory", "time and position must be finite")
    if np.any(np.diff(t) <= 0):
        raise ScenarioError("trajectory.time", "must be strictly increasing [s]")
    if np.any(np.diff(s) < 0):
        raise ScenarioError(
            "trajectory.position", "must be non-decreasing [m] (distance along the direction of travel)"
        )
    return t, s


def _run(grid, ref, ref_speed, lead, bound, bound_speed, bound_acc, acc, dec, jerk, omega, h):
    """Smooth one reference under ``bound`` (with its derivatives for the target)."""
    own = ref + lead
    follow = bound - TARGET_CLEARANCE < own
    target = np.where(follow, bound - TARGET_CLEARANCE, ref)
    target_speed = np.where(follow, bound_speed, ref_speed)
    target_acc = np.where(follow, bound_acc, 0.0)
    upper = np.minimum(own, bound)
    scale = float(np.abs(upper[np.isfinite(upper)]).max(initial=1.0))
    margin = dec * h * h / 8.0 + 1e-12 * scale
    x0 = min(ref[0], upper[0]) - margin
    return _track(
        np.ascontiguousarray(target, dtype=float),
        np.ascontiguousarray(target_speed, dtype=float),
        np.ascontiguousarray(target_acc, dtype=float),
        np.ascontiguousarray(upper, dtype=float),
        float(x0),
        float(max(ref_speed[0], 0.0)),
        float(h),
        float(acc),
        float(dec),
        float(jerk),
        float(omega),
        PCHIP_TOLERANCE,
        float(margin),
    )


def smooth_trajectory(
    time,
    position,
    max_acceleration: float = 3.0,
    max_deceleration: float = 6.0,
    dt_out: float = 0.1,
    *,
    max_jerk: float = 3.0,
    max_lead: float = 0.0,
    upper=None,
    tracking_frequency: float = 1.0,
    return_speed: bool = False,
):
    """Smooth front-axle trajectory following a cellular-automaton trajectory.

    Parameters
    ----------
    time : array_like (n,)
        Automaton times [s], strictly increasing (usually every 1 s).
    position : array_like (n,)
        Distance travelled by the front [m], non-decreasing (e.g. ``position_m``).
    max_acceleration, max_deceleration : float
        Bounds a ≤ max_acceleration and −a ≤ max_deceleration of the acceleration [m/s²].
    dt_out : float
        Spacing of the output samples [s].
    max_jerk : float
        Bound of the rate of change of the acceleration [m/s³].
    max_lead : float
        How far the smoothed vehicle may be ahead of the automaton position [m].
    upper : array_like, optional
        Further upper bound of the position at the output times ``output_grid(time,
        dt_out)`` [m], e.g. the rear of the vehicle ahead; its derivatives (by finite
        differences) are fed forward where it is the target.
    tracking_frequency : float
        ω of the critically damped tracking [rad/s].
    return_speed : bool
        Also return the speed [m/s] and acceleration [m/s²] at the output times.

    Returns
    -------
    t : ndarray
        Output times [s], spacing ``dt_out``.
    x : ndarray
        Positions [m]: non-decreasing, ≤ reference + max_lead and ≤ upper.
    v, a : ndarray
        Only with ``return_speed``: speed [m/s] and the acceleration of each interval
        [m/s²] (constant from t_j to t_j+1).

    Raises
    ------
    ScenarioError
        For invalid input (naming ``trajectory.time``, ``max_acceleration``, …).
    """
    t, s = _check_trajectory(time, position)
    _check_limits(max_acceleration, max_deceleration, dt_out, max_jerk, tracking_frequency)
    if not np.isfinite(max_lead) or max_lead < 0:
        raise ScenarioError("max_lead", f"expected a finite number >= 0 [m], got {max_lead!r}")
    grid = output_grid(t, dt_out)
    ref, ref_speed = _reference(t, s, grid)
    if upper is None:
        bound = np.full(grid.size, np.inf)
        bound_speed = bound_acc = np.zeros(grid.size)
    else:
        bound = np.asarray(upper, dtype=float)
        if bound.shape != grid.shape or np.isnan(bound).any():
            raise ScenarioError("upper", f"expected {grid.size} numbers [m], one per output time")
        fin = np.where(np.isfinite(bound), bound, 0.0)
        bound_speed = np.gradient(fin, dt_out) if grid.size > 1 else np.zeros(1)
        bound_acc = np.gradient(bound_speed, dt_out) if grid.size > 1 else np.zeros(1)
    x, v, a = _run(
        grid,
        ref,
        ref_speed,
        float(max_lead),
        bound,
        bound_speed,
        bound_acc,
        max_acceleration,
        max_deceleration,
        max_jerk,
        tracking_frequency,
        dt_out,
    )
    return (grid, x, v, a) if return_speed else (grid, x)


def _pivot(trajectories: pd.DataFrame):
    need = {"time_s", "vehicle_id", "lane", "position_m"}
    missing = need - set(trajectories.columns)
    if missing:
        raise ScenarioError("trajectories", f"missing columns {sorted(missing)}")
    if "direction" in trajectories and trajectories["direction"].nunique() > 1:
        raise ScenarioError("trajectories.direction", "expected one direction (call once per direction)")
    df = trajectories.sort_values(["vehicle_id", "time_s"], kind="stable")
    times = np.unique(df["time_s"].to_numpy(dtype=float))
    ids = np.unique(df["vehicle_id"].to_numpy())
    if times.size < 2 or len(df) != times.size * ids.size:
        raise ScenarioError("trajectories", "every vehicle needs a row at every time (>= 2 times)")
    shape = (ids.size, times.size)
    pos = df["position_m"].to_numpy(dtype=float).reshape(shape).T
    lane = df["lane"].to_numpy().astype(np.int64).reshape(shape).T
    if np.any(np.diff(pos, axis=0) < 0):
        raise ScenarioError("trajectories.position_m", "must be non-decreasing in time for every vehicle")
    first = df.groupby("vehicle_id", sort=True).head(1).reset_index(drop=True)
    return times, ids, pos, lane, first


def _lengths(trajectories, first, vehicle_length):
    if vehicle_length is None:
        cells = trajectories.attrs.get("class_cells")
        dx = trajectories.attrs.get("cell_length")
        if cells is None or dx is None or "class" not in first:
            raise ScenarioError(
                "vehicle_length",
                "give the vehicle lengths [m] (one number, or by class "
                "or vehicle_id), or trajectories from simulate_automaton",
            )
        vehicle_length = {k: c * dx for k, c in cells.items()}
    if np.isscalar(vehicle_length):
        # a scalar here is a number of metres (np.isscalar's guard also admits str and complex)
        out = np.full(len(first), float(cast(float, vehicle_length)))
    else:
        by_class = "class" in first and set(map(str, first["class"])) <= set(map(str, vehicle_length))
        keys = first["class"].astype(str) if by_class else first["vehicle_id"]
        try:
            out = np.array([float(vehicle_length[k]) for k in keys])
        except KeyError as exc:
            raise ScenarioError("vehicle_length", f"no length [m] for {exc.args[0]!r}") from None
    if not (np.isfinite(out).all() and (out > 0).all()):
        raise ScenarioError("vehicle_length", "expected finite lengths > 0 [m]")
    return out


def _road_length(trajectories, road_length):
    if road_length is None:
        road_length = trajectories.attrs.get("road_length")
    if road_length is None or not np.isfinite(road_length) or road_length <= 0:
        raise ScenarioError(
            "road_length", "give the ring length [m] (or trajectories from simulate_automaton)"
        )
    return float(road_length)


def smooth_lane(
    trajectories: pd.DataFrame,
    max_acceleration: float = 3.0,
    max_deceleration: float = 6.0,
    dt_out: float = 0.1,
    *,
    road_length=None,
    vehicle_length=None,
    min_gap: float = 0.0,
    max_lead: float = 0.0,
    max_jerk: float = 3.0,
    tracking_frequency: float = 1.0,
    time_gap: float = 1.0,
    horizon: float = 20.0,
) -> pd.DataFrame:
    """Smooth all vehicles of one direction together, so that no two in a lane overlap.

    Parameters
    ----------
    trajectories : pandas.DataFrame
        Automaton rows of one direction (``time_s``, ``vehicle_id``, ``lane``,
        ``position_m``, optionally ``class`` and ``direction``), every vehicle at every
        time — e.g. ``simulate_automaton(...).trajectories`` of one direction and a time
        window.  All vehicles of the ring must be there: any may be the one ahead.
    max_acceleration, max_deceleration, dt_out, max_jerk, max_lead, tracking_frequency
        As in :func:`smooth_trajectory`.
    road_length : float, optional
        Ring length [m]; default ``trajectories.attrs["road_length"]``.
    vehicle_length : float or mapping, optional
        Length [m], one for all, or per class, or per vehicle_id; default the cell
        footprint (``attrs["class_cells"]`` × ``attrs["cell_length"]``).
    min_gap : float
        Clear distance always kept behind the rear of the vehicle ahead [m].
    time_gap : float
        Time gap [s] at which a vehicle held up by the one ahead follows it (the target
        is that rear less time_gap × speed; the automaton's own rule v ≤ gap is a time gap
        of one step).  A wish, not a constraint: the hard limit is the braking rule below.
    horizon : float
        Longest braking looked at [s]; must cover a stop from the highest speed.

    Returns
    -------
    pandas.DataFrame
        One row per vehicle and output time, ordered by vehicle then time: ``time_s``
        [s], ``vehicle_id``, ``direction`` (if given), ``lane`` (the lane of the smoothed
        vehicle), ``automaton_lane``, ``position_m`` (unwrapped front [m], like the input),
        ``speed_mps`` [m/s], ``acceleration_mps2`` [m/s²] (of the interval that starts
        there), ``gap_m`` (clear distance from the front to the rear of the vehicle ahead
        [m]; NaN if it is alone in its lane) and ``class`` (if given).  ``attrs``: those of
        the input plus ``lane_changes``, ``lane_change_waits`` (steps a change waited to
        be safe), ``slowed_at_start``, ``min_clear_gap_m``, ``mean_lag_m`` and
        ``max_lag_m`` (automaton minus smoothed position, lanes and times pooled) and
        ``dt_out``.

    Notes
    -----
    The vehicles move together, step by step (a causal microsimulation driven by the
    automaton).  Each vehicle tracks the lower of its reference and the rear of the
    vehicle ahead, and its acceleration is limited so that its hardest braking stays
    behind the *hardest braking of the vehicle ahead from that vehicle's present state*:
    whatever the vehicle ahead does later, it cannot come lower than that, so the clear
    gap never becomes negative (``gap_m`` ≥ ``min_gap`` at every output time; between them
    within the d_max h²/8 margin).  A lane change of the automaton is made as soon as it
    is safe in this sense for the vehicle and its new follower, else it waits, so lanes
    may change a little later than in the automaton.  At the start, vehicles that could
    not stop behind their leader are slowed down.
    """
    _check_limits(max_acceleration, max_deceleration, dt_out, max_jerk, tracking_frequency)
    for key, val in (
        ("min_gap", min_gap),
        ("max_lead", max_lead),
        ("horizon", horizon),
        ("time_gap", time_gap),
    ):
        if not np.isfinite(val) or val < 0:
            raise ScenarioError(key, f"expected a finite number >= 0, got {val!r}")
    times, ids, pos, lane, first = _pivot(trajectories)
    L = _road_length(trajectories, road_length)
    length = _lengths(trajectories, first, vehicle_length)
    n_lanes = int(max(trajectories.attrs.get("lanes", 0), lane.max() + 1))
    grid = output_grid(times, dt_out)
    step = np.clip(np.searchsorted(times, grid - 1e-9 * dt_out, side="left"), 1, times.size - 1)
    n_v = ids.size
    ref = np.empty((grid.size, n_v))
    ref_speed = np.empty((grid.size, n_v))
    for i in range(n_v):
        ref[:, i], ref_speed[:, i] = _reference(times, pos[:, i], grid)
    own = ref + float(max_lead)
    own_min = np.minimum.accumulate(own[::-1], axis=0)[::-1].copy()
    ca_lane = np.ascontiguousarray(lane[step])
    back = length + float(min_gap)
    margin = max_deceleration * dt_out**2 / 8.0 + 1e-12 * max(1.0, float(np.abs(own).max()))
    x, v, a, sm_lane, to_bound, stats = _ring(
        np.ascontiguousarray(ref),
        np.ascontiguousarray(ref_speed),
        np.ascontiguousarray(own.T),
        np.ascontiguousarray(own_min.T),
        ca_lane,
        back,
        n_lanes,
        L,
        float(dt_out),
        float(max_acceleration),
        float(max_deceleration),
        float(max_jerk),
        float(tracking_frequency),
        PCHIP_TOLERANCE,
        float(margin),
        TARGET_CLEARANCE,
        float(time_gap),
        math.ceil(horizon / dt_out),
    )
    gap = to_bound + min_gap
    if np.nanmin(gap, initial=np.inf) < min_gap - 1e-6:
        raise RuntimeError(f"smooth_lane: clear gap {np.nanmin(gap):.3g} m < min_gap")  # never expected
    n_g = grid.size
    out = pd.DataFrame(
        {
            "time_s": np.tile(grid, n_v),
            "vehicle_id": np.repeat(ids, n_g),
        }
    )
    if "direction" in first:
        out["direction"] = np.repeat(first["direction"].to_numpy(), n_g)
    out["lane"] = sm_lane.T.ravel()
    out["automaton_lane"] = ca_lane.T.ravel()
    out["position_m"] = x.T.ravel()
    out["speed_mps"] = v.T.ravel()
    out["acceleration_mps2"] = a.T.ravel()
    out["gap_m"] = gap.T.ravel()
    if "class" in first:
        out["class"] = np.repeat(first["class"].to_numpy(), n_g)
        if isinstance(first["class"].dtype, pd.CategoricalDtype):
            out["class"] = pd.Categorical(out["class"], categories=first["class"].cat.categories)
    lag = ref - x
    out.attrs.update(trajectories.attrs)
    out.attrs.update(
        lane_changes=int(stats[0]),
        lane_change_waits=int(stats[1]),
        slowed_at_start=int(stats[2]),
        min_clear_gap_m=float(np.nanmin(gap, initial=np.inf)),
        mean_lag_m=float(lag.mean()),
        max_lag_m=float(lag.max()),
        dt_out=float(dt_out),
        road_length=L,
    )
    return out
