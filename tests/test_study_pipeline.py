"""Stage functions of the study pipeline: the roughness stage's size and seeds, the lanes
of a study, and how a stage reports bad input."""

import pandas as pd
import pytest
import xarray as xr

from bridgevbi import ScenarioError
from bridgevbi.io import write_netcdf_atomic
from bridgevbi.study.pipeline import (
    modal_stage,
    roughness_stage,
    solve_stage,
    stage_errors,
    study_lanes,
)
from bridgevbi.study.roughness import realizations
from bridgevbi.traffic.table import write_frame

CONFIG = {
    "seed": 5,
    "bridges": [{"name": "a", "spans": [12.0]}, {"name": "b", "spans": [15.0]}],
    "traffic": [
        {"name": "s1", "sampler": {"lanes": [{"lane": 0}, {"lane": 2, "direction": -1}]}},
        {"name": "s2", "sampler": {}},
    ],
    "road_classes": ["B", "D"],
    "events_per_bridge": 4,
    "lead_in_length": 10.0,
    "roughness_realizations": None,
}


def test_study_lanes():
    assert study_lanes(CONFIG) == 3
    assert study_lanes({"traffic": [{"name": "x", "sampler": {}}]}) == 1


def test_roughness_stage_one_realization_per_event(tmp_path):
    """Streams with 7 and 2 events and at most 4 per stream: 4 + 2 = 6 realizations per
    class, 3 lanes, over the 15 m deck, 10 m approaches and 30 m beyond; the same numbers
    as realizations() for bridge number 1."""
    modal_stage(
        {"name": "b", "spans": [15.0], "flexural_rigidity": 8e9, "mass_per_length": 8e3, "modes": 2},
        tmp_path / "b.nc",
    )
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
            _ = 1 / 0


def test_seed_streams_are_those_of_the_study_seed():
    """The streams keep the numbers they drew before they were named: traffic stream
    t of n is the first word of SeedSequence(seed).spawn(2)[0].spawn(n)[t], the solve root
    is .spawn(2)[1], roughness realization r of class C on bridge 1 is spawn key (2, 1, 2, r)."""
    import numpy as np

    from bridgevbi.study import seeds

    for study_seed in (0, 11, 2**70):
        traffic_root, solve_root = np.random.SeedSequence(study_seed).spawn(2)
        for t, child in enumerate(traffic_root.spawn(3)):
            want = int(child.generate_state(1, dtype=np.uint32)[0])
            assert seeds.traffic_seed(study_seed, t, 3) == want
        for got, want in zip(seeds.sample_seeds(seeds.solve_root(study_seed), 4), solve_root.spawn(4)):
            np.testing.assert_array_equal(got.generate_state(4), want.generate_state(4))
        want = np.random.SeedSequence(study_seed, spawn_key=(2, 1, 2, 5)).generate_state(4)
        np.testing.assert_array_equal(seeds.roughness_seed(study_seed, 1, "C", 5).generate_state(4), want)
    assert [s.spawn_key for s in seeds.STREAMS.values()] == [(0,), (1,), (2,), (3,), (4,), (5,)]
    # lifetime block b: four words of spawn key (3, b), whatever the record's length
    words = np.random.SeedSequence(11, spawn_key=(3, 7)).generate_state(4, dtype=np.uint32)
    assert seeds.lifetime_block_seed(11, 7) == sum(int(w) << (32 * i) for i, w in enumerate(words))
    assert all(s.doc for s in seeds.STREAMS.values())


def test_moved_study_folder_recomputes_nothing(tmp_path):
    """design.json holds paths relative to the study folder, and the chunk fingerprints
    hold them as written: a study folder moved elsewhere is solved again from its chunks
    alone, with the same samples."""
    import json
    import shutil

    import numpy as np

    from bridgevbi.study.design import Design

    study = tmp_path / "a" / "study"
    modal = modal_stage(
        {"name": "b", "spans": [10.0], "flexural_rigidity": 5e9, "mass_per_length": 1e4, "modes": 2},
        study / "modal" / "b.nc",
    )
    roughness = study / "roughness" / "b.nc"
    write_netcdf_atomic(realizations(3, 0, ["A"], 2, 1, -40.0, 50.0), roughness)
    scenarios = [
        {
            "bridge": {"modal_file": str(modal.resolve())},
            "vehicles": [
                {"model": "moving_force", "parameters": {"load": 1e5}, "speed": 20.0, "position": -5.0}
            ],
            "road": {
                "approach_length": 5.0,
                "roughness": {"file": str(roughness.resolve()), "class": "A", "realization": r},
            },
            "solver": {"time_step": 0.01},
            "output": {"stations": [5.0], "vehicle_response": False},
        }
        for r in (0, 1)
    ]
    Design(scenarios, [{"r": 0}, {"r": 1}], [1], [str(modal.resolve()), str(roughness.resolve())]).write(
        study / "design.json"
    )
    text = (study / "design.json").read_text()
    assert str(tmp_path) not in text
    assert json.loads(text)["scenarios"][0]["bridge"]["modal_file"] == "modal/b.nc"

    def solve(folder):
        return solve_stage(
            folder / "design.json",
            folder / "samples.nc",
            folder / "histories.nc",
            folder / "chunks",
            3,
            chunk_size=1,
        )

    first = solve(study)
    assert first.attrs["n_chunks_reused"] == 0
    moved = tmp_path / "b" / "elsewhere"
    moved.parent.mkdir()
    shutil.move(study, moved)
    again = solve(moved)
    assert again.attrs["n_chunks_reused"] == 2 and again.attrs["n_chunks_computed"] == 0
    assert str(tmp_path / "a") not in (moved / "chunks" / "manifest.json").read_text()
    np.testing.assert_array_equal(again.peak_displacement.values, first.peak_displacement.values)


def test_spatial_study_bridges_reach_the_modal_stage(tmp_path):
    """The spatial-decks study's spine and grillage (config/studies/spatial_decks.yaml) go
    through the modal stage as what they are: the written modal dataset reads back as a
    spine (rotations) and as girder lines (a grillage), and the output girder stays out of
    the scenario's bridge section."""
    import yaml

    from bridgevbi.bridge.modal_import import load_modal_file
    from bridgevbi.study.config import check_study_config, load_study_schema
    from bridgevbi.study.pipeline import bridge_scenario_section

    root = __import__("pathlib").Path(__file__).resolve().parents[1]
    config = check_study_config(
        yaml.safe_load((root / "config" / "studies" / "spatial_decks.yaml").read_text()),
        load_study_schema(root / "workflow" / "schemas" / "config.schema.yaml"),
    )
    spine, grillage = config["bridges"]
    assert "girder" not in bridge_scenario_section(grillage) and "lanes" in bridge_scenario_section(grillage)
    for bridge, check in ((spine, "is_spine"), (grillage, "is_grid")):
        path = modal_stage(bridge, tmp_path / f"{bridge['name']}.nc")
        model = load_modal_file(str(path), "/")
        assert getattr(model, check), bridge["name"]
        assert model.n_modes == bridge["modes"]
