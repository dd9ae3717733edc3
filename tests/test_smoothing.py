"""Tests of the trajectory smoothing and the engine vehicles (bridgevbi.traffic.smoothing).

What is checked, and to what tolerance:

* the smoothed samples themselves (a C¹ piecewise quadratic with one acceleration per
  interval): position non-decreasing, acceleration within the limits to 1e-9 m/s²
  (rounding), change of acceleration within max_jerk × dt_out, never ahead of the automaton
  (max_lead = 0) nor of a given upper bound, to 1e-9 m;
* what the engine sees, the PCHIP interpolant of the samples, evaluated 20 times per
  interval: second derivative within the limits plus 6 % (the speed-dependent limits are
  designed for 5 %: the harmonic-mean slope error 1.5 a² h / v and the overshoot Δa/2 at a
  change of acceleration; 6 % leaves room for the approximation of those estimates),
  first derivative ≥ 0, and within 1 cm of the piecewise quadratic;
* no overlap: the clear gap to the vehicle ahead in the lane, recomputed here from the
  output positions and lanes, is never below min_gap at the samples, and not below
  min_gap − 1 cm between them (PCHIP of both vehicles);
* the engine vehicles: deck coordinates x = x_s − a + s (+1) and x = x_e + a − s (−1),
  engine times t − t0, lanes from the layout, and valid scenario input.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import PchipInterpolator

from bridgevbi.config.loading import load_scenario
from bridgevbi.errors import ScenarioError
from bridgevbi.traffic.automaton import simulate_automaton
from bridgevbi.traffic.smoothing import output_grid, smooth_lane, smooth_trajectory
from bridgevbi.traffic.vehicles import trajectories_to_vehicles
from bridgevbi.vehicles.kinematics import kinematics_from_spec

A_MAX, D_MAX, JERK, DT = 3.0, 6.0, 3.0, 0.1
PCHIP_TOL = 0.06


@pytest.fixture(scope="module")
def busy():
    """Busy two-lane, two-direction automaton traffic (Zhou & Chen mix), 240 s."""
    return simulate_automaton({"road_length": 1000, "density": 31, "steps": 240, "seed": 6})


def _pchip_check(t, x, a_max=A_MAX, d_max=D_MAX):
    spline = PchipInterpolator(t, x)
    tf = np.linspace(t[0], t[-1], 20 * (t.size - 1) + 1)
    acc = spline.derivative(2)(tf)
    assert acc.max() <= (1 + PCHIP_TOL) * a_max
    assert acc.min() >= -(1 + PCHIP_TOL) * d_max
    assert spline.derivative(1)(tf).min() >= -1e-9
    return spline


def _check_samples(t, x, v, a, ref=None):
    assert np.all(np.diff(x) >= -1e-12)
    assert np.all(v >= 0)
    assert a.max() <= A_MAX + 1e-9 and a.min() >= -D_MAX - 1e-9
    assert np.abs(np.diff(a[:-1])).max() <= JERK * DT + 1e-9
    # x, v are the exact samples of the piecewise quadratic with accelerations a
    h = np.diff(t)
    np.testing.assert_allclose(x[1:], x[:-1] + v[:-1] * h + 0.5 * a[:-1] * h**2, atol=1e-9)
    np.testing.assert_allclose(v[1:], np.maximum(v[:-1] + a[:-1] * h, 0), atol=1e-9)
    if ref is not None:
        assert np.all(x <= ref + 1e-9)


def test_one_automaton_vehicle(busy):
    df = busy.trajectories
    g = df[df.vehicle_id == 5]
    t, x, v, a = smooth_trajectory(g.time_s, g.position_m, return_speed=True)
    np.testing.assert_allclose(t, output_grid(g.time_s.to_numpy(), DT))
    ref = np.interp(t, g.time_s, g.position_m)
    _check_samples(t, x, v, a, ref)
    spline = _pchip_check(t, x)
    # PCHIP follows the piecewise quadratic between the samples
    mid = t[:-1] + 0.5 * DT
    quad = x[:-1] + v[:-1] * 0.5 * DT + 0.5 * a[:-1] * (0.5 * DT) ** 2
    assert np.abs(spline(mid) - quad).max() < 0.01
    # it follows the automaton: same distance in the end within the lag, lag bounded
    assert 0 <= (ref - x).max() < 200


def test_sudden_automaton_stop_is_anticipated():
    # 30 m/s, then stopped dead at S = 300 m after one step (a 30 m/s² stop in the automaton)
    t = np.arange(0.0, 31.0)
    s = np.minimum(30.0 * t, 300.0)
    tt, x, v, a = smooth_trajectory(t, s, return_speed=True)
    _check_samples(tt, x, v, a, np.interp(tt, t, s))
    assert x.max() <= 300.0 + 1e-9
    assert v[-1] == 0.0 and x[-1] > 300.0 - 1.0  # comes to rest just behind S
    assert (a < -D_MAX + 0.2).any()  # braking at the limit, early
    _pchip_check(tt, x)


def test_standing_and_upper_bound():
    t = np.arange(0.0, 20.0)
    tt, x = smooth_trajectory(t, np.full(t.size, 12.0))
    np.testing.assert_allclose(x, 12.0 - 6.0 * DT**2 / 8, atol=1e-6)  # less the margin
    # an upper bound (a leader's rear that stops at 150 m) is respected
    s = 20.0 * t
    grid = output_grid(t, DT)
    upper = np.minimum(30.0 + 10.0 * grid, 150.0)
    tt, x, v, a = smooth_trajectory(t, s, upper=upper, return_speed=True)
    _check_samples(tt, x, v, a, upper)
    _pchip_check(tt, x)


@pytest.mark.parametrize(
    "kwargs, key",
    [
        ({"time": [0, 1, 1], "position": [0, 1, 2]}, "trajectory.time"),
        ({"time": [0, 1, 2], "position": [0, 2, 1]}, "trajectory.position"),
        ({"time": [0, 1], "position": [0, 1, 2]}, "trajectory"),
        ({"time": [0, 1, 2], "position": [0, np.nan, 2]}, "trajectory"),
        ({"max_acceleration": -1.0}, "max_acceleration"),
        ({"max_deceleration": 0.0}, "max_deceleration"),
        ({"dt_out": 2.0}, "dt_out"),
        ({"max_lead": -1.0}, "max_lead"),
        ({"upper": [1.0, 2.0]}, "upper"),
    ],
)
def test_bad_input_names_the_key(kwargs, key):
    args = {"time": [0.0, 1.0, 2.0], "position": [0.0, 7.5, 15.0], **kwargs}
    with pytest.raises(ScenarioError) as err:
        smooth_trajectory(args.pop("time"), args.pop("position"), **args)
    assert err.value.key == key


def _recomputed_gaps(sm, length, L):
    """Clear gap of every vehicle to the next one ahead in its lane, from the output."""
    t = np.unique(sm.time_s)
    ids = np.unique(sm.vehicle_id)
    x = sm.position_m.to_numpy().reshape(ids.size, t.size)
    ln = sm.lane.to_numpy().reshape(ids.size, t.size)
    gaps = np.full(x.shape, np.inf)
    for k in range(t.size):
        for lane in np.unique(ln[:, k]):
            who = np.nonzero(ln[:, k] == lane)[0]
            if who.size < 2:
                continue
            w = np.mod(x[who, k], L)
            order = who[np.argsort(w)]
            ahead = np.roll(order, -1)
            d = np.mod(x[ahead, k] - x[order, k], L)
            gaps[order, k] = d - length[ahead]
    return t, ids, x, ln, gaps


@pytest.mark.parametrize("direction, min_gap", [(1, 0.0), (-1, 2.0)])
def test_lane_smoothing_never_overlaps(busy, direction, min_gap):
    df = busy.trajectories
    part = df[(df.direction == direction) & (df.time_s <= 150)].copy()
    part.attrs = dict(df.attrs)
    sm = smooth_lane(part, min_gap=min_gap)
    L = df.attrs["road_length"]
    cells = df.attrs["class_cells"]
    first = sm.groupby("vehicle_id").head(1)
    length = first["class"].astype(str).map(cells).to_numpy() * df.attrs["cell_length"]
    t, ids, x, ln, gaps = _recomputed_gaps(sm, length, L)
    assert gaps.min() >= min_gap - 1e-9
    assert sm.gap_m.min() >= min_gap - 1e-9
    np.testing.assert_allclose(
        sm.gap_m.to_numpy().reshape(ids.size, t.size)[np.isfinite(gaps)], gaps[np.isfinite(gaps)], atol=1e-6
    )
    # between the samples: PCHIP of each vehicle against PCHIP of the one ahead at t_k
    fine = np.linspace(t[0], t[-1], 10 * (t.size - 1) + 1)
    xs = np.array([PchipInterpolator(t, xi)(fine) for xi in x])
    k_of = np.minimum(np.searchsorted(t, fine, side="right") - 1, t.size - 1)
    worst = np.inf
    for k in np.unique(k_of)[::7]:
        cols = np.nonzero(k_of == k)[0]
        for lane in np.unique(ln[:, k]):
            who = np.nonzero(ln[:, k] == lane)[0]
            if who.size < 2:
                continue
            order = who[np.argsort(np.mod(x[who, k], L))]
            ahead = np.roll(order, -1)
            d = np.mod(xs[ahead][:, cols] - xs[order][:, cols] + L / 2, L) - L / 2
            worst = min(worst, (d - length[ahead][:, None]).min())
    assert worst >= min_gap - 0.01
    # physics of every vehicle, and what the engine sees
    for _vid, g in list(sm.groupby("vehicle_id"))[::4]:
        _check_samples(
            g.time_s.to_numpy(),
            g.position_m.to_numpy(),
            g.speed_mps.to_numpy(),
            g.acceleration_mps2.to_numpy(),
        )
        _pchip_check(g.time_s.to_numpy(), g.position_m.to_numpy())
    # it is still the automaton's traffic: mean speed within 5 %, lanes mostly the same
    assert sm.speed_mps.mean() == pytest.approx(part.speed_mps.mean(), rel=0.05)
    assert np.mean(sm.lane == sm.automaton_lane) > 0.9
    assert sm.attrs["lane_changes"] > 0
    assert 0 < sm.attrs["mean_lag_m"] < 100


def test_lane_smoothing_input_errors(busy):
    df = busy.trajectories
    with pytest.raises(ScenarioError) as err:
        smooth_lane(df)  # two directions
    assert err.value.key == "trajectories.direction"
    part = df[df.direction == 1].iloc[:-1].copy()
    part.attrs = dict(df.attrs)
    with pytest.raises(ScenarioError) as err:
        smooth_lane(part)
    assert err.value.key == "trajectories"
    part = df[df.direction == 1].copy()  # attrs lost, no lengths
    with pytest.raises(ScenarioError) as err:
        smooth_lane(part.drop(columns="class"), road_length=1000.0)
    assert err.value.key == "vehicle_length"


MODELS = {"car": "M1", "light_truck": "M2", "heavy_truck": {"model": "M5", "parameters": {}}}


def test_engine_vehicles_mapping(busy):
    df = busy.trajectories
    L = df.attrs["road_length"]
    x_s, x_e = 10.0, 130.0
    window = (100.0, 160.0)
    vehicles, passages = trajectories_to_vehicles(df, MODELS, x_s, x_e, window=window)
    assert len(vehicles) == len(passages) > 20
    a = (L - (x_e - x_s)) / 2
    assert set(passages.direction) == {1, -1}
    assert set(passages.lane[passages.direction == 1]) <= {0, 1}
    assert set(passages.lane[passages.direction == -1]) <= {2, 3}
    t_first = min(v["trajectory"]["time"][0] for v in vehicles)
    for veh, (_, row) in zip(vehicles, passages.iterrows()):
        tr = veh["trajectory"]
        t, x = np.asarray(tr["time"]), np.asarray(tr["position"])
        s = (x - (x_s - a)) if veh["direction"] == 1 else (x_e + a - x)
        assert np.all(np.diff(t) > 0) and np.all(np.diff(s) >= -1e-12)
        # each passage starts in its run-in before the road (s < 0), unless the record
        # begins later, and ends after the road (s > L), unless the record ends first
        assert s[0] < 0.0 or t[0] == t_first
        assert s[-1] > L or t[-1] == pytest.approx(window[1] - window[0])
        spec = MODELS[row["class"]]
        assert veh["model"] == (spec if isinstance(spec, str) else spec["model"])
        # the engine accepts the vehicle
        kin = kinematics_from_spec(veh, "vehicles[0]")
        xe, ve = kin.evaluate(np.array([t[0], 0.5 * (t[0] + t[-1]), t[-1]]))
        assert np.all(ve * veh["direction"] >= -1e-9)
        if np.isfinite(row.t_enter):
            xe, _ = kin.evaluate(np.array([row.t_enter]))
            assert xe[0] == pytest.approx(x_s if veh["direction"] == 1 else x_e, abs=0.05)
    # the passages are on the road during the window
    on = passages[np.isfinite(passages.t_enter)]
    assert (on.t_enter <= window[1] - window[0]).all()
    data, _ = load_scenario(
        {
            "bridge": {"spans": [x_e - x_s], "flexural_rigidity": 1e10, "mass_per_length": 1e4},
            "vehicles": vehicles[:5],
        }
    )
    assert len(data["vehicles"]) == 5


def test_engine_vehicles_raw_and_errors(busy):
    df = busy.trajectories
    # without smoothing the positions are the automaton's, lap by lap
    vehicles, passages = trajectories_to_vehicles(
        df[df.direction == -1],
        MODELS,
        0.0,
        100.0,
        window=(0.0, 30.0),
        smooth=False,
        road_length=df.attrs["road_length"],
    )
    g = df[(df.vehicle_id == passages.vehicle_id.iloc[0])].set_index("time_s").position_m
    veh, row = vehicles[0], passages.iloc[0]
    L, a = df.attrs["road_length"], (df.attrs["road_length"] - 100.0) / 2
    t = np.asarray(veh["trajectory"]["time"])
    s = 100.0 + a - np.asarray(veh["trajectory"]["position"])
    np.testing.assert_allclose(s, g.loc[t].to_numpy() - row.lap * L, atol=1e-9)
    with pytest.raises(ScenarioError) as err:
        trajectories_to_vehicles(df, {"car": "M1"}, 0.0, 100.0, window=(0, 10), smooth=False)
    assert err.value.key.startswith("classes_to_models")
    with pytest.raises(ScenarioError) as err:
        trajectories_to_vehicles(df, MODELS, 100.0, 0.0)
    assert err.value.key == "bridge_end"
    with pytest.raises(ScenarioError) as err:
        trajectories_to_vehicles(df, MODELS, 0.0, 100.0, approach_length=600.0)
    assert err.value.key == "approach_length"
    with pytest.raises(ScenarioError) as err:
        trajectories_to_vehicles(df, MODELS, 0.0, 100.0, window=(10, 5))
    assert err.value.key == "window"
