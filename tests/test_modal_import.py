"""Imported modal models that cannot give wrong numbers; exact output stations on the
built-in beam; Rayleigh damping.

References: closed-form influence lines and modes of a simply supported beam, the built-in
beam's own full model (moment shapes and influence lines at every node) for the models
imported without moment shapes, and the logarithmic decrement of free vibration."""

import warnings

import numpy as np
import pandas as pd
import pytest

import bridgevbi
from bridgevbi import ScenarioError
from bridgevbi.bridge.beam import beam_modal_model
from bridgevbi.bridge.damping import rayleigh_coefficients, rayleigh_damping_ratios
from bridgevbi.bridge.modal_import import from_dataset, load_modal_file
from bridgevbi.bridge.normalisation import ModalModelWarning, orthonormality_residual
from bridgevbi.io import write_netcdf_atomic

EI, M = 5e10, 1.2e4


def _scenario(bridge, stations=None, recovery="mode_acceleration", **solver):
    output = {"recovery": recovery}
    if stations is not None:
        output["stations"] = list(stations)
    return {
        "bridge": bridge,
        "vehicles": [{"model": "DIVINE_steel", "speed": 20.0, "position": -10.0}],
        "road": {"approach_length": 10.0, "roughness": "none"},
        "solver": {"time_step": 2e-3, **solver},
        "output": output,
    }


def _export_csv(
    bridge,
    folder,
    influence_stations=(),
    responses=("displacement", "bending_moment"),
    moments=False,
    scale=None,
):
    """The one-lane ``bridge`` as CSV files (shapes at its nodes, frequencies, influence
    lines at ``influence_stations`` in long format, optionally the moment shapes); shape
    column n is multiplied by ``scale[n]`` when given.  Returns the modal_file mapping."""
    x = bridge.x
    scale = np.ones(bridge.n_modes) if scale is None else np.asarray(scale, float)
    cols = lambda a: {f"mode_{n + 1}": a[:, n] * scale[n] for n in range(bridge.n_modes)}  # noqa: E731
    pd.DataFrame({"x": x, **cols(bridge.mode_shape[0])}).to_csv(folder / "shapes.csv", index=False)
    pd.DataFrame(
        {
            "mode": np.arange(1, bridge.n_modes + 1),
            "frequency": bridge.frequency,
            "damping_ratio": bridge.damping_ratio,
        }
    ).to_csv(folder / "freqs.csv", index=False)
    spec = {"shapes": str(folder / "shapes.csv"), "frequencies": str(folder / "freqs.csv")}
    if moments:
        pd.DataFrame({"x": x, **cols(bridge.mode_moment[0])}).to_csv(folder / "moments.csv", index=False)
        spec["moments"] = str(folder / "moments.csv")
    if influence_stations:
        rows = bridge.influence_rows(influence_stations)
        frames = [
            pd.DataFrame(
                {"lane": 0, "response": resp, "station": st, "x": x, "value": bridge.influence[resp][0][r]}
            )
            for r, st in zip(rows, influence_stations)
            for resp in responses
        ]
        pd.concat(frames).to_csv(folder / "infl.csv", index=False)
        spec["influence"] = str(folder / "infl.csv")
    return spec


# -- built-in beam: output stations are exact --------------------------------------------------
def test_beam_station_off_the_default_grid_is_exact():
    """12 m on a 30 m span is not a node of the default mesh (64 elements of 0.469 m).
    Reference: the closed-form simply supported beam, moment influence line
    I_M(x; s) = s (L − x)/L for s ≤ x, x (L − s)/L beyond, and φ_n = √(2/(mL)) sin(nπx/L).
    The influence line, linearly interpolated between the nodes as the recovery uses it,
    must be exact to rounding (1e-9 of its peak): the station is a node, so the kink is one.
    (Before, the line was interpolated between the lines of the nodes at 11.72 and 12.19 m,
    whose kinks are there: 1.6 % of the peak off, measured.)  The FE mode shapes at 12 m agree with
    the sine to 1e-5 of their peak (cubic elements, measured 1.9e-6 for mode 4), the moment
    shapes EI φ'' to 1.5 (nπh/L)²/12 of their amplitude, the leading error of the nodal FE
    curvature of a sine (measured 0.3 % for mode 4, against a bound of 0.46 %).
    Modes are compared with the sign that makes their slope at x = 0 positive, as the sine's."""
    L, x0 = 30.0, 12.0
    beam = beam_modal_model([L], EI, M, n_modes=5, stations=[x0])
    s = np.linspace(0.0, L, 3001)
    exact = np.where(s <= x0, s * (L - x0) / L, x0 * (L - s) / L)
    row = beam.influence_at("bending_moment", 0, [x0])[0]
    np.testing.assert_allclose(np.interp(s, beam.x, row), exact, rtol=0, atol=1e-9 * exact.max())
    # displacement line, w = −a (L − x)(2Lx − x² − a²)/(6 EI L) for the force at a ≤ x and
    # its mirror image beyond: cubic in the force position between nodes, so the Hermite
    # interpolant of the FE ordinates and slopes is exact (1e-9); the linear one is 3.5e-4 off
    a, xs = np.minimum(s, x0), np.maximum(s, x0)
    w = -a * (L - xs) * (2 * L * xs - xs**2 - a**2) / (6 * EI * L)
    np.testing.assert_allclose(
        beam.influence_line("displacement", 0, [x0], s)[:, 0], w, rtol=0, atol=1e-9 * np.abs(w).max()
    )
    n = np.arange(1, 6)
    phi = np.sqrt(2 / (M * L)) * np.sin(n * np.pi * x0 / L)
    peak = np.sqrt(2 / (M * L))
    sign = np.sign(beam.mode_slope[0][0])
    np.testing.assert_allclose(beam.shape_at(0, [x0])[0] * sign, phi, atol=1e-5 * peak)
    mu = -EI * (n * np.pi / L) ** 2 * phi
    got = beam.modal_response_at("bending_moment", 0, [x0])[0]
    h = np.diff(beam.x).max()
    bound = 1.5 * (n * np.pi * h / L) ** 2 / 12 * EI * (n * np.pi / L) ** 2 * peak
    assert np.all(np.abs(got * sign - mu) <= bound)


def test_beam_event_at_an_off_grid_station_matches_the_closed_form_static_moment():
    """A moving force on the built-in beam, output at 12 m (off the default grid): the peak
    static moment is P x (L − x)/L when the force is at 12 m, which the 1 mm steps hit.
    Tolerance 1e-9 (rounding); before, 1.0 % low (measured)."""
    L, x0, P = 30.0, 12.0, 1e5
    sc = {
        "bridge": {"spans": [L], "flexural_rigidity": EI, "mass_per_length": M, "modes": 4},
        "vehicles": [{"model": "moving_force", "parameters": {"load": P}, "speed": 10.0, "position": 0.0}],
        "road": {"approach_length": 0.0},
        "solver": {"time_step": 1e-4, "duration": 1.5},
        "output": {"stations": [x0]},
    }
    ds = bridgevbi.simulate(sc)
    assert ds.static_bending_moment.max().item() == pytest.approx(P * x0 * (L - x0) / L, rel=1e-9)


# -- imported models: stations between influence lines, default stations -----------------------
@pytest.fixture(scope="module")
def two_span(tmp_path_factory):
    """A 2 × 30 m beam and its NetCDF with influence lines at 12, 30 and 48 m only."""
    folder = tmp_path_factory.mktemp("two_span")
    beam = beam_modal_model(
        [30.0, 30.0], EI, M, n_modes=8, damping_ratio=0.02, stations=[12.0, 15.0, 45.0, 48.0]
    )
    ds = beam.to_dataset()
    sparse = ds.isel(influence_station=beam.influence_rows([12.0, 30.0, 48.0]))
    return {
        "beam": beam,
        "full": write_netcdf_atomic(ds, folder / "full.nc"),
        "sparse": write_netcdf_atomic(sparse, folder / "sparse.nc"),
        "folder": folder,
    }


def test_station_between_influence_stations_is_refused(two_span):
    """Lines at 12/30/48 m, station 15 m: linear interpolation between the lines was 17 %
    low in static displacement and 25 % in moment (measured); now refused, naming the
    station and the stations available."""
    with pytest.raises(ScenarioError, match=r"15 m .*12, 30, 48 m") as err:
        bridgevbi.simulate(_scenario({"modal_file": str(two_span["sparse"])}, [15.0]))
    assert err.value.key == "output.stations"


def test_station_at_an_influence_station_is_exact(two_span):
    """At 48 m, one of the given stations, the sparse file gives the full file's event
    (same lines, same modes) to rounding, 1e-12 of the peak."""
    a = bridgevbi.simulate(_scenario({"modal_file": str(two_span["sparse"])}, [48.0]))
    b = bridgevbi.simulate(_scenario({"modal_file": str(two_span["full"])}, [48.0]))
    for var in ("bending_moment", "static_displacement"):
        peak = np.abs(b[var].values).max()
        np.testing.assert_allclose(a[var].values, b[var].values, atol=1e-12 * peak)


def test_modal_sum_is_allowed_between_influence_stations(two_span):
    """With recovery: modal_sum the station needs no influence line; the displacement is
    the modal sum of the full model (identical modes, 1e-12)."""
    a = bridgevbi.simulate(_scenario({"modal_file": str(two_span["sparse"])}, [15.0], "modal_sum"))
    b = bridgevbi.simulate(_scenario({"modal_file": str(two_span["full"])}, [15.0], "modal_sum"))
    assert a.attrs["recovery_displacement"] == "modal_sum"
    np.testing.assert_allclose(
        a.displacement.values, b.displacement.values, atol=1e-12 * np.abs(b.displacement.values).max()
    )


def test_default_stations_of_an_imported_two_span_model(two_span, tmp_path):
    """Default stations: each span's midpoint, 15 and 45 m (not the pier at 30 m, where the
    displacement DAF is NaN), from the file's supports, or from the stations where every
    mode vanishes when the file has no supports attribute; required when neither."""
    ds = bridgevbi.simulate(_scenario({"modal_file": str(two_span["full"])}))
    np.testing.assert_array_equal(ds.station.values, [15.0, 45.0])
    assert np.all(np.isfinite(ds.daf_displacement.values))
    plain = two_span["beam"].to_dataset()
    for name in ("supports_m", "spans_m"):
        del plain.attrs[name]
    path = write_netcdf_atomic(plain, tmp_path / "no_supports.nc")
    np.testing.assert_allclose(load_modal_file(str(path)).supports, [0.0, 30.0, 60.0])
    cut = plain.isel(x=slice(1, -1))  # no station where the modes vanish at the ends
    cut = cut.isel(influence_station=slice(1, -1))
    path = write_netcdf_atomic(cut, tmp_path / "unknown.nc")
    with pytest.raises(ScenarioError, match="required") as err:
        bridgevbi.simulate(_scenario({"modal_file": str(path)}))
    assert err.value.key == "output.stations"


# -- moments from influence lines alone -------------------------------------------------------
@pytest.fixture(scope="module")
def unequal_spans(tmp_path_factory):
    """2 × 30 m, m = 12 t/m and 18 t/m, output stations 12, 30 and 45 m."""
    beam = beam_modal_model(
        [30.0, 30.0], EI, [M, 1.5 * M], n_modes=10, damping_ratio=0.02, stations=[12.0, 45.0]
    )
    return beam, tmp_path_factory.mktemp("unequal")


# its stations include a support, where there is no displacement DAF (a warning)
@pytest.mark.filterwarnings("ignore:output.stations. no displacement DAF:bridgevbi.errors.InputWarning")
def test_moment_from_influence_lines_alone_matches_the_full_model(unequal_spans):
    """CSV export of the built-in beam (shapes at its nodes, frequencies, influence lines at
    12, 30, 45 m), moment shapes dropped: the masses per span are inferred from the
    orthonormality of the modes (measured: 12000.0004 and 18000.0006 kg/m, tolerance 1e-6
    relative), and the mode-acceleration moment history agrees with the full model's to
    5e-4 of the peak at each station (measured 4e-5, 1.6e-4, 6e-5: eq. (3) integrates the
    influence line as linear between nodes, an O(h²) error of the inertial correction only,
    and the spline slopes of the CSV import differ slightly from the FE rotations).  Before,
    this file stopped with "the modal model has no moment shapes or influence lines"."""
    beam, folder = unequal_spans
    stations = [12.0, 30.0, 45.0]
    spec = _export_csv(beam, folder, stations)
    imported = load_modal_file(spec)
    mass = np.array(imported.attrs["mass_per_length_kg_m"].split(","), float)
    np.testing.assert_allclose(mass, [M, 1.5 * M], rtol=1e-6)
    assert imported.attrs["mass_per_length_source"].startswith("inferred")
    a = bridgevbi.simulate(_scenario({"modal_file": spec}, stations))
    b = bridgevbi.simulate(
        _scenario(
            {
                "spans": [30.0, 30.0],
                "flexural_rigidity": EI,
                "mass_per_length": [M, 1.5 * M],
                "modes": 10,
                "damping_ratio": 0.02,
            },
            stations,
        )
    )
    assert a.attrs["recovery_bending_moment"] == "mode_acceleration"
    peak = np.abs(b.bending_moment.values).max(axis=0)
    assert np.all(np.abs(a.bending_moment.values - b.bending_moment.values).max(axis=0) < 5e-4 * peak)


def test_inferred_moments_survive_the_netcdf_round_trip(unequal_spans, tmp_path):
    """The study writes the imported model to NetCDF and reads it again: the modal moments
    at the influence stations and the mass come back unchanged (1e-12)."""
    beam, folder = unequal_spans
    imported = load_modal_file(_export_csv(beam, folder, [12.0, 45.0]))
    back = load_modal_file(str(write_netcdf_atomic(imported.to_dataset(), tmp_path / "m.nc")))
    np.testing.assert_allclose(back.influence_mode_moment, imported.influence_mode_moment, rtol=1e-12)
    assert back.attrs["mass_per_length_kg_m"] == imported.attrs["mass_per_length_kg_m"]


def test_moment_shapes_in_csv(unequal_spans):
    """A moments.csv with the moment shapes, scaled like the shapes (unit-maximum shapes with
    their modal masses): the modal-sum moment equals the built-in beam's to 1e-9."""
    beam, folder = unequal_spans
    scale = 1.0 / np.abs(beam.mode_shape[0]).max(axis=0)
    spec = _export_csv(beam, folder, moments=True, scale=scale)
    freqs = pd.read_csv(spec["frequencies"])
    freqs["modal_mass"] = scale**2
    freqs.to_csv(spec["frequencies"], index=False)
    imported = load_modal_file(spec)
    np.testing.assert_allclose(
        imported.mode_moment, beam.mode_moment, rtol=1e-9, atol=1e-9 * np.abs(beam.mode_moment).max()
    )


def test_user_mass_per_length_and_the_orthonormality_check(unequal_spans):
    """Given mass_per_length is used as given (attrs say so); a wrong one (20 % high)
    breaks φᵀMφ = I by 0.2 and warns naming the key.  Shapes scaled differently per mode
    (no modal masses) have no mass per length that makes them orthonormal: refused, naming
    mode_moment."""
    beam, folder = unequal_spans
    spec = _export_csv(beam, folder, [12.0], responses=("bending_moment",))
    given = load_modal_file({**spec, "mass_per_length": [M, 1.5 * M]})
    assert given.attrs["mass_per_length_source"] == "given"
    assert orthonormality_residual(given, [M, 1.5 * M]) < 1e-6
    with pytest.warns(ModalModelWarning, match="mass_per_length"):
        load_modal_file({**spec, "mass_per_length": 1.2 * M})
    scale = np.linspace(1.0, 3.0, beam.n_modes)
    bad = _export_csv(beam, folder, [12.0], responses=("bending_moment",), scale=scale)
    with pytest.raises(ScenarioError, match="orthonormal") as err:
        load_modal_file(bad)
    assert err.value.key.endswith("mode_moment")


# -- plausibility ----------------------------------------------------------------------------
def test_x_in_millimetres_is_refused(tmp_path):
    beam = beam_modal_model([30.0, 30.0], EI, M, n_modes=3, influence_lines=False)
    ds = beam.to_dataset()
    ds = ds.assign_coords(x=ds.x * 1000.0)
    path = write_netcdf_atomic(ds, tmp_path / "mm.nc")
    with pytest.raises(ScenarioError, match="metres") as err:
        load_modal_file(str(path))
    assert err.value.key.endswith(".x")


def test_shapes_not_mass_normalised_warn(tmp_path):
    """Unit-maximum shapes without modal_mass imply m = 2/(L max φ²) = 0.033 kg/m: a warning
    naming mode_shape.  Mass-normalised shapes (m = 12 t/m) give none."""
    beam = beam_modal_model([30.0, 30.0], EI, M, n_modes=4, influence_lines=False)
    scale = 1.0 / np.abs(beam.mode_shape[0]).max(axis=0)
    with pytest.warns(ModalModelWarning, match="mode_shape.*modal_mass"):
        load_modal_file(_export_csv(beam, tmp_path, scale=scale))
    with warnings.catch_warnings():
        warnings.simplefilter("error", ModalModelWarning)
        load_modal_file(_export_csv(beam, tmp_path))


def test_two_dimensional_mode_moment_is_read_and_a_wrong_one_named():
    """mode_moment(x, mode) without a lane dimension reads like mode_shape(x, mode); one
    with the wrong length is a one-line error naming mode_moment, not a traceback."""
    beam = beam_modal_model([20.0], EI, M, n_modes=3, influence_lines=False)
    ds = beam.to_dataset()
    flat = ds.assign(
        mode_moment=ds.mode_moment.isel(lane=0, drop=True), mode_shape=ds.mode_shape.isel(lane=0, drop=True)
    )
    np.testing.assert_array_equal(from_dataset(flat).mode_moment, beam.mode_moment)
    wrong = ds.assign(
        mode_moment=ds.mode_moment.isel(lane=0, drop=True).isel(x=slice(1, None)).rename(x="x2")
    )
    with pytest.raises(ScenarioError) as err:
        from_dataset(wrong)
    assert err.value.key.endswith("mode_moment")


# -- Rayleigh damping --------------------------------------------------------------------------
def test_rayleigh_ratios_at_the_anchors_and_between():
    """ζ(f) = a0/(4πf) + a1 π f: the anchors get their ratios (1e-12) and a frequency
    between them the formula's value, computed here from a0, a1 solved by hand:
    f = (2, 10) Hz, ζ = (0.02, 0.03) → a1 = 2(ζ2 ω2 − ζ1 ω1)/(ω2² − ω1²), a0 = 2ζ1ω1 − a1ω1²."""
    spec = {"frequencies": [2.0, 10.0], "ratios": [0.02, 0.03]}
    w1, w2 = 2 * np.pi * 2.0, 2 * np.pi * 10.0
    a1 = 2 * (0.03 * w2 - 0.02 * w1) / (w2**2 - w1**2)
    a0 = 2 * 0.02 * w1 - a1 * w1**2
    assert rayleigh_coefficients(spec) == pytest.approx((a0, a1), rel=1e-12)
    z = rayleigh_damping_ratios([2.0, 5.0, 10.0], spec)
    w = 2 * np.pi * 5.0
    np.testing.assert_allclose(z, [0.02, a0 / (2 * w) + a1 * w / 2, 0.03], rtol=1e-12)


def test_rayleigh_damping_of_beam_and_modal_file(two_span):
    """Scenario key bridge.rayleigh_damping: on the built-in beam and replacing an imported
    model's ratios (the file has 0.02 for every mode); exclusive with damping_ratio;
    anchors leading to negative ratios are refused."""
    beam = two_span["beam"]
    f1, f4 = beam.frequency[0], beam.frequency[3]
    spec = {"frequencies": [float(f1), float(f4)], "ratios": [0.01, 0.04]}
    from bridgevbi.bridge.build import build_bridge

    built, _ = build_bridge(
        {
            "spans": [30.0, 30.0],
            "flexural_rigidity": EI,
            "mass_per_length": M,
            "modes": 8,
            "rayleigh_damping": spec,
        },
        ".",
        1,
        [12.0, 15.0, 45.0, 48.0],
    )
    imported, _ = build_bridge({"modal_file": str(two_span["full"]), "rayleigh_damping": spec}, ".", 1)
    for model in (built, imported):
        np.testing.assert_allclose(model.damping_ratio[[0, 3]], [0.01, 0.04], rtol=1e-9)
        np.testing.assert_allclose(
            model.damping_ratio, rayleigh_damping_ratios(model.frequency, spec), rtol=1e-12
        )
    with pytest.raises(ScenarioError, match="not both"):
        build_bridge(
            {"modal_file": str(two_span["full"]), "rayleigh_damping": spec, "damping_ratio": 0.02}, ".", 1
        )
    with pytest.raises(ScenarioError, match="negative damping"):
        build_bridge(
            {
                "modal_file": str(two_span["full"]),
                "rayleigh_damping": {"frequencies": [f1, f4], "ratios": [0.05, 0.001]},
            },
            ".",
            1,
        )


def test_rayleigh_damping_free_vibration_decay():
    """After a moving force has left a 20 m span, q_1 decays with the logarithmic decrement
    δ = 2πζ/√(1 − ζ²) of the Rayleigh ratio of mode 1 (anchors at modes 1 and 3, ζ = 0.03
    and 0.05).  Measured over 8 cycles from the peaks of q_1 (Newmark average acceleration
    has no numerical damping; 400 steps per period): within 1 % of ζ."""
    L = 20.0
    beam = beam_modal_model([L], EI, M, n_modes=3, influence_lines=False)
    f = beam.frequency
    spec = {"frequencies": [float(f[0]), float(f[2])], "ratios": [0.03, 0.05]}
    dt = 1.0 / (400 * f[0])
    sc = {
        "bridge": {
            "spans": [L],
            "flexural_rigidity": EI,
            "mass_per_length": M,
            "modes": 3,
            "rayleigh_damping": spec,
        },
        "vehicles": [{"model": "moving_force", "parameters": {"load": 1e5}, "speed": 20.0, "position": 0.0}],
        "road": {"approach_length": 0.0},
        "solver": {"time_step": dt, "free_vibration": 10.0 / f[0]},
        "output": {"stations": [10.0], "vehicle_response": False},
    }
    ds = bridgevbi.simulate(sc)
    q1 = ds.modal_coordinate.sel(mode=1).values[ds.time.values > L / 20.0 + dt]
    peaks = [q1[i] for i in range(1, q1.size - 1) if q1[i - 1] < q1[i] >= q1[i + 1] and q1[i] > 0]
    delta = np.log(peaks[0] / peaks[8]) / 8
    zeta = delta / np.sqrt(4 * np.pi**2 + delta**2)
    assert zeta == pytest.approx(0.03, rel=1e-2)


def test_study_bridge_takes_rayleigh_damping():
    """A study bridge with rayleigh_damping gets no damping_ratio default from Snakemake's
    validation (which would make the two clash); one without gets 0.02; both is an error
    naming damping_ratio."""
    from pathlib import Path

    from snakemake.utils import validate

    from bridgevbi.study.config import check_study_config, load_study_schema

    schema_path = Path(__file__).resolve().parents[1] / "workflow" / "schemas" / "config.schema.yaml"
    rayleigh = {"frequencies": [2.0, 10.0], "ratios": [0.02, 0.02]}
    config = {
        "bridges": [
            {
                "name": "a",
                "spans": [20.0],
                "flexural_rigidity": 1e10,
                "mass_per_length": 1e4,
                "rayleigh_damping": rayleigh,
            },
            {"name": "b", "spans": [20.0], "flexural_rigidity": 1e10, "mass_per_length": 1e4},
        ],
        "traffic": [{"name": "t"}],
    }
    validate(config, str(schema_path), set_default=True)
    assert "damping_ratio" not in config["bridges"][0]
    assert config["bridges"][1]["damping_ratio"] == 0.02
    config["bridges"][0]["damping_ratio"] = 0.02
    with pytest.raises(ScenarioError) as err:
        check_study_config(config, load_study_schema(schema_path))
    assert err.value.key == "bridges[0].damping_ratio"


def test_beam_stations_too_close_are_refused():
    """A station 1 cm from another would need a 1 cm element among 0.47 m ones, whose
    near-singular mass matrix puts the frequencies 1 % off (measured): refused, naming
    output.stations.  At the smallest distance allowed, an eighth of an element (5.9 cm),
    the first ten frequencies stay within 2e-5 of the default mesh's (measured 8e-6 for a
    station 6 cm from a support)."""
    with pytest.raises(ScenarioError, match="apart") as err:
        beam_modal_model([30.0], EI, M, n_modes=3, stations=[12.0, 12.01])
    assert err.value.key == "output.stations"
    a = beam_modal_model([30.0], EI, M, n_modes=10, influence_lines=False)
    b = beam_modal_model([30.0], EI, M, n_modes=10, influence_lines=False, stations=[0.06, 12.0])
    np.testing.assert_allclose(b.frequency, a.frequency, rtol=2e-5)
