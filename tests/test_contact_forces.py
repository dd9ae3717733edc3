"""Contact forces stored over each vehicle's window of steps (solve.problem.ContactForces):
the (n_t, C) form they give back is the dense history the kernels used to write (NaN exactly
where the contact's vehicle is inactive), and the study's airborne time from the windows
equals the one from the dense form."""

import numpy as np

import bridgevbi.simulation
from bridgevbi.simulation import airborne_time, prepare
from bridgevbi.solve.problem import ContactForces

BEAM = {
    "spans": [20.0, 25.0],
    "flexural_rigidity": 5e9,
    "mass_per_length": 1e4,
    "modes": 6,
    "damping_ratio": 0.02,
}

#: Three vehicles that take part at different steps (one far behind, entering after the
#: first has left; one oncoming), on a rough road where wheels leave it.
TRAFFIC = {
    "bridge": BEAM,
    "vehicles": [
        {"model": "M5", "speed": 20.0, "position": -10.0},
        {"model": "M2", "speed": 16.0, "position": -75.0},
        {"model": "M3", "speed": 15.0, "position": 55.0, "direction": -1, "lane": 1},
    ],
    "road": {"approach_length": 10.0, "roughness": "E"},
    "solver": {"time_step": 0.01},
}


def test_layout_of_hand_made_windows():
    # vehicle 0: steps 2-5 (2 contacts); vehicle 1: never (1 contact); vehicle 2: 0-9 with
    # step 4 inactive (3 contacts)
    active = np.zeros((10, 3), dtype=bool)
    active[2:6, 0] = True
    active[:, 2] = True
    active[4, 2] = False
    start, first, count = ContactForces.layout(active, np.array([0, 2, 3, 6]))
    assert count.tolist() == [4, 4, 0, 10, 10, 10]
    assert first.tolist() == [2, 2, 0, 0, 0, 0]
    assert start.tolist() == [0, 4, 8, 8, 18, 28]
    values = np.arange(38.0)
    values[[1, 20]] = 0.0  # two steps in the air
    values[8 + 4] = np.nan  # vehicle 2's inactive step
    forces = ContactForces(values, start, first, count, 10)
    dense = forces.dense()
    assert dense.shape == (10, 6)
    np.testing.assert_array_equal(dense[2:6, 0], values[0:4])
    assert np.isnan(dense[:, 2]).all() and np.isnan(dense[[0, 1, 6, 7, 8, 9], 0]).all()
    assert np.isnan(dense[4, 3]) and dense[5, 3] == values[13]
    np.testing.assert_array_equal(forces.airborne_steps() * 0.01, airborne_time(dense, 0.01))


def test_dense_form_is_nan_exactly_where_the_vehicle_is_inactive():
    event = prepare(TRAFFIC, rng=np.random.default_rng(5))
    result = bridgevbi.simulation.solve(event, store_vehicle=False)
    p = event.problem
    per_contact = np.repeat(p.active, np.diff(p.con_ptr), axis=1)
    dense = result.contact_force
    np.testing.assert_array_equal(np.isfinite(dense), per_contact)
    # the windows hold the active steps and no more than the first-to-last span of each
    assert result.contact_forces.values.size == int(np.sum(result.contact_forces.count))
    assert result.contact_forces.values.size < 0.75 * dense.size
    # wheels left this road, and the windows count their steps in the air as the dense form
    steps = result.contact_forces.airborne_steps()
    assert steps.max() > 0
    np.testing.assert_array_equal(steps * p.time_step, airborne_time(dense, p.time_step))
    # the same windows, finite at the same steps, and no other
    forces = result.contact_forces
    assert forces.pattern().matches(forces)
    holed = ContactForces(forces.values.copy(), forces.start, forces.first, forces.count, forces.n_steps)
    holed.values[forces.start[0]] = np.nan
    assert not forces.pattern().matches(holed)
