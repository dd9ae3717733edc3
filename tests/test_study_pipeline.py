"""Stage functions of the study pipeline: the roughness stage's size and seeds, the lanes
of a study, and how a stage reports bad input."""

import pandas as pd
import pytest
import xarray as xr

from bridgevbi import ScenarioError
from bridgevbi.study.pipeline import (
    modal_stage,
    roughness_stage,
    stage_errors,
    study_lanes,
)
from bridgevbi.study.roughness import realizations
from bridgevbi.traffic.table import write_frame

CONFIG = {"seed": 5, "bridges": [{"name": "a", "spans": [12.0]}, {"name": "b", "spans": [15.0]}],
          "traffic": [{"name": "s1", "sampler": {"lanes": [{"lane": 0}, {"lane": 2, "direction": -1}]}},
                      {"name": "s2", "sampler": {}}],
          "road_classes": ["B", "D"], "events_per_bridge": 4, "lead_in_length": 10.0,
          "roughness_realizations": None}


def test_study_lanes():
    assert study_lanes(CONFIG) == 3
    assert study_lanes({"traffic": [{"name": "x", "sampler": {}}]}) == 1


def test_roughness_stage_one_realization_per_event(tmp_path):
    """Streams with 7 and 2 events and at most 4 per stream: 4 + 2 = 6 realizations per
    class, 3 lanes, over the 15 m deck, 10 m approaches and 30 m beyond; the same numbers
    as realizations() for bridge number 1."""
    modal_stage({"name": "b", "spans": [15.0], "flexural_rigidity": 8e9, "mass_per_length": 8e3, "modes": 2},
                tmp_path / "b.nc")
    summaries = []
    for name, n in (("s1", 7), ("s2", 2)):
        path = tmp_path / f"{name}_summary.csv"
        write_frame(pd.DataFrame({"event_id": range(n)}), path)
        summaries.append(path)
    roughness_stage(CONFIG, "b", tmp_path / "b.nc", tmp_path / "r.nc", summaries=summaries)
    ds = xr.load_dataset(tmp_path / "r.nc")
    assert dict(ds.elevation.sizes)["realization"] == 6 and ds.sizes["lane"] == 3
    assert list(ds.road_class.values) == ["B", "D"]
    assert ds.x.values[0] <= -40.0 and ds.x.values[-1] >= 55.0
    ref = realizations(5, 1, ["B", "D"], 6, 3, -40.0, 55.0)
    xr.testing.assert_equal(ds.elevation, ref.elevation)
    fixed = {**CONFIG, "roughness_realizations": 2}
    roughness_stage(fixed, "b", tmp_path / "b.nc", tmp_path / "r2.nc", summaries=summaries)
    assert xr.load_dataset(tmp_path / "r2.nc").sizes["realization"] == 2
    with pytest.raises(ScenarioError, match="no bridge named"):
        roughness_stage(CONFIG, "c", tmp_path / "b.nc", tmp_path / "r3.nc")


def test_stage_errors_is_one_line_for_bad_input_and_a_traceback_for_bugs(tmp_path, capsys):
    log = tmp_path / "stage.log"
    with pytest.raises(SystemExit) as exit_:
        with stage_errors(log):
            raise ScenarioError("bridges[0].spans", "expected span lengths [m]")
    assert exit_.value.code == 1
    line = "error: bridges[0].spans: expected span lengths [m]"
    assert log.read_text().strip() == line and capsys.readouterr().err.strip() == line
    with pytest.raises(ZeroDivisionError):
        with stage_errors(log):
            1 / 0
