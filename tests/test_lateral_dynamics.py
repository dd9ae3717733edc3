"""Lateral DOFs of spatial vehicles and lateral tyre forces on the deck's lateral modes
(bridgevbi.vehicles.spatial eq. 2), against independent references:

- without lateral deck modes and without roll–lateral coupling the lateral DOFs change
  nothing vertical (the vertical answer to round-off, lateral forces exactly zero);
- the lateral frequencies of a truck on rigid ground against their closed forms;
- a truck whose roll drives its lateral springs, crossing a spine deck with vertical,
  torsional and lateral modes over a bump on one wheel track, against the coupled equations
  integrated by scipy's solve_ivp (DOP853);
- a wheel in the air has no lateral force either;
- bad lateral keys name the key.
"""

import numpy as np
import pytest
from references import vehicle_on_modal_deck

import bridgevbi
from bridgevbi.errors import ScenarioError
from bridgevbi.simulation import prepare
from bridgevbi.vehicles.builders import rigid_truck_3d
from bridgevbi.vehicles.model import characteristic_frequencies

#: A two-axle truck (values of the order of the database's M2).
TRUCK = {
    "axle_offsets": [2.0, -2.0],
    "body_mass": 8000.0,
    "axle_masses": [600.0, 800.0],
    "pitch_inertia": 20000.0,
    "suspension_stiffness": [4e5, 8e5],
    "suspension_damping": [1e4, 2e4],
    "tyre_stiffness": [1.6e6, 3.2e6],
    "tyre_damping": [1e3, 1e3],
    "track_width": 2.0,
    "roll_inertia": 5000.0,
}
#: Its lateral springs and dampers (per axle, both sides together, as Zhou & Chen's ratios:
#: upper lateral 0.75 × upper vertical, lower lateral 1/3 of the tyre's vertical stiffness).
LATERAL = {
    "lateral_suspension_stiffness": [3e5, 6e5],
    "lateral_suspension_damping": 2000.0,
    "lateral_tyre_stiffness": [5.3e5, 1.07e6],
    "lateral_tyre_damping": 500.0,
}
BEAM = {
    "spans": [20.0, 25.0],
    "flexural_rigidity": 5e9,
    "mass_per_length": 1e4,
    "modes": 6,
    "damping_ratio": 0.02,
}
#: A 30 m spine with vertical, torsional and lateral modes, soft laterally (first lateral
#: mode 0.87 Hz, first vertical 2.25 Hz, first torsional 4.56 Hz).
SPINE = {
    "spans": [30.0],
    "flexural_rigidity": 2e10,
    "mass_per_length": 1.2e4,
    "torsional_rigidity": 3e9,
    "polar_mass_moment": 4e4,
    "lateral_flexural_rigidity": 3e9,
    "modes": 9,
    "damping_ratio": 0.02,
}
SPEED, START = 15.0, -12.0
BUMP = {"at": 9.0, "length": 3.0, "height": 0.02}


def scenario(params, bridge=BEAM, roughness=None, contact="unilateral", dt=0.005, duration=None, features=()):
    road = {"approach_length": 14.0, "grid_spacing": 0.002}
    if roughness is not None:
        road["roughness"] = roughness
    if features:
        road["track_spacing"] = 2.0
        road["features"] = list(features)
    solver = {"time_step": dt, "contact": contact}
    if duration is not None:
        solver["duration"] = duration
    return {
        "bridge": bridge,
        "vehicles": [{"model": "rigid_truck_3d", "parameters": params, "speed": SPEED, "position": START}],
        "road": road,
        "solver": solver,
        "output": {"vehicle_response": True},
    }


def test_uncoupled_lateral_dofs_leave_the_vertical_answer():
    """h = 0 (the lateral springs at the roll axis), rough enough that wheels fly.  On a
    spine with lateral modes the lateral DOFs are solved and stay at rest: the vertical
    responses, tyre forces and airborne times are those of the truck without them to 1e-9
    of their peaks (round-off of the larger solves), every lateral force exactly zero.  On a
    beam, which has no lateral modes, they are left out (VehicleModel.without_inert_lateral)
    and the event is the one without them, bit for bit."""
    spine = {**SPINE, "spans": [20.0, 25.0]}
    for bridge, kept in ((spine, True), (BEAM, False)):
        plain = bridgevbi.simulate(
            scenario(TRUCK, bridge=bridge, roughness="E"), rng=np.random.default_rng(3)
        )
        lateral = bridgevbi.simulate(
            scenario({**TRUCK, **LATERAL}, bridge=bridge, roughness="E"), rng=np.random.default_rng(3)
        )
        assert float(plain.airborne_time.max()) > 0.1
        for name in ("displacement", "bending_moment", "contact_force"):
            a, b = plain[name].values, lateral[name].values
            if kept:
                assert np.nanmax(np.abs(a - b)) <= 1e-9 * np.nanmax(np.abs(a)), name
            else:
                np.testing.assert_array_equal(a, b)
        np.testing.assert_array_equal(plain.airborne_time.values, lateral.airborne_time.values)
        assert ("lateral_contact_force" in lateral) is kept
        if kept:
            forces = lateral.lateral_contact_force.values
            assert np.all(forces[np.isfinite(forces)] == 0.0)
        assert "lateral_contact_force" not in plain


def test_lateral_dofs_coupled_by_roll_stay_on_a_laterally_rigid_deck():
    """With h ≠ 0 roll moves the lateral DOFs even on a deck that does not move laterally
    (the beam): they are kept, and their tyre forces are not zero."""
    sc = scenario({**TRUCK, **LATERAL, "lateral_spring_height": 0.8}, roughness="C")
    sc["road"]["track_spacing"] = 2.0  # two wheel tracks: the road rolls the truck
    ds = bridgevbi.simulate(sc, rng=np.random.default_rng(3))
    assert np.nanmax(np.abs(ds.lateral_contact_force.values)) > 100.0  # [N]


def test_lateral_frequencies_of_a_truck_on_rigid_ground_closed_form():
    """Two equal axles, h = 0: the lateral DOFs are a body on four upper springs k_u to four
    wheels of mass m_w on four tyres k_l.  In phase, the wheels and the body make a 2-DOF
    chain (m_b; 4 m_w; 4 k_u, 4 k_l); the three wheel patterns that pull the body by nothing
    vibrate alone at √((k_u + k_l)/m_w).  Measured 1.3e-16 (round-off; tolerance 1e-10)."""
    params = {
        **TRUCK,
        "axle_masses": 700.0,
        "suspension_stiffness": 6e5,
        "tyre_stiffness": 2.4e6,
        **LATERAL,
        "lateral_suspension_stiffness": 4e5,
        "lateral_tyre_stiffness": 8e5,
    }
    model = rigid_truck_3d(params)
    lateral = sorted(characteristic_frequencies(model)["lateral"])
    mb, mw, ku, kl = 8000.0, 350.0, 2e5, 4e5  # per side: half of the axle's values
    K = np.array([[4 * ku, -4 * ku], [-4 * ku, 4 * ku + 4 * kl]])
    D = np.diag(np.array([mb, 4 * mw]) ** -0.5)
    chain = np.sqrt(np.linalg.eigvalsh(D @ K @ D))
    expected = sorted([*chain / (2 * np.pi), *[np.sqrt((ku + kl) / mw) / (2 * np.pi)] * 3])
    np.testing.assert_allclose(lateral, expected, rtol=1e-10)


def _hermite_rows(x_grid, shape, slope, x):
    """Mode ordinates and x-slopes of one line at x (cubic Hermite on the grid; zero off it),
    written here independently of the kernel's interpolation."""
    if x < x_grid[0] or x > x_grid[-1]:
        return np.zeros(shape.shape[1]), np.zeros(shape.shape[1])
    k = min(int(np.searchsorted(x_grid, x, side="right")) - 1, x_grid.size - 2)
    h = x_grid[k + 1] - x_grid[k]
    s = (x - x_grid[k]) / h
    H = np.array(
        [2 * s**3 - 3 * s**2 + 1, (s**3 - 2 * s**2 + s) * h, -2 * s**3 + 3 * s**2, (s**3 - s**2) * h]
    )
    dH = np.array([(6 * s**2 - 6 * s) / h, 3 * s**2 - 4 * s + 1, (-6 * s**2 + 6 * s) / h, 3 * s**2 - 2 * s])
    rows = np.stack([shape[k], slope[k], shape[k + 1], slope[k + 1]])
    return H @ rows, dH @ rows


def _bump(x):
    s = x - BUMP["at"]
    inside = np.abs(s) <= BUMP["length"] / 2
    r = np.where(inside, BUMP["height"] / 2 * (1 + np.cos(2 * np.pi * s / BUMP["length"])), 0.0)
    slope = np.where(
        inside, -BUMP["height"] / 2 * np.sin(2 * np.pi * s / BUMP["length"]) * 2 * np.pi / BUMP["length"], 0.0
    )
    return r, slope


def test_roll_drives_the_lateral_springs_and_the_deck_against_solve_ivp():
    """A bump under the left wheels rolls the truck; with its lateral springs 0.8 m above the
    roll axis the roll pulls the wheels sideways and their lateral tyre forces move the
    spine's lateral modes, while the vertical tyres move its vertical and torsional ones.
    Against the same equations integrated by DOP853 (attached tyres, Δt = 0.5 ms): every
    modal coordinate within 3e-3 of its history's peak, and every tyre force, vertical and
    lateral, within 5e-4 of its swing.  Measured: the lateral modes 7.7e-6 to 1.4e-3, the
    vertical ones ≤ 9.9e-5, the torsional 2.0e-4 to 2.1e-3 (the largest at 13.7 Hz, whose
    Newmark period error (ωΔt)²/12 is the largest of the set); tyre forces ≤ 1.5e-4."""
    params = {**TRUCK, **LATERAL, "lateral_spring_height": 0.8}
    feature = {"kind": "bump", "position": BUMP["at"], "length": BUMP["length"], "height": BUMP["height"]}
    sc = scenario(
        params,
        bridge=SPINE,
        contact="attached",
        dt=5e-4,
        duration=3.2,
        features=[{**feature, "track": "left"}],
    )
    ds = bridgevbi.simulate(sc)
    event = prepare(sc)
    model, bridge = event.models[0], event.bridge
    lines = event.contact_lane
    lateral = event.problem.vertical_contacts == 0
    left = model.contact_lateral > 0
    A, kt, ct = model.contact_attachment, model.contact_stiffness, model.contact_damping
    x_grid = bridge.x

    def contacts(t):
        n = model.n_contacts
        phi, vdphi = np.zeros((n, bridge.n_modes)), np.zeros((n, bridge.n_modes))
        r, rd = np.zeros(n), np.zeros(n)
        for c in range(n):
            x = START + SPEED * t + model.contact_offset[c]
            phi[c], d = _hermite_rows(x_grid, bridge.mode_shape[lines[c]], bridge.mode_slope[lines[c]], x)
            vdphi[c] = SPEED * d
            if left[c] and not lateral[c]:
                rc, sc_ = _bump(x)
                r[c], rd[c] = rc, SPEED * sc_
        return phi, vdphi, r, rd

    solution, force = vehicle_on_modal_deck(
        model.mass,
        model.damping - A.T @ (ct[:, None] * A),
        model.stiffness - A.T @ (kt[:, None] * A),
        A,
        kt,
        ct,
        model.static_contact_force,
        contacts,
        2 * np.pi * bridge.frequency,
        bridge.damping_ratio,
        float(ds.time[-1]),
    )
    t = ds.time.values
    states = np.array([solution(tt) for tt in t])
    forces = np.array([force(tt, y) for tt, y in zip(t, states)])
    nd = model.n_dof
    q_ref = states[:, 2 * nd : 2 * nd + bridge.n_modes]
    q = ds.modal_coordinate.values
    kinds = bridge.attrs["mode_kind"].split(",")
    assert {"vertical", "torsional", "lateral"} <= set(kinds)
    for m in range(bridge.n_modes):
        scale = np.abs(q_ref[:, m]).max()
        assert scale > 0, kinds[m]
        assert np.abs(q[:, m] - q_ref[:, m]).max() <= 3e-3 * scale, (m, kinds[m])
    nv = model.n_vertical_contacts
    vertical_ref, lateral_ref = forces[:, :nv], forces[:, nv:]
    vertical_got = ds.contact_force.values[:, 0, :nv]
    lateral_got = ds.lateral_contact_force.values[:, 0, : model.n_contacts - nv]
    for got, ref in ((vertical_got, vertical_ref), (lateral_got, lateral_ref)):
        for c in range(ref.shape[1]):
            swing = np.abs(ref[:, c] - ref[0, c]).max()
            assert np.abs(got[:, c] - ref[:, c]).max() <= 5e-4 * swing, c
    assert np.abs(lateral_ref).max() > 100.0  # the roll did pull the wheels sideways [N]
    # the deck's lateral displacement and rotation at the stations: the reference's modal
    # coordinates on the spine's own lateral and rotation shapes
    spine = event.outputs.spine
    for name, shape, slope in (
        ("lateral_displacement", spine.lateral_shape, spine.lateral_slope),
        ("rotation", spine.rotation_shape, spine.rotation_slope),
    ):
        for k, x in enumerate(ds.station.values):
            rows = _hermite_rows(spine.x, shape, slope, float(x))[0]
            ref = q_ref @ rows
            assert np.abs(ds[name].values[:, k] - ref).max() <= 3e-3 * np.abs(ref).max(), (name, x)


def test_a_wheel_in_the_air_has_no_lateral_force():
    """Behind a planar truck (no lateral DOFs: the lateral contacts' wheels are found across
    vehicles), a bump throws the lateral truck's left wheels: once its lateral motion has
    started, a lateral tyre force is zero exactly at the steps its wheel is in the air."""
    params = {**TRUCK, **LATERAL, "lateral_spring_height": 0.8}
    feature = {"kind": "bump", "position": BUMP["at"], "length": 1.0, "height": 0.08, "track": "left"}
    sc = scenario(params, bridge=SPINE, dt=1e-3, duration=4.0, features=[feature])
    sc["vehicles"].insert(0, {"model": "M2", "speed": SPEED, "position": START + 14.0})
    ds = bridgevbi.simulate(sc)
    vertical, lateral = ds.contact_force.values[:, 1], ds.lateral_contact_force.values[:, 1]
    assert "lateral_contact_force" in ds and np.isnan(ds.lateral_contact_force.values[:, 0]).all()
    flying = vertical == 0.0
    assert flying.sum() > 10  # the bump threw a wheel
    started = int(np.argmax(np.any(np.abs(np.nan_to_num(lateral)) > 1.0, axis=1)))
    assert started > 0
    n = lateral.shape[1]
    np.testing.assert_array_equal(lateral[started:] == 0.0, flying[started:, :n])
    assert np.abs(lateral[~flying[:, :n] & np.isfinite(lateral)]).max() > 100.0
    assert float(ds.airborne_time.max()) > 0


def test_roll_pulls_the_wheels_to_the_right_signs_of_eq_2():
    """Eq. (2) by its physics, not its assembly: the left wheels climb a bump, the body
    rolls left side up (φ > 0); its lateral springs, 0.8 m above the roll axis, move by
    −h φ < 0 and pull the wheels towards −y (Y < 0), and the deck, laterally rigid, pushes
    them back: lateral tyre force on the wheel > 0, the first clear motion of each."""
    params = {**TRUCK, **LATERAL, "lateral_spring_height": 0.8}
    feature = {"kind": "bump", "position": BUMP["at"], "length": 3.0, "height": 0.02, "track": "left"}
    ds = bridgevbi.simulate(scenario(params, dt=1e-3, duration=2.5, features=[feature]))
    labels = list(ds.dof_label.values[0])
    z = ds.vehicle_displacement.values[:, 0]
    roll = z[:, labels.index("body_roll")]
    wheel = z[:, labels.index("axle_1_left_lateral")]
    force = ds.lateral_contact_force.values[:, 0, 0]

    def first_clear(history):
        h = np.nan_to_num(history)
        return h[int(np.argmax(np.abs(h) > 0.1 * np.abs(h).max()))]

    assert first_clear(roll) > 0
    assert first_clear(wheel) < 0
    assert first_clear(force) > 0


def test_an_oncoming_truck_is_the_same_truck_turned_round():
    """Turning the whole scene 180° about the vertical axis through the span's centre (x to
    L − x, y to −y): the truck from the other end towards −x over the same bump under its
    left wheels (the deck's right track).  Each modal coordinate is then ±1 times the first
    one's, by the mode's symmetry s (φ(L − x) = s φ(x)): s for vertical modes, −s for
    torsional and lateral ones (θ and v change sign with y), within 5e-4 of its peak (the
    road grids of the two runs are not each other's mirror); the lateral tyre forces, in
    the deck's axes, change sign.  Measured 7.0e-5 (modes) and 1.0e-5 (forces)."""
    params = {**TRUCK, **LATERAL, "lateral_spring_height": 0.8}
    bump = {"kind": "bump", "length": BUMP["length"], "height": BUMP["height"]}
    L = SPINE["spans"][0]
    a = scenario(
        params,
        bridge=SPINE,
        contact="attached",
        dt=1e-3,
        duration=3.2,
        features=[{**bump, "position": BUMP["at"], "track": "left"}],
    )
    b = scenario(
        params,
        bridge=SPINE,
        contact="attached",
        dt=1e-3,
        duration=3.2,
        features=[{**bump, "position": L - BUMP["at"], "track": "right"}],
    )
    b["vehicles"][0].update(direction=-1, position=L - START)
    A, B = bridgevbi.simulate(a), bridgevbi.simulate(b)
    spine = prepare(a).outputs.spine
    kinds = spine.attrs["mode_kind"].split(",")
    for m, kind in enumerate(kinds):
        shape = {
            "vertical": spine.mode_shape[0],
            "torsional": spine.rotation_shape,
            "lateral": spine.lateral_shape,
        }
        phi = shape[kind][:, m]
        s = np.sign(phi @ phi[::-1])
        expected = s if kind == "vertical" else -s
        qa, qb = A.modal_coordinate.values[:, m], B.modal_coordinate.values[:, m]
        assert np.abs(qb - expected * qa).max() <= 5e-4 * np.abs(qa).max(), (m, kind)
    fa, fb = A.lateral_contact_force.values[:, 0], B.lateral_contact_force.values[:, 0]
    assert np.nanmax(np.abs(fb + fa)) <= 5e-4 * np.nanmax(np.abs(fa))


@pytest.mark.parametrize(
    ("change", "key"),
    [
        ({"lateral_suspension_stiffness": 3e5}, "parameters.lateral_suspension_stiffness"),
        ({"lateral_tyre_stiffness": 5e5}, "parameters.lateral_suspension_stiffness"),
        (
            {"lateral_tyre_stiffness": 5e5, "lateral_suspension_stiffness": -1.0},
            "parameters.lateral_suspension_stiffness",
        ),
        ({"lateral_spring_height": 0.5}, "parameters.lateral_spring_height"),
        ({**LATERAL, "lateral_spring_height": "high"}, "parameters.lateral_spring_height"),
    ],
)
def test_bad_lateral_parameters_name_the_key(change, key):
    with pytest.raises(ScenarioError) as err:
        rigid_truck_3d({**TRUCK, **change})
    assert err.value.key == key


@pytest.mark.parametrize(
    ("vid", "vertical", "lateral"), [("heavy_truck_3d", 11, 8), ("van_3d", 7, 5), ("car_3d", 7, 5)]
)
def test_zhou_chen_vehicles_have_the_papers_dof_counts(vid, vertical, lateral):
    """Zhou & Chen (2014) §2: the heavy truck has "19 DOFs including 11 independent vertical
    and 8 lateral", the light truck and the car 12 (7 vertical, 5 lateral); their Table 4
    lateral values are in the database."""
    from bridgevbi.vehicles.database import vehicle_from_database

    model = vehicle_from_database(vid)
    labels = model.dof_labels
    assert sum(label.endswith("_lateral") for label in labels) == lateral
    assert len(labels) - lateral == vertical
    assert model.n_contacts == 2 * model.n_vertical_contacts
    assert np.all(model.static_contact_force[model.n_vertical_contacts :] == 0.0)


def test_yaw_frequency_of_a_body_on_its_lateral_springs_closed_form():
    """The optional yaw DOF: a body yawing by ψ stretches the upper lateral spring of each
    side of an axle x_a − x_b from its centre of mass by (x_a − x_b) ψ (eq. 2).  With the
    axles ±2 m from it (equal springs: yaw does not couple to the lateral translation) and
    tyres too stiff to yield (1e12 N/m laterally), the yaw frequency is
    √(Σ k_u (x_a − x_b)² / I_z) / 2π over the four springs, within 1e-5 (the tyres' and
    wheels' share; measured 2.0e-7); without yaw_inertia there is no yaw DOF."""
    params = {
        **TRUCK,
        "axle_masses": 700.0,
        "suspension_stiffness": 6e5,
        "tyre_stiffness": 2.4e6,
        **LATERAL,
        "lateral_suspension_stiffness": 4e5,
        "lateral_tyre_stiffness": 1e12,
        "yaw_inertia": 3.0e4,
    }
    model = rigid_truck_3d(params)
    assert "body_yaw" in model.dof_labels
    yaw = characteristic_frequencies(model)["yaw"]
    ku = 2e5  # per side
    expected = np.sqrt(4 * ku * 2.0**2 / 3.0e4) / (2 * np.pi)
    assert len(yaw) == 1
    assert yaw[0] == pytest.approx(expected, rel=1e-5)
    assert (
        "body_yaw" not in rigid_truck_3d({k: v for k, v in params.items() if k != "yaw_inertia"}).dof_labels
    )
    with pytest.raises(ScenarioError) as err:
        rigid_truck_3d({**TRUCK, "yaw_inertia": 3.0e4})
    assert err.value.key == "parameters.yaw_inertia"


def test_mode_acceleration_refused_for_imported_modes_mixing_lateral_and_vertical(tmp_path):
    """An imported spine whose first vertical mode also moves the deck laterally (a coupled
    mode, as a curved or asymmetric deck has): the static influence lines hold vertical loads
    only, so mode acceleration would miss the quasi-static vertical response to the lateral
    tyre forces.  It is refused, naming output.recovery; modal_sum runs."""
    import dataclasses

    from bridgevbi.bridge.spine import spine_modal_model

    s = SPINE
    deck = spine_modal_model(
        s["spans"],
        s["flexural_rigidity"],
        s["mass_per_length"],
        s["torsional_rigidity"],
        s["polar_mass_moment"],
        n_modes=s["modes"],
        damping_ratio=s["damping_ratio"],
        lateral_flexural_rigidity=s["lateral_flexural_rigidity"],
    )
    vertical = deck.attrs["mode_kind"].split(",").index("vertical")
    lateral_shape, lateral_slope = deck.lateral_shape.copy(), deck.lateral_slope.copy()
    lateral_shape[:, vertical] = 0.1 * deck.mode_shape[0][:, vertical]
    lateral_slope[:, vertical] = 0.1 * deck.mode_slope[0][:, vertical]
    mixed = dataclasses.replace(deck, lateral_shape=lateral_shape, lateral_slope=lateral_slope)
    path = tmp_path / "mixed.nc"
    mixed.to_dataset().to_netcdf(path)
    sc = scenario({**TRUCK, **LATERAL}, bridge={"modal_file": str(path)})
    with pytest.raises(ScenarioError) as err:
        bridgevbi.simulate(sc)
    assert err.value.key == "output.recovery"
    sc["output"]["recovery"] = "modal_sum"
    ds = bridgevbi.simulate(sc)
    assert "lateral_contact_force" in ds


def test_each_body_of_a_tractor_semitrailer_takes_its_own_spring_height():
    """``trailer_lateral_spring_height`` couples the trailer's roll to its lateral DOF and
    leaves the tractor's uncoupled; ``lateral_spring_height`` couples both."""
    from bridgevbi.vehicles.database import vehicle_from_database

    def coupling(model, body):
        labels = list(model.dof_labels)
        return model.stiffness[labels.index(f"{body}_roll"), labels.index(f"{body}_lateral")]

    trailer_only = vehicle_from_database("heavy_truck_3d", {"trailer_lateral_spring_height": 1.0})
    both = vehicle_from_database("heavy_truck_3d", {"lateral_spring_height": 1.0})
    assert coupling(trailer_only, "tractor") == 0.0 and coupling(trailer_only, "trailer") != 0.0
    assert coupling(both, "tractor") != 0.0 and coupling(both, "trailer") == coupling(trailer_only, "trailer")
