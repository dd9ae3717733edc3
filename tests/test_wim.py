"""Weigh-in-motion import: mapping to database models, bad rows with line numbers, skip mode."""

import json
import logging
import warnings
from pathlib import Path

import numpy as np
import pytest

import bridgevbi
from bridgevbi import ScenarioError
from bridgevbi.cli import main
from bridgevbi.study.pipeline import (
    design_stage,
    events_stage,
    modal_stage,
    traffic_stage,
)
from bridgevbi.study.summary import summary_variables
from bridgevbi.traffic.table import read_frame, read_table, validate_table
from bridgevbi.traffic.vehicles import table_to_vehicles
from bridgevbi.traffic.wim import read_wim_csv
from bridgevbi.vehicles.database import build_vehicle

HEADER = "timestamp,lane,direction,speed,axle_spacings,axle_loads,site\n"

# each row is near one model's spacings (database: M1 3.75 | M2 3.75;1.3 | M4 3.6;9.9 |
# M3 1.9;4.5;1.35 | M5 3.75;8.6;1.3 | M6 3.6;6.8;1.31;1.31 | M7 3.3;1.3;6.8;1.31;1.31)
GOOD = [
    ("2024-05-01T08:00:10", 0, 1, 72.0, "3.9", "30;70", "M1"),
    ("2024-05-01T08:00:00", 0, 1, 54.0, "3.6;1.35", "40;50;45", "M2"),
    ("2024-05-01T08:00:05", 1, -1, 90.0, "3.4;10.5", "60;100;95", "M4"),
    ("2024-05-01T08:00:20.5", 1, -1, 80.0, "2.0;4.7;1.3", "60;60;85;85", "M3"),
    ("2024-05-01T08:00:30", 0, 1, 80.0, "3.9;8.0;1.25", "60;105;85;85", "M5"),
    ("2024-05-01T08:00:40", 0, 1, 80.0, "3.5;7.2;1.3;1.3", "62;108;72;72;72", "M6"),
    ("2024-05-01T08:00:50", 1, -1, 80.0, "3.2;1.4;6.5;1.3;1.3", "62;62;110;73;73;73", "M7"),
]


def write(tmp_path, rows, header=HEADER, name="wim.csv"):
    text = header + "".join(",".join(str(v) for v in r) + "\n" for r in rows)
    path = tmp_path / name
    path.write_text(text)
    return path


def test_rows_map_to_the_nearest_model_and_keep_their_measurements(tmp_path):
    path = write(tmp_path, [r[:6] + ("A",) for r in GOOD])
    table, report = read_wim_csv(path, speed_unit="km/h", bridge_length=40.0)
    validate_table(table)
    assert report["rows"] == 7 and report["vehicles"] == 7 and report["bad_rows"] == []
    assert report["ignored_columns"] == ["site"] and report["time_origin"] == "2024-05-01T08:00:00"
    by_time = sorted(GOOD, key=lambda r: r[0])
    assert list(table.model) == [r[6] for r in by_time]
    for row, src in zip(table.itertuples(), by_time):
        loads = [float(x) for x in src[5].split(";")]
        assert row.axle_loads_kN == loads
        assert row.axle_spacings_m == [float(x) for x in src[4].split(";")]
        assert row.gross_weight_kN == pytest.approx(sum(loads), rel=1e-15)
        assert row.speed_mps == pytest.approx(src[3] / 3.6, rel=1e-15)
        assert (row.lane, row.direction) == (src[1], src[2])
        t = row.entry_time_s
        assert row.position_m == pytest.approx(
            -row.speed_mps * t if row.direction > 0 else 40 + row.speed_mps * t
        )
    np.testing.assert_allclose(table.entry_time_s, [0, 5, 10, 20.5, 30, 40, 50])
    assert report["models"] == {m: 1 for m in ["M1", "M2", "M3", "M4", "M5", "M6", "M7"]}
    # the misfit is the RMS distance to the chosen model's spacings
    assert report["spacing_misfit_m"][0] == pytest.approx(np.sqrt(((0.15) ** 2 + 0.05**2) / 2))
    # engine vehicles carry the measured loads and spacings
    for i, (row, spec) in enumerate(zip(table.itertuples(), table_to_vehicles(table))):
        model = build_vehicle(spec, f"vehicles[{i}]")
        np.testing.assert_allclose(model.static_contact_force, np.array(row.axle_loads_kN) * 1e3, rtol=1e-9)
        np.testing.assert_allclose(-np.diff(model.contact_offset), row.axle_spacings_m, rtol=1e-9)


def test_speed_in_metres_per_second_and_time_zones(tmp_path):
    rows = [
        ("2024-05-01T08:00:00+08:00", 0, 1, 20.0, "3.75", "30;80"),
        ("2024-05-01T00:00:02Z", 0, 1, 22.0, "3.75", "30;80"),
    ]
    table, report = read_wim_csv(write(tmp_path, rows, header=HEADER.replace(",site", "")))
    np.testing.assert_allclose(table.entry_time_s, [0.0, 2.0])
    np.testing.assert_allclose(table.speed_mps, [20.0, 22.0])
    assert report["speed_unit"] == "m/s"


BAD = [
    ("2024-05-01T08:01:00", 0, 1, 80.0, "3.75", "30;70"),  # line 2: good
    ("yesterday", 0, 1, 80.0, "3.75", "30;70"),  # line 3
    ("2024-05-01T08:01:02", 0, 2, 80.0, "3.75", "30;70"),  # line 4
    ("2024-05-01T08:01:03", 0, 1, -5.0, "3.75", "30;70"),  # line 5
    ("2024-05-01T08:01:04", 0, 1, 80.0, "3.75;1.3", "30;70"),  # line 6
    ("2024-05-01T08:01:05", 0, 1, 80.0, "1;1;1;1;1;1", "9;9;9;9;9;9;9"),  # line 7: 7 axles
    ("2024-05-01T08:01:06", 0, 1, 80.0, "3750", "30;70"),  # line 8: millimetres
    ("2024-05-01T08:01:07", 0, 1, 80.0, "3.75;1.3", "1;1;1"),  # line 9: lighter than its axles
    ("2024-05-01T08:01:08", 0, 1, 80.0, "3.75", "30;x"),  # line 10
    ("2024-05-01T08:01:09", 0, 1, 80.0, "3.75", "30;70"),  # line 11: good
]
EXPECTED = {
    3: "timestamp",
    4: "direction",
    5: "speed",
    6: "axle_spacings",
    7: "7 axles",
    8: "plausible",
    9: "carry",
    10: "axle_loads",
}


def test_bad_rows_raise_with_line_numbers(tmp_path):
    path = write(tmp_path, BAD, header=HEADER.replace(",site", ""))
    with pytest.raises(ScenarioError) as exc:
        read_wim_csv(path, speed_unit="km/h")
    msg = str(exc.value)
    assert "8 bad row(s)" in msg
    for line, word in EXPECTED.items():
        assert f"line {line}: " in msg
        part = msg.split(f"line {line}: ")[1].split("; line")[0]
        assert word in part, (line, part)
    assert "line 2:" not in msg and "line 11:" not in msg


def test_skip_mode_keeps_the_good_rows_and_reports_the_rest(tmp_path):
    path = write(tmp_path, BAD, header=HEADER.replace(",site", ""))
    table, report = read_wim_csv(path, bad_rows="skip", speed_unit="km/h")
    assert len(table) == 2 and report["vehicles"] == 2 and report["rows"] == 10
    assert [b["line"] for b in report["bad_rows"]] == sorted(EXPECTED)
    assert report["skipped"] == 8
    np.testing.assert_allclose(table.entry_time_s, [0.0, 9.0])


def test_file_level_errors(tmp_path):
    with pytest.raises(ScenarioError, match="missing columns"):
        read_wim_csv(write(tmp_path, [], header="timestamp,lane,speed\n"))
    with pytest.raises(ScenarioError, match="not found"):
        read_wim_csv(tmp_path / "nope.csv")
    with pytest.raises(ScenarioError, match="bad_rows"):
        read_wim_csv(write(tmp_path, GOOD), bad_rows="ignore")
    with pytest.raises(ScenarioError, match="speed_unit"):
        read_wim_csv(write(tmp_path, GOOD), speed_unit="mph")
    with pytest.raises(ScenarioError, match="models"):
        read_wim_csv(write(tmp_path, GOOD), models=["M1", "bus"])
    mixed = [
        ("2024-05-01T08:00:00", 0, 1, 20.0, "3.75", "30;80"),
        ("2024-05-01T08:00:02+01:00", 0, 1, 20.0, "3.75", "30;80"),
    ]
    with pytest.raises(ScenarioError, match="line 3: timestamp"):
        read_wim_csv(write(tmp_path, mixed, header=HEADER.replace(",site", "")))


@pytest.mark.filterwarnings("ignore:.*axle spacings worse than")
def test_candidate_models_restrict_the_mapping(tmp_path):
    path = write(tmp_path, [GOOD[1][:6] + ("A",)])
    table, _ = read_wim_csv(path, models=["M4"], speed_unit="km/h")
    assert list(table.model) == ["M4"]


# ------------------------------------------------------------------ light vehicles, misfits

LIGHT = [
    ("2024-05-01T08:00:00", 0, 1, 20.0, "2.65", "8.1;7.2"),  # car: 15.3 kN, 2.65 m
    ("2024-05-01T08:00:02", 0, 1, 20.0, "3.60", "14.0;18.5"),  # van: 32.5 kN, 3.6 m
    ("2024-05-01T08:00:04", 0, 1, 20.0, "3.60", "35.0;80.0"),  # 115 kN at 3.6 m: a truck (M1), not a van
    ("2024-05-01T08:00:06", 0, 1, 20.0, "3.75", "7.9;7.4"),  # 15.3 kN at 3.75 m: a light vehicle, not M1
]


@pytest.mark.filterwarnings("ignore:.*axle spacings worse than")
def test_cars_and_vans_are_matched_by_wheelbase_and_weight(tmp_path):
    """Two-axle light vehicles are no longer bad rows (M1's axles alone weigh 11.8 kN, more
    than a car), and a two-axle record goes to the class whose weight range holds it
    (0.8 tare - 1.3 legal: car 10.2-23.0 kN, van 19.6-62.1 kN, M1 54.9-229.6 kN), the
    wheelbase deciding among those."""
    table, report = read_wim_csv(write(tmp_path, LIGHT, header=HEADER.replace(",site", "")))
    assert list(table.model) == ["car", "van", "M1", "car"]
    assert report["bad_rows"] == [] and report["weight_outside_class"] == []
    legal = {"car": 1800 * 9.81e-3, "van": 4870 * 9.81e-3, "M1": 18000 * 9.81e-3}  # [kN], typed in
    np.testing.assert_allclose(
        table.loaded_fraction,
        [15.3 / legal["car"], 32.5 / legal["van"], 115.0 / legal["M1"], 15.3 / legal["car"]],
        rtol=1e-12,
    )
    # the engine builds them with the measured loads
    for i, spec in enumerate(table_to_vehicles(table)):
        model = build_vehicle(spec, f"vehicles[{i}]")
        np.testing.assert_allclose(
            model.static_contact_force, np.array(table.axle_loads_kN[i]) * 1e3, rtol=1e-9
        )
    # restricted to the TVDUM classes, the light records are rejected as before
    with pytest.raises(ScenarioError, match="carry"):
        read_wim_csv(
            write(tmp_path, LIGHT, header=HEADER.replace(",site", "")),
            models=["M1", "M2", "M3", "M4", "M5", "M6", "M7"],
        )


def test_a_bad_geometric_fit_is_flagged(tmp_path):
    """A three-axle record with its tandem in front (1.3; 5.0 m) fits M2 (3.75; 1.3 m) with
    an RMS misfit sqrt((2.45^2 + 3.7^2)/2) = 3.14 m: it is matched, but warned about, listed
    and kept in the table's spacing_misfit_m column; a good fit (0.25 m) is not."""
    rows = [
        ("2024-05-01T08:00:00", 0, 1, 20.0, "1.30;5.00", "40;45;45"),
        ("2024-05-01T08:00:05", 0, 1, 20.0, "3.50;1.30", "40;50;45"),
    ]
    path = write(tmp_path, rows, header=HEADER.replace(",site", ""))
    with pytest.warns(UserWarning, match="1 record"):
        table, report = read_wim_csv(path)
    expected = np.sqrt((2.45**2 + 3.7**2) / 2)
    assert report["misfits"] == [{"line": 2, "model": "M2", "misfit_m": pytest.approx(expected, rel=1e-12)}]
    np.testing.assert_allclose(table.spacing_misfit_m, [expected, 0.25 / np.sqrt(2)], rtol=1e-12)
    assert table.attrs["wim_report"]["misfit_lines"] == [2]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        _, quiet = read_wim_csv(path, misfit_warning_m=4.0)
    assert quiet["misfits"] == []


def test_the_skip_hint_names_the_callers_option(tmp_path, capsys):
    path = write(tmp_path, BAD, header=HEADER.replace(",site", ""))
    with pytest.raises(ScenarioError, match=r"\(--skip-bad-rows leaves them out\)"):
        read_wim_csv(path, speed_unit="km/h", skip_hint="--skip-bad-rows")
    assert main(["wim", str(path), "-o", str(tmp_path / "t.parquet"), "--speed-unit", "km/h"]) == 2
    err = capsys.readouterr().err
    assert "--skip-bad-rows leaves them out" in err and "bad_rows='skip'" not in err


# ------------------------------------------------------------------ a WIM stream in a study

WIM_FILE = Path(__file__).parent / "data" / "wim_small.csv"


def test_wim_stream_through_the_traffic_events_and_design_stages(tmp_path):
    """tests/data/wim_small.csv (16 records over 52 s, two lanes, cars to six-axle trucks,
    one unreadable speed on line 10, one tandem-first three-axle truck on line 13) as a study
    stream: the traffic stage reads it (skipping line 10 and logging it and the misfit), the
    events stage cuts presence events on a 15 m span, the design gives every sample
    traffic_seed -1 and the min/mean loaded fraction of its vehicles."""
    entry = {"wim": WIM_FILE.name, "bad_rows": "skip", "speed_unit": "km/h"}
    with pytest.raises(ScenarioError) as err:
        traffic_stage(
            {},
            1,
            0,
            1,
            tmp_path / "t.parquet",
            wim={**entry, "bad_rows": "error"},
            stream="measured",
            base_dir=WIM_FILE.parent,
        )
    assert (
        err.value.key == "traffic[measured].wim" and "traffic[measured].bad_rows: skip" in err.value.message
    )
    logger = logging.getLogger("bridgevbi.study")
    records = []
    handler = logging.Handler()
    handler.emit = records.append
    logger.addHandler(handler)
    logger.setLevel(logging.INFO)
    try:
        traffic_stage(
            {}, 1, 0, 1, tmp_path / "t.parquet", wim=entry, stream="measured", base_dir=WIM_FILE.parent
        )
    finally:
        logger.removeHandler(handler)
    messages = [r.getMessage() for r in records]
    assert any("line 10 skipped" in m for m in messages) and any(
        "line 13" in m and "M2" in m for m in messages
    )
    table = read_table(tmp_path / "t.parquet")
    assert len(table) == 15 and set(table.lane) == {0, 1}
    assert {"car", "van", "M1", "M7"} <= set(table.model)
    assert table.attrs["wim_report"]["skipped"] == 1
    modal_stage(
        {"name": "span15", "spans": [15.0], "flexural_rigidity": 8e9, "mass_per_length": 8e3, "modes": 2},
        tmp_path / "m.nc",
    )
    events_stage(
        tmp_path / "t.parquet",
        tmp_path / "m.nc",
        tmp_path / "e.parquet",
        tmp_path / "s.csv",
        lead_in_length=20.0,
        stream="measured",
    )
    vehicles, summary = read_frame(tmp_path / "e.parquet"), read_frame(tmp_path / "s.csv")
    assert summary.n_vehicles.sum() == 15 and "loaded_fraction" in vehicles
    config = {
        "seed": 1,
        "events_per_bridge": 100,
        "road_classes": ["A"],
        "lead_in_length": 20.0,
        "keep_histories": 0,
        "solver": {"method": "coupled", "time_step": 0.01},
        "bridges": [{"name": "span15", "modes": 2}],
        "traffic": [{"name": "measured", **entry}],
    }
    design_stage(
        config,
        {("span15", "measured"): tmp_path / "e.parquet"},
        {("span15", "measured"): tmp_path / "s.csv"},
        {"span15": tmp_path / "m.nc"},
        tmp_path / "design.json",
    )
    design = json.loads((tmp_path / "design.json").read_text())
    assert len(design["metadata"]) == len(summary)
    for meta in design["metadata"]:
        f = vehicles[vehicles.event_id == meta["event_id"]].loaded_fraction.to_numpy()
        assert meta["traffic_seed"] == -1
        assert meta["min_loaded_fraction"] == pytest.approx(f.min(), rel=1e-12)
        assert meta["mean_loaded_fraction"] == pytest.approx(f.mean(), rel=1e-12)
    # the samples file says what the fractions are
    ds = bridgevbi_event()
    variables, _ = summary_variables(
        ds,
        {
            k: design["metadata"][0][k]
            for k in ("min_loaded_fraction", "mean_loaded_fraction", "traffic_seed")
        },
    )
    assert variables["min_loaded_fraction"][2]["units"] == "1"
    assert "legal" in variables["mean_loaded_fraction"][2]["long_name"]
    assert "WIM" in variables["traffic_seed"][2]["long_name"]


def bridgevbi_event():
    return bridgevbi.simulate(
        {
            "bridge": {"spans": [15.0], "flexural_rigidity": 8e9, "mass_per_length": 8e3, "modes": 2},
            "vehicles": [
                {"model": "moving_force", "parameters": {"load": 1e4}, "speed": 20.0, "position": -1.0}
            ],
            "road": {"roughness": "none", "approach_length": 5.0},
        }
    )
