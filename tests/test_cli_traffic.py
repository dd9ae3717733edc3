"""Command line for traffic: sample -> table -> events; WIM import; errors name the key."""

import pandas as pd
import yaml

from bridgevbi.cli import main
from bridgevbi.traffic.table import read_frame, read_table


def test_traffic_then_events(tmp_path, capsys):
    cfg = tmp_path / "traffic.yaml"
    cfg.write_text(yaml.safe_dump({"method": "monte_carlo"}))
    table_path = tmp_path / "traffic.parquet"
    assert main(["traffic", str(cfg), "-o", str(table_path), "--seed", "3"]) == 0
    table = read_table(table_path)
    assert len(table) == 100 and set(table["model"]) <= {f"M{k}" for k in range(1, 8)}
    events = tmp_path / "events.parquet"
    assert main(["events", str(table_path), "--bridge-length", "40", "-o", str(events)]) == 0
    vehicles = read_frame(events)
    summary = read_frame(tmp_path / "events_summary.csv")
    assert vehicles["event_id"].nunique() == len(summary)
    assert summary["n_vehicles"].sum() == len(table)
    assert "events from 100 vehicles" in capsys.readouterr().out
    platoons = tmp_path / "platoons.parquet"
    assert (
        main(["events", str(table_path), "--bridge-length", "40", "-o", str(platoons), "--platoon", "30"])
        == 0
    )
    summary = read_frame(tmp_path / "platoons_summary.csv")
    assert list(summary["n_vehicles"]) == [30, 30, 30] and set(summary["event_type"]) == {"platoon"}
    capsys.readouterr()
    assert (
        main(["events", str(table_path), "--bridge-length", "40", "-o", str(platoons), "--platoon", "0"]) == 2
    )
    assert "vehicles_per_event" in capsys.readouterr().err


def test_same_seed_same_file(tmp_path):
    cfg = tmp_path / "traffic.yaml"
    cfg.write_text(yaml.safe_dump({"method": "monte_carlo"}))
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    main(["traffic", str(cfg), "-o", str(a), "--seed", "9"])
    main(["traffic", str(cfg), "-o", str(b), "--seed", "9"])
    pd.testing.assert_frame_equal(read_table(a), read_table(b))


def test_bad_traffic_config_names_the_key(tmp_path, capsys):
    cfg = tmp_path / "traffic.yaml"
    cfg.write_text(yaml.safe_dump({"method": "poisson"}))
    assert main(["traffic", str(cfg), "-o", str(tmp_path / "t.parquet")]) == 2
    assert "method" in capsys.readouterr().err
    assert not (tmp_path / "t.parquet").exists()


def test_wim_import(tmp_path, capsys):
    csv = tmp_path / "wim.csv"
    csv.write_text(
        "timestamp,lane,direction,speed,axle_spacings,axle_loads\n"
        "2024-05-01T08:00:00,0,1,20.0,3.6;1.35,40;50;45\n"
        "2024-05-01T08:00:04,0,1,oops,3.9,30;70\n"
    )
    out = tmp_path / "wim.parquet"
    assert main(["wim", str(csv), "-o", str(out)]) == 2
    assert "line 3" in capsys.readouterr().err
    assert main(["wim", str(csv), "-o", str(out), "--skip-bad-rows"]) == 0
    assert len(read_table(out)) == 1
