"""Modal model: import formats, validation, and response recovery convergence."""

import numpy as np
import pandas as pd
import pytest
from references import fryba_moving_force_displacement

import bridgevbi
from bridgevbi import ScenarioError
from bridgevbi.bridge.beam import beam_modal_model
from bridgevbi.bridge.modal_import import (
    from_dataset,
    load_modal_file,
    validate_modal_arrays,
)
from bridgevbi.io import write_netcdf_atomic

L, EI, M = 20.0, 5e9, 4000.0


def _scenario(bridge, **output):
    return {
        "bridge": bridge,
        "vehicles": [{"model": "moving_force", "parameters": {"load": 1e5}, "speed": 15.0, "position": 0.0}],
        "road": {"approach_length": 0.0},
        "solver": {"time_step": 2e-3},
        "output": {"stations": [5.0, 10.0], **output},
    }


def test_netcdf_round_trip_gives_identical_event(tmp_path):
    """The beam exported to NetCDF and imported again gives the same event to 1e-12."""
    beam = beam_modal_model([L], EI, M, n_modes=8, damping_ratio=0.01)
    path = write_netcdf_atomic(beam.to_dataset(), tmp_path / "modes.nc")
    a = bridgevbi.simulate(
        _scenario(
            {"spans": [L], "flexural_rigidity": EI, "mass_per_length": M, "modes": 8, "damping_ratio": 0.01}
        )
    )
    b = bridgevbi.simulate(_scenario({"modal_file": str(path)}))
    for var in ("displacement", "bending_moment", "static_displacement"):
        np.testing.assert_allclose(b[var].values, a[var].values, rtol=1e-12, atol=1e-15)


def test_csv_import_with_modal_masses(tmp_path):
    """Shapes exported unnormalised (scaled by 1/√M_n, e.g. unit-maximum shapes) with their
    modal masses import to the mass-normalised model; coarse 0.25 m stations and spline
    slopes: the modal-sum displacement agrees with the beam to 2e-4 of the peak."""
    beam = beam_modal_model([L], EI, M, n_modes=6, influence_lines=False)
    x = np.linspace(0, L, 81)
    phi = beam.shape_at(0, x)
    scale = np.abs(phi).max(axis=0)  # unit-maximum shapes
    modal_mass = 1.0 / scale**2  # φ_unit = φ / scale → M_n = 1/scale²
    shapes = pd.DataFrame({"x": x, **{f"mode_{n + 1}": phi[:, n] / scale[n] for n in range(6)}})
    freqs = pd.DataFrame(
        {"mode": np.arange(1, 7), "frequency": beam.frequency, "damping_ratio": 0.0, "modal_mass": modal_mass}
    )
    shapes.to_csv(tmp_path / "shapes.csv", index=False)
    freqs.to_csv(tmp_path / "freqs.csv", index=False)
    imported = load_modal_file({"shapes": "shapes.csv", "frequencies": "freqs.csv"}, tmp_path)
    np.testing.assert_allclose(imported.shape_at(0, x), phi, atol=1e-10)
    a = bridgevbi.simulate(
        _scenario(
            {
                "modal_file": {
                    "shapes": str(tmp_path / "shapes.csv"),
                    "frequencies": str(tmp_path / "freqs.csv"),
                }
            },
            recovery="modal_sum",
        )
    )
    b = bridgevbi.simulate(
        _scenario(
            {"spans": [L], "flexural_rigidity": EI, "mass_per_length": M, "modes": 6}, recovery="modal_sum"
        )
    )
    peak = np.abs(b.displacement.values).max()
    assert np.abs(a.displacement.values - b.displacement.values).max() < 2e-4 * peak
    assert a.attrs["recovery_bending_moment"] == "unavailable"


@pytest.mark.parametrize(
    "mutate, key, match",
    [
        (lambda d: d.update(x=d["x"][::-1]), "x", "sorted"),
        (lambda d: d["x"].__setitem__(3, d["x"][2]), "x", "duplicate"),
        (lambda d: d.update(frequency=-d["frequency"]), "frequency", "positive"),
        (lambda d: d["mode_shape"].__setitem__((0, 2, 1), np.nan), "mode_shape", "finite"),
        (lambda d: d.update(mode_shape=d["mode_shape"][:, :-1]), "mode_shape", "expected shape"),
    ],
)
def test_modal_validation_errors(mutate, key, match):
    beam = beam_modal_model([L], EI, M, n_modes=3, influence_lines=False)
    d = {"x": beam.x.copy(), "frequency": beam.frequency.copy(), "mode_shape": beam.mode_shape.copy()}
    mutate(d)
    with pytest.raises(ScenarioError, match=match) as err:
        validate_modal_arrays(**d, key="modal_file")
    assert err.value.key.endswith(key)


def test_missing_modal_file_is_a_clear_error(tmp_path):
    with pytest.raises(ScenarioError, match="file not found"):
        bridgevbi.simulate(_scenario({"modal_file": str(tmp_path / "none.nc")}))


def test_dataset_round_trip_in_memory():
    beam = beam_modal_model([10.0, 12.0], EI, M, n_modes=4)
    back = from_dataset(beam.to_dataset())
    np.testing.assert_array_equal(back.mode_shape, beam.mode_shape)
    np.testing.assert_array_equal(back.influence["bending_moment"], beam.influence["bending_moment"])


def test_moment_convergence_mode_acceleration_vs_modal_sum():
    """Midspan moment under a moving force (α = 0.05) vs Frýba's series for M = EI w''
    with 4000 terms (series tail ≈ 1e-4 of PL/4).  The plain modal sum converges slowly
    (measured peak errors 6.8 %, 1.3 %, 0.15 % with 3, 10, 30 modes); the mode-acceleration
    recovery is exact in its static part and within 0.1 % with 3 modes (measured 0.05 %).
    The beam mesh is refined (0.1 m elements) so that 30 FE modes are themselves accurate."""
    f1 = np.pi / (2 * L**2) * np.sqrt(EI / M)
    v = 0.05 * 2 * f1 * L
    peak = {}
    for recovery in ("modal_sum", "mode_acceleration"):
        for n in (3, 10, 30):
            sc = _scenario(
                {
                    "spans": [L],
                    "flexural_rigidity": EI,
                    "mass_per_length": M,
                    "modes": n,
                    "element_length": 0.1,
                },
                recovery=recovery,
            )
            sc["vehicles"][0]["speed"] = v
            sc["solver"]["time_step"] = L / v / 4000
            sc["output"]["stations"] = [10.0]
            ds = bridgevbi.simulate(sc)
            peak[recovery, n] = ds.bending_moment.max().item()
    t = np.linspace(0, L / v, 4001)
    ref = fryba_moving_force_displacement(
        L / 2, t, L, EI, M, v, 1e5, n_terms=4000, response="bending_moment"
    ).max()
    rel = {k: abs(val - ref) / ref for k, val in peak.items()}
    assert rel["modal_sum", 3] > 3e-2 and rel["modal_sum", 10] > 5e-3, rel
    assert rel["modal_sum", 3] > rel["modal_sum", 10] > rel["modal_sum", 30], rel
    assert rel["mode_acceleration", 3] < rel["modal_sum", 30], rel
    for n in (3, 10, 30):
        assert rel["mode_acceleration", n] < 1e-3, rel


def test_string_variables_are_not_truncated_on_writing(tmp_path):
    """Concatenating files whose string variables have different widths and writing the
    result keeps every string whole (xarray keeps the first file's '<U4' encoding)."""
    import xarray as xr

    a = xr.Dataset({"name": ("sample", np.array(["ss20"]))})
    b = xr.Dataset({"name": ("sample", np.array(["girder3x40"]))})
    pa, pb = write_netcdf_atomic(a, tmp_path / "a.nc"), write_netcdf_atomic(b, tmp_path / "b.nc")
    both = xr.concat([xr.open_dataset(pa), xr.open_dataset(pb)], dim="sample")
    out = write_netcdf_atomic(both, tmp_path / "both.nc")
    assert list(xr.open_dataset(out)["name"].values) == ["ss20", "girder3x40"]
