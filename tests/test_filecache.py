"""The one file cache (bridgevbi.filecache): a file is read once while unchanged, read again
when edited (modification time or size), its arrays shared read-only; a missing file is an
OSError, which the engine's readers turn into their usual ScenarioError."""

import os
from dataclasses import dataclass

import numpy as np
import pytest
import xarray as xr

from bridgevbi.bridge.beam import beam_modal_model
from bridgevbi.bridge.build import _cached_beam, _modal_netcdf, build_bridge
from bridgevbi.errors import ScenarioError
from bridgevbi.filecache import file_cached, freeze
from bridgevbi.io import write_netcdf_atomic
from bridgevbi.road.features import _read_profile_csv, feature_elevation
from bridgevbi.road.stored import _parse_stored_roughness, read_realizations
from bridgevbi.vehicles.database import load_vehicle_database, vehicle_from_database


@dataclass(frozen=True)
class _Record:
    values: np.ndarray


def _counting_reader():
    calls = []

    @file_cached(maxsize=4)
    def read(path, scale=1.0):
        calls.append(path)
        with open(path) as fh:
            v = np.array([float(t) for t in fh.read().split()]) * scale
        return v, {"twice": 2 * v}, [_Record(v + 1)]

    return read, calls


def test_same_file_read_once_edited_file_read_again(tmp_path):
    path = tmp_path / "values.txt"
    path.write_text("1 2 3")
    read, calls = _counting_reader()
    first = read(path)
    assert read(str(path)) is first and len(calls) == 1  # str or Path: one key
    assert read(path, 2.0) is not first and len(calls) == 2  # extra arguments are keyed too
    path.write_text("1 2 3 4")  # size changes
    np.testing.assert_array_equal(read(path)[0], [1, 2, 3, 4])
    path.write_text("5 6 7 8")  # same size: the mtime tells
    st = path.stat()
    os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns + 10**9))
    np.testing.assert_array_equal(read(path)[0], [5, 6, 7, 8])
    assert len(calls) == 4 and read.cache_info().hits == 1
    read.cache_clear()
    read(path)
    assert len(calls) == 5


def test_cached_arrays_are_read_only(tmp_path):
    path = tmp_path / "values.txt"
    path.write_text("1 2 3")
    read, _ = _counting_reader()
    v, d, (rec,) = read(path)
    for arr in (v, d["twice"], rec.values):
        assert not arr.flags.writeable
        with pytest.raises(ValueError, match="read-only"):
            arr[0] = 0.0
    mine = v.copy()  # a caller that changes one takes a copy
    mine[0] = 0.0
    assert read(path)[0][0] == 1.0
    assert freeze(5.0) == 5.0  # values without arrays pass through


def test_missing_file_is_an_oserror_before_the_reader(tmp_path):
    read, calls = _counting_reader()
    with pytest.raises(FileNotFoundError):
        read(tmp_path / "none.txt")
    assert not calls


def test_profile_csv_cached_and_reread_when_edited(tmp_path):
    path = tmp_path / "profile.csv"
    path.write_text("x,elevation\n0,0\n10,0.01\n")
    feature = {"kind": "profile", "file": "profile.csv"}
    x = np.array([0.0, 5.0, 10.0])
    _read_profile_csv.cache_clear()
    np.testing.assert_array_equal(feature_elevation(x, feature, base_dir=tmp_path), [0.0, 0.005, 0.01])
    feature_elevation(x, feature, base_dir=tmp_path)
    assert _read_profile_csv.cache_info().misses == 1 and _read_profile_csv.cache_info().hits == 1
    xp, fp = _read_profile_csv(str(path.resolve()))
    assert not xp.flags.writeable and not fp.flags.writeable
    path.write_text("x,elevation\n0,0\n10,0.02\n")
    np.testing.assert_array_equal(feature_elevation(x, feature, base_dir=tmp_path), [0.0, 0.01, 0.02])
    with pytest.raises(ScenarioError, match="not found") as err:
        feature_elevation(x, {"kind": "profile", "file": "gone.csv"}, key="f", base_dir=tmp_path)
    assert err.value.key == "f.file"


def test_stored_realizations_cached_read_only(tmp_path):
    x = np.arange(0.0, 10.01, 0.5)
    ds = xr.Dataset(
        {"elevation": (("road_class", "realization", "lane", "x"), np.ones((1, 2, 1, x.size), np.float32))},
        coords={"road_class": ["A"], "realization": [0, 1], "lane": [0], "x": x},
    )
    path = write_netcdf_atomic(ds, tmp_path / "surfaces.nc")
    classes, xs, elevation = read_realizations(path)
    assert classes == ["A"]
    assert read_realizations(str(path))[2] is elevation
    assert not xs.flags.writeable and not elevation.flags.writeable
    stored = _parse_stored_roughness(
        {"file": "surfaces.nc", "class": "a", "realization": 1}, "road.roughness", base_dir=tmp_path
    )
    assert stored.elevation.flags.writeable and stored.elevation.dtype == float  # the event's own copy
    with pytest.raises(FileNotFoundError):
        read_realizations(tmp_path / "none.nc")
    with pytest.raises(ScenarioError, match="no such realizations file") as err:
        _parse_stored_roughness(
            {"file": "none.nc", "class": "A", "realization": 0}, "road.roughness", base_dir=tmp_path
        )
    assert err.value.key == "road.roughness.file"


def test_modal_file_and_beam_shared_read_only(tmp_path):
    beam = beam_modal_model([12.0], 2e9, 3000.0, n_modes=2)
    write_netcdf_atomic(beam.to_dataset(), tmp_path / "modal.nc")
    _modal_netcdf.cache_clear()
    a, _ = build_bridge({"modal_file": "modal.nc"}, tmp_path, 1)
    b, _ = build_bridge({"modal_file": "modal.nc", "damping_ratio": 0.02}, tmp_path, 2)
    assert _modal_netcdf.cache_info().misses == 1 and _modal_netcdf.cache_info().hits == 1
    assert not a.mode_shape.flags.writeable and not a.frequency.flags.writeable
    np.testing.assert_array_equal(b.frequency, a.frequency)
    with pytest.raises(ScenarioError, match="file not found") as err:
        build_bridge({"modal_file": "none.nc"}, tmp_path, 1)
    assert err.value.key == "bridge.modal_file"
    spec = {"spans": [12.0], "flexural_rigidity": 2e9, "mass_per_length": 3000.0, "modes": 2}
    c, _ = build_bridge(spec, tmp_path, 1)
    assert _cached_beam.cache_info().currsize >= 1
    assert not c.mode_shape.flags.writeable and not c.x.flags.writeable
    np.testing.assert_array_equal(c.frequency, beam.frequency)


def test_vehicle_database_cached_and_callers_get_copies(tmp_path):
    entries = load_vehicle_database()
    entries["M2"]["parameters"]["axle_loads"][0] = -1.0  # a deep copy: the cache is intact
    assert load_vehicle_database()["M2"]["parameters"]["axle_loads"][0] > 0
    vehicle_from_database("M2")
    with pytest.raises(ScenarioError, match="file not found") as err:
        load_vehicle_database(tmp_path / "none.yaml")
    assert err.value.key == "vehicle_database"
