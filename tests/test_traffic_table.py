"""Traffic table: exact Parquet/CSV round trips, atomic writes, validation, and engine
vehicles that reproduce every row (checked against the engine's own vehicle builder)."""

import json
import math

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from bridgevbi import ScenarioError
from bridgevbi.traffic import sampler
from bridgevbi.traffic.table import (
    COLUMNS,
    make_table,
    read_frame,
    read_table,
    validate_table,
    write_frame,
    write_table,
)
from bridgevbi.traffic.vehicles import table_to_vehicles
from bridgevbi.vehicles.database import (
    build_vehicle,
    load_vehicle_database,
    vehicle_from_database,
)

DB = load_vehicle_database()


def awkward_table():
    """Floats that a decimal writer would not give back exactly, a single-axle row,
    both directions and non-trivial attrs."""
    loads = [[1 / 3, 2 / 3 + 1e-13], [0.1 + 0.2], [1e-300 * 1e300, 123456.789012345678, 5e-5]]
    return make_table(
        {
            "vehicle_id": [7, 3, 11],
            "lane": [0, 1, 0],
            "direction": [1, -1, 1],
            "model": ["M1", "moving_force", "M2"],
            "gross_weight_kN": [math.fsum(v) for v in loads],
            "axle_loads_kN": loads,
            "axle_spacings_m": [[3.7500000000000004], [], [math.pi, math.e]],
            "speed_mps": [60 / 3.6, 1e-3, 33.3],
            "entry_time_s": [0.0, 1 / 7, 1e9 + 0.1],
            "position_m": [-0.0, 40.0 + 1 / 7 * 1e-3, -3.33e10],
        },
        attrs={"source": "test", "nested": {"a": [1, 2.5, None]}, "bridge_length_m": 40.0},
    )


@pytest.mark.parametrize("suffix", ["parquet", "csv"])
def test_round_trip_is_exact(tmp_path, suffix):
    df = awkward_table()
    path = write_table(df, tmp_path / f"t.{suffix}")
    back = read_table(path)
    pd.testing.assert_frame_equal(back, df, check_exact=True)
    assert list(back.columns) == list(COLUMNS)
    assert back.attrs == df.attrs
    for a, b in zip(back.axle_loads_kN, df.axle_loads_kN):
        assert type(a) is list and all(type(x) is float for x in a)
        assert [x.hex() for x in a] == [x.hex() for x in b]  # bit for bit
    # a sampled table too, with extra columns
    s = sampler.sample_traffic(
        {"n_vehicles": 300, "lanes": [{"lane": 0}, {"lane": 1, "direction": -1}]}, seed=2
    )
    s["event_id"] = np.arange(len(s)) // 10
    s["flag"] = s.lane == 1
    s["note"] = [f"n{i}" for i in range(len(s))]
    back = read_frame(write_frame(s, tmp_path / f"s.{suffix}"))
    pd.testing.assert_frame_equal(back, s, check_exact=True)
    assert back.attrs == json.loads(json.dumps(s.attrs))


def test_file_metadata_states_units(tmp_path):
    path = write_table(awkward_table(), tmp_path / "t.parquet")
    schema = pq.read_schema(path)
    meta = json.loads(schema.metadata[b"bridgevbi"])
    assert meta["units"]["gross_weight_kN"] == "kN" and meta["units"]["speed_mps"] == "m/s"
    assert schema.field("axle_spacings_m").metadata[b"unit"] == b"m"
    field_type = schema.field("axle_loads_kN").type
    assert pa.types.is_list(field_type) and field_type.value_type == pa.float64()
    first = tmp_path / "t.csv"
    write_table(awkward_table(), first)
    line = first.read_text().splitlines()[0]
    assert line.startswith("# bridgevbi: ") and json.loads(line[13:])["units"]["entry_time_s"] == "s"


def test_writes_are_atomic(tmp_path, monkeypatch):
    path = tmp_path / "t.parquet"
    write_table(awkward_table(), path)
    before = path.read_bytes()

    def boom(*args, **kwargs):
        raise OSError("disk full")

    monkeypatch.setattr(pq, "write_table", boom)
    with pytest.raises(OSError):
        write_table(awkward_table(), path)
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["t.parquet"]
    bad = awkward_table()
    bad.attrs["x"] = object()
    with pytest.raises(ScenarioError, match="attrs"):
        write_table(bad, tmp_path / "u.csv")
    assert not (tmp_path / "u.csv").exists()


def test_validation_names_row_and_column(tmp_path):
    df = awkward_table()
    cases = [
        ("direction", 0, "table[0].direction"),
        ("speed_mps", -1.0, "table[0].speed_mps"),
        ("gross_weight_kN", 5.0, "table[0].gross_weight_kN"),
        ("axle_spacings_m", [1.0, 2.0], "table[0].axle_spacings_m"),
        ("axle_loads_kN", [1.0, -1.0], "table[0].axle_loads_kN"),
    ]
    for col, value, key in cases:
        bad = df.copy()
        bad.at[0, col] = value
        with pytest.raises(ScenarioError) as exc:
            validate_table(bad)
        assert exc.value.key == key
    with pytest.raises(ScenarioError, match="missing columns"):
        validate_table(df.drop(columns="lane"))
    dup = df.copy()
    dup.loc[1, "vehicle_id"] = 7
    with pytest.raises(ScenarioError, match="duplicate"):
        validate_table(dup)
    with pytest.raises(ScenarioError, match=r"parquet or \.csv"):
        write_table(df, tmp_path / "t.xlsx")
    with pytest.raises(ScenarioError, match="not found"):
        read_table(tmp_path / "missing.parquet")
    (tmp_path / "broken.csv").write_text("vehicle_id,lane\n1,x\n")
    with pytest.raises(ScenarioError, match="line 2"):
        read_frame(tmp_path / "broken.csv")


def model_spacings(model):
    off = model.contact_offset
    return -np.diff(off)


def test_vehicles_reproduce_every_row_exactly():
    """Each table row, built through the engine's build_vehicle, has the row's axle loads
    [N], spacings and gross weight to 1e-9, and the weight-scaled vehicle equals the
    database's own gross_weight override (same matrices)."""
    cfg = {
        "n_vehicles": 60,
        "weight": {"model": "tvdum_table2", "min_factor": 1.2, "max": 900.0},
        "lanes": [
            {"lane": 0},
            {"lane": 1, "direction": -1, "classes": {"M7": 1, "DIVINE_steel": 1}},
            # light vehicles under the default per-class weights
            {"lane": 2, "classes": {"car": 1, "van": 1}, "weight": {}},
        ],
        "bridge_length": 30.0,
    }
    df = sampler.sample_traffic(cfg, seed=31)
    # include the extremes of the weight range
    assert df.gross_weight_kN.min() < 100.0
    vehicles = table_to_vehicles(df, time_origin=2.5)
    for i, (row, spec) in enumerate(zip(df.itertuples(), vehicles)):
        model = build_vehicle(spec, f"vehicles[{i}]")
        np.testing.assert_allclose(model.static_contact_force / 1e3, row.axle_loads_kN, rtol=1e-9)
        np.testing.assert_allclose(model_spacings(model), row.axle_spacings_m, rtol=1e-9)
        assert model.gross_weight / 1e3 == pytest.approx(row.gross_weight_kN, rel=1e-9)
        assert spec["position"] == pytest.approx(
            row.position_m + row.direction * row.speed_mps * 2.5, rel=1e-12
        )
        assert (spec["speed"], spec["direction"], spec["lane"], spec["model"]) == (
            row.speed_mps,
            row.direction,
            row.lane,
            row.model,
        )
        ref = vehicle_from_database(row.model, {"gross_weight": 1e3 * row.gross_weight_kN})
        for name in ("mass", "stiffness", "damping"):
            np.testing.assert_allclose(
                getattr(model, name),
                getattr(ref, name),
                rtol=1e-9,
                atol=1e-9 * np.abs(getattr(ref, name)).max(),
            )


def test_changed_spacings_keep_the_kingpin_ahead_of_the_last_tractor_axle():
    p = DB["M5"]["parameters"]  # 2-axle tractor, kingpin 0.6 m ahead of axle 2
    loads = [60.0, 110.0, 85.0, 85.0]
    row = make_table(
        {
            "vehicle_id": [0],
            "lane": [0],
            "direction": [1],
            "model": ["M5"],
            "gross_weight_kN": [sum(loads)],
            "axle_loads_kN": [loads],
            "axle_spacings_m": [[4.1, 7.9, 1.36]],
            "speed_mps": [20.0],
            "entry_time_s": [0.0],
            "position_m": [0.0],
        }
    )
    spec = table_to_vehicles(row)[0]
    lead = p["axle_spacings"][0] - p["kingpin_position"]
    assert spec["parameters"]["kingpin_position"] == pytest.approx(4.1 - lead, rel=1e-15)
    assert spec["parameters"]["tractor_body_mass"] == pytest.approx(
        p["tractor_body_mass"] * sum(loads) * 1e3 / sum(p["axle_loads"]), rel=1e-15
    )
    model = build_vehicle(spec, "vehicles[0]")
    np.testing.assert_allclose(model_spacings(model), [4.1, 7.9, 1.36], rtol=1e-12)
    np.testing.assert_allclose(model.static_contact_force, np.array(loads) * 1e3, rtol=1e-12)


def test_unrepresentable_rows_and_unknown_models_are_reported():
    base = {
        "vehicle_id": [0],
        "lane": [0],
        "direction": [1],
        "speed_mps": [20.0],
        "entry_time_s": [0.0],
        "position_m": [0.0],
    }
    light = make_table(
        {
            **base,
            "model": ["M2"],
            "gross_weight_kN": [6.0],
            "axle_loads_kN": [[2.0, 2.0, 2.0]],
            "axle_spacings_m": [[3.75, 1.3]],
        }
    )
    with pytest.raises(ScenarioError, match="axle's own weight") as exc:
        table_to_vehicles(light)
    assert exc.value.key == "table[0].axle_loads_kN"
    unknown = make_table(
        {
            **base,
            "model": ["M9"],
            "gross_weight_kN": [100.0],
            "axle_loads_kN": [[50.0, 50.0]],
            "axle_spacings_m": [[3.0]],
        }
    )
    with pytest.raises(ScenarioError, match="unknown database id") as exc:
        table_to_vehicles(unknown)
    assert exc.value.key == "table[0].model"
