"""Vehicle models: assembled matrices against hand-derived closed forms."""

import numpy as np
import pytest

from bridgevbi import ScenarioError
from bridgevbi.vehicles.builders import (
    moving_force,
    quarter_car,
    rigid_truck,
    sprung_mass,
    tractor_semitrailer,
)
from bridgevbi.vehicles.model import GRAVITY, characteristic_frequencies


def test_quarter_car_frequencies_closed_form():
    """Two-DOF quarter car: ω² are the roots of
    ms mu ω⁴ − [ms (ks + kt) + mu ks] ω² + ks kt = 0 (Cebon 1999, eq. 3.3)."""
    ms, mu, ks, kt = 4000.0, 500.0, 4e5, 2e6
    car = quarter_car(dict(sprung_mass=ms, unsprung_mass=mu, suspension_stiffness=ks, tyre_stiffness=kt))
    roots = np.roots([ms * mu, -(ms * (ks + kt) + mu * ks), ks * kt])
    expected = np.sort(np.sqrt(roots)) / (2 * np.pi)
    np.testing.assert_allclose(car.natural_frequencies()[0], expected, rtol=1e-12)
    f = characteristic_frequencies(car)
    assert f["bounce"] == pytest.approx([expected[0]]) and f["axle_hop"] == pytest.approx([expected[1]])
    assert car.static_contact_force[0] == pytest.approx((ms + mu) * GRAVITY)


def test_sprung_mass_frequency_and_weight():
    m = sprung_mass({"mass": 5750.0, "stiffness": 1595e3})
    assert m.natural_frequencies()[0][0] == pytest.approx(np.sqrt(1595e3 / 5750) / (2 * np.pi))
    assert m.dof_labels == ("mass_bounce",)
    assert m.static_contact_force[0] == pytest.approx(5750 * GRAVITY)


def test_rigid_truck_statics_and_uncoupled_bounce_pitch():
    """Two axles symmetric about the centre of mass with rigid tyres (k_t → ∞ limit via
    massless-like heavy tyres): bounce √(2k/m), pitch √(2k a²/I).  With finite tyres the
    series stiffness k ks kt/(ks+kt) is used; axle masses small.  Loads: statics."""
    ks, kt, m, inertia, a = 3e5, 3e9, 10000.0, 4e4, 2.0
    truck = rigid_truck(
        dict(
            body_mass=m,
            pitch_inertia=inertia,
            axle_offsets=[a, -a],
            axle_masses=[1e-3, 1e-3],
            suspension_stiffness=ks,
            tyre_stiffness=kt,
        )
    )
    f = characteristic_frequencies(truck)
    k = ks * kt / (ks + kt)
    # the 1 g axle masses perturb the two-DOF result by ~2e-6 (measured): tolerance 1e-5
    assert f["bounce"][0] == pytest.approx(np.sqrt(2 * k / m) / (2 * np.pi), rel=1e-5)
    assert f["pitch"][0] == pytest.approx(np.sqrt(2 * k * a**2 / inertia) / (2 * np.pi), rel=1e-5)
    np.testing.assert_allclose(truck.static_contact_force, (m / 2 + 1e-3) * GRAVITY, rtol=1e-9)


def test_rigid_truck_from_axle_loads_reproduces_them():
    loads = [50e3, 100e3, 100e3]
    truck = rigid_truck(
        dict(
            axle_spacings=[4.0, 1.3],
            axle_loads=loads,
            axle_masses=[500, 800, 800],
            suspension_stiffness=[3e5, 1e6, 1e6],
            tyre_stiffness=[1.75e6, 3.5e6, 3.5e6],
            pitch_radius_of_gyration=2.0,
        )
    )
    np.testing.assert_allclose(truck.static_contact_force, loads)
    np.testing.assert_allclose(truck.contact_offset, [0.0, -4.0, -5.3])
    # statics: total mass times g equals the sum of the loads
    assert np.trace(truck.mass[:1, :1]) + 0 > 0
    total = truck.mass[0, 0] + sum(truck.mass[i, i] for i in range(2, 5))
    assert total * GRAVITY == pytest.approx(sum(loads))


def test_tractor_semitrailer_constraint_and_statics():
    """n axles give n + 3 DOFs; the kinetic energy of a pure trailer pitch about the kingpin
    equals ½ (I_s + m_s d²) θ² (parallel-axis theorem, d = kingpin to trailer CoM)."""
    p = dict(
        axle_spacings=[3.3, 1.3, 6.8, 1.31, 1.31],
        axle_loads=np.array([5.5e4, 9.0e4, 9.0e4, 6.3e4, 6.3e4, 6.3e4]),
        tractor_axles=3,
        kingpin_position=3.95,
        tractor_body_mass=5500.0,
        tractor_pitch_inertia=2.0e4,
        trailer_pitch_inertia=2.5e5,
        axle_masses=[600, 900, 900, 700, 700, 700],
        suspension_stiffness=1e6,
        tyre_stiffness=3.5e6,
    )
    v = tractor_semitrailer(p)
    assert v.n_dof == 9
    assert v.dof_labels[:3] == ("tractor_bounce", "tractor_pitch", "trailer_pitch")
    np.testing.assert_allclose(v.static_contact_force, p["axle_loads"])
    sprung = p["axle_loads"] - GRAVITY * np.array(p["axle_masses"])
    kingpin = sprung[:3].sum() - 5500 * GRAVITY
    ms = (sprung[3:].sum() + kingpin) / GRAVITY
    x = -np.concatenate([[0], np.cumsum(p["axle_spacings"])])
    xs = ((sprung[3:] * x[3:]).sum() + kingpin * -3.95) / (ms * GRAVITY)
    d = -3.95 - xs
    theta = np.zeros(9)
    theta[2] = 1.0
    assert 0.5 * theta @ v.mass @ theta == pytest.approx(0.5 * (2.5e5 + ms * d**2), rel=1e-12)


def test_moving_force_axle_group():
    f = moving_force({"axle_loads": [60e3, 90e3], "axle_spacings": [3.5]})
    assert f.n_dof == 0 and f.length == pytest.approx(3.5)


@pytest.mark.parametrize(
    "builder, params, key",
    [
        (sprung_mass, {"mass": -1, "stiffness": 1e5}, "parameters.mass"),
        (sprung_mass, {"mass": 1000, "stiffness": 1e5, "colour": "red"}, "parameters.colour"),
        (
            quarter_car,
            {"sprung_mass": 1000, "unsprung_mass": 100, "suspension_stiffness": 1e5},
            "parameters.tyre_stiffness",
        ),
        (
            rigid_truck,
            {
                "axle_spacings": [3.0],
                "axle_loads": [1e4, 1e4, 1e4],
                "axle_masses": 100,
                "suspension_stiffness": 1e5,
                "tyre_stiffness": 1e6,
                "pitch_inertia": 1e4,
            },
            "parameters.axle_loads",
        ),
        (
            rigid_truck,
            {
                "axle_spacings": [3.0],
                "axle_loads": [1e4, 1e4],
                "axle_masses": 2000,
                "suspension_stiffness": 1e5,
                "tyre_stiffness": 1e6,
                "pitch_inertia": 1e4,
            },
            "parameters.axle_masses",
        ),
    ],
)
def test_parameter_errors_name_the_key(builder, params, key):
    with pytest.raises(ScenarioError) as err:
        builder(params)
    assert err.value.key == key
