"""Checks of the vehicle database ``src/bridgevbi/data/vehicles/database.yaml``.

The reference values below are typed in from the source papers, not read from the database:

* TVDUM = Li, Ma, Zhang, Wu (2018), J. Aerosp. Eng. 31(4), 04018041: Table 1 (vehicle types
  V1-V13, number of axles, dynamic model M1-M7) and Fig. 3 (axle spacings [mm], axle
  weights [kg]).  The reading of the garbled figure text is documented in
  ``src/bridgevbi/data/vehicles/SOURCES.md`` (section 1).
* DIVINE = the six-axle tractor semi-trailer of the seed paper "Simulating the dynamic
  responses of highway bridges for multiple vehicle presence effects": GVW 425 kN; section 3.4:
  bounce 2 Hz (steel) and 1.53 Hz (air), axle hop 12.25-13.5 Hz (steel) and 11.57-11.74 Hz (air).

Frequency bands for M1-M7 are the usual heavy-vehicle ranges (Cebon 1999, Handbook of
Vehicle-Road Interaction, ch. 3): body bounce 1-3.5 Hz, body pitch 1-5 Hz, axle hop 8-16 Hz.
"""

from __future__ import annotations

import numpy as np
import pytest

from bridgevbi.vehicles.builders import MODEL_BUILDERS
from bridgevbi.vehicles.database import (
    default_database_path,
    load_vehicle_database,
    vehicle_from_database,
)
from bridgevbi.vehicles.model import GRAVITY, VehicleModel, characteristic_frequencies

G = 9.81

# TVDUM Table 1 / Fig. 3: the V-type each database model is built from, its number of axles,
# its axle spacings [mm] and its axle weights [kg] (front to rear).
TVDUM_FIG3 = {
    "M1": ("V4", 2, [3750], [1995, 10000]),  # medium truck (M1 = V1-V5)
    "M2": ("V6", 3, [3750, 1300], [3750, 5500, 4100]),  # truck (M2 = V6-V8)
    "M3": ("V9", 4, [1900, 4500, 1350], [6490, 6490, 9000, 9000]),
    "M4": ("V10", 3, [3600, 9900], [6590, 11400, 9900]),
    "M5": ("V11", 4, [3750, 8600, 1300], [6500, 11500, 8970, 8970]),
    "M6": ("V12", 5, [3600, 6800, 1310, 1310], [6590, 11400, 7600, 7600, 7600]),
    "M7": ("V13", 6, [3300, 1300, 6800, 1310, 1310], [6590, 6590, 11400, 7600, 7600, 7600]),
}
# Tractor axles of the trailer trucks: the long spacing (6.8-9.9 m) is the tractor-to-trailer gap.
TRACTOR_AXLES = {"M4": 2, "M5": 2, "M6": 2, "M7": 3, "DIVINE_steel": 3, "DIVINE_air": 3}

DIVINE_GVW = 425e3  # [N], seed paper section 2
DIVINE_BOUNCE = {"DIVINE_steel": 2.0, "DIVINE_air": 1.53}  # [Hz], seed paper section 3.4
# The paper gives the bounce frequencies to 2-3 digits for a model whose geometry and mass
# distribution it does not print (we had to assume them); +-0.15 Hz (7-10 %) is the accuracy
# such a reconstruction can claim, and it still separates steel (2.0) from air (1.53).
DIVINE_BOUNCE_TOL = 0.15
# Union of the paper's hop ranges (12.25-13.5 steel, 11.57-11.74 air), lower end rounded
# down to 11.5 Hz: the steer axle, steel-sprung in both vehicles, has the same hop in both and
# cannot sit in both published ranges at once.
DIVINE_HOP_BAND = (11.5, 13.5)

BANDS = {"bounce": (1.0, 3.5), "pitch": (1.0, 5.0), "axle_hop": (8.0, 16.0)}

ALL_IDS = [f"M{i}" for i in range(1, 8)] + ["DIVINE_steel", "DIVINE_air", "car", "van", "car_3d", "van_3d"]
ALL_IDS += ["heavy_truck", "heavy_truck_3d"] + [f"M{i}_3d" for i in range(1, 8)]

# Zhou & Chen (2014, seed 001) Table 4 (per wheel: mass, upper = suspension and lower = tyre
# vertical spring and damper) and Table 5 (D1 = D2: axle distance from the body's centre of
# mass), typed in: body mass [kg], pitch inertia [kg m^2], wheel mass [kg], k_s, k_t [N/m],
# c_s, c_t [N s/m], D [m].
ZC14 = {
    "car": (1460.0, 1500.0, 37.75, 108730.0, 175500.0, 727.5, 727.5, 1.34),
    "van": (4450.0, 13274.0, 105.0, 125000.0, 487500.0, 2500.0, 1000.0, 1.82),
}
# Legal gross masses [kg] of the Chinese over-limit regulation (MoT Order 2016 No. 62, Art. 3,
# GB 1589-2016 limits) by axle count and type, and the DIVINE test weight (seed 002) [N].
LEGAL_KG = {"M1": 18000, "M2": 25000, "M3": 31000, "M4": 27000, "M5": 36000, "M6": 43000, "M7": 49000}


@pytest.fixture(scope="module")
def entries():
    return load_vehicle_database()


@pytest.fixture(scope="module")
def models():
    return {vid: vehicle_from_database(vid) for vid in ALL_IDS}


def test_file_header():
    import yaml

    with open(default_database_path()) as fh:
        data = yaml.safe_load(fh)
    assert data["schema_version"] == 1
    assert data["units"] == {
        "length": "m",
        "mass": "kg",
        "force": "N",
        "stiffness": "N/m",
        "damping": "N s/m",
        "inertia": "kg m^2",
    }


def test_ids(entries):
    assert sorted(entries) == sorted(ALL_IDS)


@pytest.mark.parametrize("vid", ALL_IDS)
def test_entry_metadata(entries, vid):
    e = entries[vid]
    assert e["model"] in MODEL_BUILDERS
    planar_model = (
        "rigid_truck"
        if vid.removesuffix("_3d") in ("M1", "M2", "M3", "car", "van")
        else "tractor_semitrailer"
    )
    expected_model = planar_model + "_3d" if vid.endswith("_3d") else planar_model
    assert e["model"] == expected_model
    assert e["class"] in {"car", "van", "bus", "truck", "trailer_truck"}
    assert e["axles"] == len(e["parameters"]["axle_loads"])
    assert isinstance(e["description"], str) and e["description"]


@pytest.mark.parametrize("vid", ALL_IDS)
def test_sources_cover_every_parameter(entries, vid):
    e = entries[vid]
    sources = e.get("sources")
    assert isinstance(sources, dict)
    missing = (set(e["parameters"]) | {"tare_weight", "legal_weight"}) - set(sources)
    assert not missing, f"{vid}: parameters without a source: {sorted(missing)}"
    for key, text in sources.items():
        assert isinstance(text, str) and len(text.strip()) > 10, f"{vid}.sources.{key}"


@pytest.mark.parametrize("vid", ALL_IDS)
def test_builds_with_positive_static_forces(models, vid):
    m = models[vid]
    assert isinstance(m, VehicleModel)
    assert m.name == vid
    for mat in (m.mass, m.stiffness, m.damping):
        assert np.all(np.isfinite(mat))
        np.testing.assert_allclose(mat, mat.T, rtol=0, atol=1e-9 * np.abs(mat).max())
    assert np.all(np.linalg.eigvalsh(m.mass) > 0)
    assert np.all(np.linalg.eigvalsh(m.stiffness) > 0)
    # the tyres on the road carry the weight; lateral tyres (the *_3d of Zhou & Chen) none
    assert np.all(m.static_contact_force[: m.n_vertical_contacts] > 0)
    assert np.all(m.static_contact_force[m.n_vertical_contacts :] == 0)
    assert np.all(m.contact_stiffness > 0)


@pytest.mark.parametrize("vid", list(TVDUM_FIG3))
def test_tvdum_axles_and_weights(models, entries, vid):
    _, n_axles, spacing_mm, weight_kg = TVDUM_FIG3[vid]
    m = models[vid]
    assert m.n_contacts == n_axles
    expected_offsets = -np.concatenate([[0.0], np.cumsum(spacing_mm)]) / 1000.0
    np.testing.assert_allclose(m.contact_offset, expected_offsets, rtol=0, atol=1e-12)
    np.testing.assert_allclose(m.static_contact_force, np.array(weight_kg) * G, rtol=1e-12)
    assert m.gross_weight == pytest.approx(sum(weight_kg) * G, rel=1e-12)
    # the body masses derived by the builder weigh exactly the axle loads (statics closed)
    translational = [i for i, lab in enumerate(m.dof_labels) if not lab.endswith("_pitch")]
    if entries[vid]["model"] == "rigid_truck":
        assert np.diag(m.mass)[translational].sum() * GRAVITY == pytest.approx(sum(weight_kg) * G)


@pytest.mark.parametrize("vid", list(TRACTOR_AXLES))
def test_tractor_split_and_kingpin(entries, vid):
    p = entries[vid]["parameters"]
    nt = TRACTOR_AXLES[vid]
    assert p["tractor_axles"] == nt
    x = np.concatenate([[0.0], np.cumsum(p["axle_spacings"])])
    # the gap after the tractor is the longest spacing
    assert int(np.argmax(p["axle_spacings"])) == nt - 1
    # kingpin ahead of the last tractor axle, behind the one before it, within 1 m
    assert x[nt - 2] < p["kingpin_position"] < x[nt - 1]
    assert 0.3 <= x[nt - 1] - p["kingpin_position"] <= 1.0


@pytest.mark.parametrize("vid", list(TVDUM_FIG3))
def test_tvdum_frequency_bands(models, vid):
    m = models[vid]
    cf = characteristic_frequencies(m)
    assert len(cf["modes"]) == m.n_dof
    assert len(cf["axle_hop"]) == m.n_contacts
    assert cf["bounce"], f"{vid}: no mode labelled bounce"
    assert cf["pitch"], f"{vid}: no mode labelled pitch"
    for kind, (lo, hi) in BANDS.items():
        for f in cf[kind]:
            assert lo <= f <= hi, f"{vid}: {kind} {f:.2f} Hz outside {lo}-{hi} Hz"


@pytest.mark.parametrize("vid", ["DIVINE_steel", "DIVINE_air"])
def test_divine_entry(models, entries, vid):
    m = models[vid]
    assert m.n_contacts == 6
    assert m.gross_weight == pytest.approx(DIVINE_GVW, abs=1.0)
    cf = characteristic_frequencies(m)
    assert cf["bounce"], f"{vid}: no mode labelled bounce"
    # The paper's "bounce frequency" is the fundamental body-bounce mode; a second mode with
    # most of its energy in (tractor + trailer) bounce is a bounce–pitch combination.
    f = min(cf["bounce"])
    assert abs(f - DIVINE_BOUNCE[vid]) <= DIVINE_BOUNCE_TOL, f"{vid}: bounce {f:.3f} Hz"
    for f in cf["bounce"] + cf["pitch"]:
        assert BANDS["pitch"][0] <= f <= BANDS["pitch"][1]
    assert len(cf["axle_hop"]) == 6
    lo, hi = DIVINE_HOP_BAND
    for f in cf["axle_hop"]:
        assert lo <= f <= hi, f"{vid}: axle hop {f:.2f} Hz outside {lo}-{hi} Hz"


def test_divine_steel_versus_air(models, entries):
    """Same vehicle, only the drive/trailer suspension differs; air is softer: lower bounce,
    lower hop of the air-sprung axles (paper: 2 vs 1.53 Hz, 12.25-13.5 vs 11.57-11.74 Hz)."""
    ps, pa = entries["DIVINE_steel"]["parameters"], entries["DIVINE_air"]["parameters"]
    for key in (
        "axle_spacings",
        "axle_loads",
        "axle_masses",
        "tyre_stiffness",
        "tractor_body_mass",
        "kingpin_position",
        "tractor_axles",
    ):
        assert ps[key] == pa[key], key
    assert ps["suspension_stiffness"][0] == pa["suspension_stiffness"][0]  # steer stays steel
    fs = characteristic_frequencies(models["DIVINE_steel"])
    fa = characteristic_frequencies(models["DIVINE_air"])
    assert min(fa["bounce"]) < min(fs["bounce"])
    hop_s = sorted(fs["axle_hop"])
    hop_a = sorted(fa["axle_hop"])
    # the five air-sprung axles hop below every axle of the steel vehicle, inside the paper's
    # air band 11.57-11.74 Hz (+-0.05 Hz for the assumed unsprung masses) ...
    assert hop_a[4] < hop_s[0]
    assert 11.57 - 0.05 <= hop_a[0] and hop_a[4] <= 11.74 + 0.05
    # ... and the steel vehicle's hops lie in the paper's steel band 12.25-13.5 Hz
    assert 12.25 <= hop_s[0] and hop_s[-1] <= 13.5


def test_overrides_are_applied():
    m0 = vehicle_from_database("M2")
    p = load_vehicle_database()["M2"]["parameters"]
    m1 = vehicle_from_database("M2", overrides={"axle_loads": [1.1 * w for w in p["axle_loads"]]})
    assert m1.gross_weight == pytest.approx(1.1 * m0.gross_weight)


@pytest.mark.parametrize("vid", ["car", "van"])
def test_light_vehicles_are_the_zhou_chen_models(models, vid):
    """Two-axle light vehicles from Zhou & Chen (2014): per axle two wheel stations of Table 4;
    equal axle loads (the body centred, D1 = D2); statics closed; frequencies in the usual
    passenger-vehicle bands (body 1-3.5 Hz, wheel hop 8-16 Hz, as the trucks)."""
    body, inertia, wheel, ks, kt, cs, ct, d = ZC14[vid]
    m = models[vid]
    assert m.n_contacts == 2
    np.testing.assert_allclose(-np.diff(m.contact_offset), [2 * d], rtol=1e-12)
    gross = (body + 4 * wheel) * G
    assert m.gross_weight == pytest.approx(gross, rel=1e-12)
    np.testing.assert_allclose(m.static_contact_force, [gross / 2, gross / 2], rtol=1e-12)
    p = load_vehicle_database()[vid]["parameters"]
    assert p["axle_masses"] == [2 * wheel] * 2 and p["pitch_inertia"] == inertia
    assert p["suspension_stiffness"] == [2 * ks] * 2 and p["tyre_stiffness"] == [2 * kt] * 2
    assert p["suspension_damping"] == [2 * cs] * 2 and p["tyre_damping"] == [2 * ct] * 2
    cf = characteristic_frequencies(m)
    for kind, (lo, hi) in BANDS.items():
        assert cf[kind] and all(lo <= f <= hi for f in cf[kind]), (kind, cf[kind])


@pytest.mark.parametrize("vid", ALL_IDS)
def test_tare_and_legal_weights(entries, vid):
    """Every class has 0 < tare < legal [N]; the legal weights are the regulation's (typed in
    above); the tare lies above the lightest weight the model can carry (its axles' weight,
    and for a tractor a positive kingpin load), so every weight in [tare, legal] can be
    simulated."""
    from bridgevbi.traffic.sampler import lightest_weight_kN

    e = entries[vid]
    assert 0 < e["tare_weight"] < e["legal_weight"]
    if vid in LEGAL_KG:
        assert e["legal_weight"] == pytest.approx(LEGAL_KG[vid] * G, rel=1e-12)
    if vid.startswith("DIVINE"):
        assert e["legal_weight"] == pytest.approx(DIVINE_GVW, rel=1e-12)
    assert e["tare_weight"] / 1e3 > 1.2 * lightest_weight_kN(e)


@pytest.mark.parametrize("vid, roll_inertia, half_track", [("car_3d", 450.0, 0.8), ("van_3d", 2403.0, 0.9)])
def test_spatial_zhou_chen_vehicles(models, vid, roll_inertia, half_track):
    """The spatial light car and light truck of Zhou & Chen (2014) Tables 4-5: the planar
    entry's bounce, pitch and hop frequencies (1e-12: the symmetric limit), weight and axle
    loads; the body's roll inertia and half-track typed in from the tables; body roll
    between the bounce band's limits (a roll mode of a car or van on its springs)."""
    planar = models[vid.removesuffix("_3d")]
    spatial = models[vid]
    fp, fs = characteristic_frequencies(planar), characteristic_frequencies(spatial)
    for kind in ("bounce", "pitch", "axle_hop"):
        np.testing.assert_allclose(fs[kind], fp[kind], rtol=1e-12)
    assert spatial.gross_weight == pytest.approx(planar.gross_weight, rel=1e-12)
    nv = spatial.n_vertical_contacts
    np.testing.assert_allclose(
        spatial.static_contact_force[:nv], np.repeat(planar.static_contact_force / 2, 2)
    )
    roll = spatial.dof_labels.index("body_roll")
    assert spatial.mass[roll, roll] == roll_inertia
    np.testing.assert_allclose(np.abs(spatial.contact_lateral), half_track)
    assert BANDS["bounce"][0] <= min(fs["roll"]) <= BANDS["bounce"][1]


def test_zhou_chen_heavy_truck():
    """Zhou & Chen's (2014) heavy truck: the spatial model has their 11 independent vertical
    DOFs (tractor bounce, pitch, roll; trailer pitch, roll; each axle's two wheels; the pin
    removes the trailer's bounce) and 8 lateral ones (tests/test_lateral_dynamics.py), the
    planar one the same bounce, pitch and hop frequencies (1e-12), both the tables'
    25 070 kg, the pin load on axle 2."""
    planar, spatial = vehicle_from_database("heavy_truck"), vehicle_from_database("heavy_truck_3d")
    assert sum(not label.endswith("_lateral") for label in spatial.dof_labels) == 11
    fp, fs = characteristic_frequencies(planar), characteristic_frequencies(spatial)
    for kind in ("bounce", "pitch", "axle_hop"):
        np.testing.assert_allclose(sorted(fs[kind]), sorted(fp[kind]), rtol=1e-12)
    assert planar.gross_weight == pytest.approx(25070.0 * GRAVITY, rel=1e-9)
    np.testing.assert_allclose(
        planar.static_contact_force / GRAVITY,
        [2405.0, 3930.0 / 2 + 15700.0 * 2.6 / 6.2 + 3000.0, 11116.129],
        rtol=1e-6,
    )


@pytest.mark.parametrize("i", range(1, 8))
def test_spatial_tvdum_models_have_the_papers_dof_sets(models, i):
    """M1_3d ... M7_3d: TVDUM's DOF counts ("4 nz + 4 ... for a trailer truck 4 nz + 7", Li et
    al. 2018), and, being their planar entries with equal sides and the lateral springs at
    the roll axes, the planar model's bounce, pitch and hop frequencies (1e-12), weight and
    axle loads (each side half)."""
    planar, spatial = models[f"M{i}"], models[f"M{i}_3d"]
    nz = planar.n_contacts
    two_bodies = any(label.startswith("trailer") for label in planar.dof_labels)
    assert spatial.n_dof == 4 * nz + (7 if two_bodies else 4)
    fp, fs = characteristic_frequencies(planar), characteristic_frequencies(spatial)
    for kind in ("bounce", "pitch", "axle_hop"):
        np.testing.assert_allclose(sorted(fs[kind]), sorted(fp[kind]), rtol=1e-12)
    nv = spatial.n_vertical_contacts
    np.testing.assert_allclose(
        spatial.static_contact_force[:nv], np.repeat(planar.static_contact_force / 2, 2)
    )
