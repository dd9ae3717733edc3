"""Verification of the coupled engine against independent references (tests/references.py).

Each test names its reference and justifies its tolerance.
"""

import numpy as np
import pytest
from references import (
    continuous_beam_frequencies,
    fryba_moving_force_displacement,
    fryba_speed_parameter,
    influence_line_pycba,
    sprung_mass_on_beam,
)

import bridgevbi
from bridgevbi.bridge.beam import beam_modal_model

# Yang & Yau (1997) sprung-mass case
L_YY = 25.0
EI_YY = 2.87e9 * 2.9
M_YY = 2303.0
MV_YY = 5750.0
K_YY = 1595e3
V_YY = 100 / 3.6


def beam_scenario(vehicles, spans=(L_YY,), ei=EI_YY, m=M_YY, modes=10, **solver):
    return {
        "bridge": {"spans": list(spans), "flexural_rigidity": ei, "mass_per_length": m, "modes": modes},
        "vehicles": vehicles,
        "road": {"approach_length": 0.0},
        "solver": solver,
        "output": {"stations": [0.5 * sum(spans)]} if len(spans) == 1 else {},
    }


# ---------------------------------------------------------------------------------------
# Frequencies
# ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("spans", [[30.0], [40.0, 40.0], [40.0, 40.0, 40.0], [36.0, 58.42, 69.95]])
def test_beam_frequencies_against_exact(spans):
    """FE frequencies vs the exact dynamic-stiffness solution (Wittrick–Williams).

    Cubic elements converge as h⁴ in frequency; with ≥ 24 elements per span the first
    8 modes are within 1e-5 relative (measured ≤ 3e-6), so 2e-5 is the tolerance."""
    ei, m = 2.5e10, 1.2e4
    model = beam_modal_model(spans, ei, m, n_modes=8)
    exact = continuous_beam_frequencies(spans, ei, m, 8)
    np.testing.assert_allclose(model.frequency, exact, rtol=2e-5)


def test_two_equal_spans_ratio():
    """Two equal spans: f1 equals the single-span f1, f2 ≈ 1.562 f1 (Blevins)."""
    model = beam_modal_model([40.0, 40.0], 1e10, 1e4, n_modes=2)
    f1 = np.pi / (2 * 40.0**2) * np.sqrt(1e10 / 1e4)
    assert model.frequency[0] == pytest.approx(f1, rel=1e-6)
    assert model.frequency[1] / f1 == pytest.approx(1.5622, abs=5e-4)


def test_mode_shapes_mass_normalised():
    """φᵀ M φ = 1 checked by quadrature of m φ² over the deck (independent of the FE mass
    matrix): trapezoidal rule on the Hermite-interpolated shapes, 1e-4 accuracy."""
    model = beam_modal_model([20.0, 30.0], 1e10, [1e4, 1.5e4], n_modes=5)
    x = np.linspace(0, 50, 20001)
    phi = model.shape_at(0, x)
    m = np.where(x <= 20.0, 1e4, 1.5e4)
    np.testing.assert_allclose(np.trapezoid(m[:, None] * phi**2, x, axis=0), 1.0, rtol=1e-4)


# ---------------------------------------------------------------------------------------
# Moving force (Frýba)
# ---------------------------------------------------------------------------------------


# speed parameters alpha >= 0.25 need speeds no road vehicle has (the plausibility warning)
@pytest.mark.filterwarnings("ignore:.*speeds are in m/s:bridgevbi.errors.InputWarning")
@pytest.mark.parametrize("alpha", [0.05, 0.1, 0.25, 0.5, 0.75, 1.0])
def test_moving_force_against_fryba(alpha):
    """Max midspan displacement of a moving constant force vs Frýba's closed-form modal
    series (200 terms), over the crossing and one period of free vibration after it.
    Requirement 0.5 %; Newmark with 4000 steps per crossing and 20 modes (mode-acceleration
    recovery) is measured at < 0.05 %."""
    f1 = np.pi / (2 * L_YY**2) * np.sqrt(EI_YY / M_YY)
    v = alpha * 2 * f1 * L_YY
    assert fryba_speed_parameter(L_YY, EI_YY, M_YY, v) == pytest.approx(alpha)
    t_cross = L_YY / v
    dt = min(t_cross / 4000, 1 / f1 / 200)
    sc = beam_scenario(
        [{"model": "moving_force", "parameters": {"load": 100e3}, "speed": v, "position": 0.0}],
        modes=20,
        time_step=dt,
        free_vibration=1 / f1,
    )
    ds = bridgevbi.simulate(sc)
    t = ds.time.values
    ref = fryba_moving_force_displacement(L_YY / 2, t, L_YY, EI_YY, M_YY, v, 100e3)
    ours = ds.displacement.isel(station=0).values
    assert ours.min() == pytest.approx(ref.min(), rel=5e-3)
    # the whole history, not only the peak: 1 % of the peak
    assert np.max(np.abs(ours - ref)) < 1e-2 * np.abs(ref).max()


# ---------------------------------------------------------------------------------------
# Sprung mass (Yang & Yau)
# ---------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def yang_yau_reference():
    return sprung_mass_on_beam(L_YY, EI_YY, M_YY, MV_YY, K_YY, 0.0, V_YY, n_modes=20)


def test_sprung_mass_against_independent_solution(yang_yau_reference):
    """Yang–Yau sprung mass vs a DOP853 (rtol 1e-10) solution of the same equations with
    20 analytic modes.  With Δt = 0.2 ms the Newmark period error is ~(ωΔt)²/12 ≈ 4e-5
    for the beam's first mode, so 0.5 % of the peak bounds the history difference; the
    measured difference is < 0.05 %."""
    ref = yang_yau_reference
    sc = beam_scenario(
        [
            {
                "model": "sprung_mass",
                "parameters": {"mass": MV_YY, "stiffness": K_YY},
                "speed": V_YY,
                "position": 0.0,
            }
        ],
        modes=20,
        time_step=2e-4,
    )
    ds = bridgevbi.simulate(sc)
    t = ds.time.values
    ours = ds.displacement.isel(station=0).values
    ref_mid = np.interp(t, ref["time"], ref["midspan_displacement"])
    peak = np.abs(ref["midspan_displacement"]).max()
    assert np.max(np.abs(ours - ref_mid)) < 5e-3 * peak
    assert ours.min() == pytest.approx(ref["midspan_displacement"].min(), rel=2e-3)
    mass = ds.vehicle_displacement.isel(vehicle=0, dof=0).values
    ref_mass = np.interp(t, ref["time"], ref["mass_displacement"])
    ok = np.isfinite(mass)
    assert np.max(np.abs(mass[ok] - ref_mass[ok])) < 5e-3 * np.abs(ref["mass_displacement"]).max()
    force = ds.contact_force.isel(vehicle=0, axle=0).values
    ref_force = np.interp(t, ref["time"], ref["contact_force"])
    ok = np.isfinite(force)
    # the force oscillates ±1.5 % about the weight; compare its variation to 2 % of it
    variation = np.ptp(ref["contact_force"])
    assert np.max(np.abs(force[ok] - ref_force[ok])) < 2e-2 * variation


def test_iterative_agrees_with_coupled():
    """Iterative (tolerance 1e-10 m) and coupled solutions agree to 1e-6 of the peak: at
    convergence both satisfy the same discrete equations."""
    veh = [
        {
            "model": "quarter_car",
            "parameters": {
                "sprung_mass": 4000.0,
                "unsprung_mass": 500.0,
                "suspension_stiffness": 4e5,
                "suspension_damping": 1e4,
                "tyre_stiffness": 2e6,
                "tyre_damping": 1e3,
            },
            "speed": 20.0,
            "position": 0.0,
        }
    ]
    base = beam_scenario(veh, modes=8, time_step=1e-3)
    base["road"]["roughness"] = {"class": "B", "seed": 3}
    base["road"]["approach_length"] = 20.0
    base["vehicles"][0]["position"] = -20.0
    coupled = bridgevbi.simulate(base)
    base["solver"].update(method="iterative", tolerance=1e-10)
    it = bridgevbi.simulate(base)
    d_c = coupled.displacement.values
    d_i = it.displacement.values
    assert np.max(np.abs(d_c - d_i)) < 1e-6 * np.abs(d_c).max()
    assert int(it.iterations.max()) > 1
    fc = coupled.contact_force.values
    fi = it.contact_force.values
    ok = np.isfinite(fc)
    assert np.max(np.abs(fc[ok] - fi[ok])) < 1e-5 * np.nanmax(np.abs(fc))


# ---------------------------------------------------------------------------------------
# Statics and crawl speed
# ---------------------------------------------------------------------------------------


# its stations include a support, where there is no displacement DAF (a warning)
@pytest.mark.filterwarnings("ignore:output.stations. no displacement DAF:bridgevbi.errors.InputWarning")
def test_static_response_against_pycba():
    """Static displacement and moment of a 3-axle load group on a 3-span continuous beam vs
    influence lines from pycba (an independent continuous-beam program).  The package
    interpolates influence lines linearly between 0.5 m nodes: relative error ≲ h²/L² ≈
    2e-4, tolerance 1e-3 of the peak."""
    spans = [30.0, 40.0, 30.0]
    loads = [60e3, 120e3, 120e3]
    spacing = [4.0, 1.3]
    sc = beam_scenario(
        [
            {
                "model": "moving_force",
                "parameters": {"axle_loads": loads, "axle_spacings": spacing},
                "speed": 10.0,
                "position": 0.0,
            }
        ],
        spans=spans,
        ei=3e10,
        m=1.5e4,
        modes=12,
        time_step=0.02,
    )
    sc["output"] = {"stations": [15.0, 30.0, 50.0]}
    ds = bridgevbi.simulate(sc)
    t = ds.time.values
    offsets = np.concatenate([[0.0], -np.cumsum(spacing)])
    for resp, var in (("displacement", "static_displacement"), ("bending_moment", "static_bending_moment")):
        scale = float(np.abs(ds[var]).max())  # the station at the support has zero deflection
        for k, st in enumerate([15.0, 30.0, 50.0]):
            ref = np.zeros_like(t)
            for P, off in zip(loads, offsets):
                pos = 10.0 * t + off
                on = (pos >= 0) & (pos <= 100.0)
                il = influence_line_pycba(spans, 3e10, st, np.clip(pos, 0, 100), resp)
                ref += np.where(on, P * il, 0.0)
            ours = ds[var].isel(station=k).values
            assert np.max(np.abs(ours - ref)) < 1e-3 * scale, (st, resp)


def test_crawl_speed_tends_to_static():
    """At 0.5 m/s (speed parameter 0.001) a quarter car gives a dynamic response within
    0.5 % of the static one: the quasi-static dynamic increment is O(α) plus a small
    start-up transient."""
    veh = [
        {
            "model": "quarter_car",
            "parameters": {
                "sprung_mass": 8000.0,
                "unsprung_mass": 800.0,
                "suspension_stiffness": 8e5,
                "suspension_damping": 2e4,
                "tyre_stiffness": 3.5e6,
                "tyre_damping": 2e3,
            },
            "speed": 0.5,
            "position": 0.0,
        }
    ]
    sc = beam_scenario(veh, modes=6, time_step=0.01)
    sc["bridge"]["damping_ratio"] = 0.02
    ds = bridgevbi.simulate(sc)
    assert float(ds.daf_displacement[0]) == pytest.approx(1.0, abs=5e-3)
    assert float(ds.daf_bending_moment[0]) == pytest.approx(1.0, abs=5e-3)
    err = np.abs(ds.displacement - ds.static_displacement).max()
    assert float(err) < 5e-3 * float(np.abs(ds.static_displacement).max())


# ---------------------------------------------------------------------------------------
# Integration accuracy and invariants
# ---------------------------------------------------------------------------------------


def test_time_step_convergence_second_order():
    """Errors against a Δt/16 solution fall by ~4 per halving (average acceleration is
    second-order); the observed order must lie in [1.8, 2.3].  Two modes (4.8 and 19 Hz)
    keep ωΔt ≤ 0.25, inside the asymptotic range (with 4 modes, 76 Hz, the order is only
    reached below Δt = 1 ms)."""
    veh = [
        {
            "model": "sprung_mass",
            "parameters": {"mass": MV_YY, "stiffness": K_YY},
            "speed": V_YY,
            "position": 0.0,
        }
    ]
    dts = [2e-3, 1e-3, 5e-4]
    fine = bridgevbi.simulate(beam_scenario(veh, modes=2, time_step=dts[-1] / 16))
    errs = []
    for dt in dts:
        ds = bridgevbi.simulate(beam_scenario(veh, modes=2, time_step=dt))
        # compare at the common times t = 0, 4 ms, 8 ms, ...
        tc = np.arange(0.0, 0.88, 4e-3)
        a = ds.displacement.isel(station=0).interp(time=tc).values
        b = fine.displacement.isel(station=0).interp(time=tc).values
        errs.append(np.max(np.abs(a - b)))
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all((orders > 1.8) & (orders < 2.3)), orders


def test_energy_conserved_in_undamped_free_vibration():
    """A quarter car drives onto the deck along a trajectory and stops at midspan; from then
    on the undamped system is time-invariant, and the average-acceleration rule conserves
    its energy exactly (it is the implicit midpoint rule for linear systems).
    E = ½q̇ᵀq̇ + ½qᵀΩ²q + ½żᵀMż + ½zᵀKz − Σ k_t (Az)_c w_c + ½ Σ k_t w_c² + Σ W_c w_c.
    Drift below 1e-9 relative (round-off)."""
    t_traj = np.linspace(0.0, 3.0, 61)
    # smooth stop: x = 12.5 (1 − cos(π t / 3)) / 2 ... then hold
    x_traj = 12.5 * 0.5 * (1 - np.cos(np.pi * t_traj / 3.0))
    t_traj = np.concatenate([t_traj, [4.0, 10.0]])
    x_traj = np.concatenate([x_traj, [12.5, 12.5]])
    veh = [
        {
            "model": "quarter_car",
            "parameters": {
                "sprung_mass": 6000.0,
                "unsprung_mass": 600.0,
                "suspension_stiffness": 6e5,
                "tyre_stiffness": 2.5e6,
            },
            "trajectory": {"time": t_traj.tolist(), "position": x_traj.tolist()},
        }
    ]
    sc = beam_scenario(veh, modes=6, time_step=2e-3, duration=6.0)
    sc["bridge"]["damping_ratio"] = 0.0
    from bridgevbi.simulation import prepare
    from bridgevbi.solve.solvers import solve_coupled
    from bridgevbi.vehicles.builders import quarter_car

    event = prepare(sc)
    res = solve_coupled(event.problem, event.models)
    bridge = event.bridge
    car = quarter_car(veh[0]["parameters"])
    t = event.time
    after = t >= 4.0
    phi = bridge.shape_at(0, np.array([12.5]))[0]
    w = res.q @ phi
    z = res.z
    zd = res.z_velocity
    kt = car.contact_stiffness[0]
    W = car.static_contact_force[0]
    A = car.contact_attachment[0]
    omega2 = bridge.circular_frequency**2
    energy = (
        0.5 * np.sum(res.q_velocity**2, axis=1)
        + 0.5 * np.sum(omega2 * res.q**2, axis=1)
        + 0.5 * np.einsum("ti,ij,tj->t", zd, car.mass, zd)
        + 0.5 * np.einsum("ti,ij,tj->t", z, car.stiffness, z)
        - kt * (z @ A) * w
        + 0.5 * kt * w**2
        + W * w
    )
    e = energy[after]
    scale = 0.5 * np.sum(omega2 * res.q[after][0] ** 2) + abs(W * w[after][0])
    assert np.ptp(e) < 1e-9 * scale
    assert np.ptp(w[after]) > 1e-3 * np.abs(w[after]).max()  # it does vibrate


@pytest.mark.filterwarnings("ignore:vehicles. never on the deck:bridgevbi.errors.InputWarning")
def test_vehicle_starts_in_static_equilibrium():
    """On a smooth road a vehicle parked at its start shows no drop transient: contact
    forces equal the static axle loads and the DOFs stay zero to round-off. (A moving force
    crosses the deck meanwhile: an event in which nothing loads the deck is refused.)"""
    sc = {
        "bridge": {"spans": [30.0], "flexural_rigidity": 2e10, "mass_per_length": 1e4, "modes": 4},
        "vehicles": [
            {"model": "M2", "speed": 0.0, "position": -30.0},
            {"model": "moving_force", "parameters": {"load": 1e5}, "speed": 30.0, "position": -1.0},
        ],
        "road": {"approach_length": 40.0},
        "solver": {"duration": 2.0, "time_step": 0.005},
    }
    ds = bridgevbi.simulate(sc)
    f = ds.contact_force.isel(vehicle=0).values
    w = ds.static_axle_load.isel(vehicle=0).values
    np.testing.assert_allclose(f, np.broadcast_to(w, f.shape), rtol=1e-10)
    assert np.nanmax(np.abs(ds.vehicle_displacement.values)) < 1e-12
