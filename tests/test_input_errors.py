"""Bad input becomes one line naming the user's key and what was expected, before any
work: single-event scenarios (CLI) and study configs (before any Snakemake job).

Each case is a malformed input that used to pass a range check (NaN compares false with
every bound), end in a traceback, or name no key; the valid controls still pass."""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from inputs import LIGHT_QUARTER_CAR

from bridgevbi.config.loading import load_scenario
from bridgevbi.errors import ScenarioError
from bridgevbi.study.config import check_study_config, load_study_schema

ROOT = Path(__file__).resolve().parents[1]
STUDY_SCHEMA = load_study_schema(ROOT / "workflow" / "schemas" / "config.schema.yaml")

SCENARIO = {
    "bridge": {"spans": [20.0], "flexural_rigidity": 5e9, "mass_per_length": 4000.0, "modes": 3},
    "vehicles": [{"model": "moving_force", "parameters": {"load": 1e5}, "speed": 20.0, "position": -5.0}],
    "road": {"approach_length": 5.0, "roughness": "none"},
    "solver": {"time_step": 0.005},
}


def _with(base, path, value):
    data = yaml.safe_load(yaml.safe_dump(base))
    node = data
    for part in path[:-1]:
        node = node[part]
    if value is KeyError:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return data


SCENARIO_CASES = [
    # (path, value, key the message must start with, words it must contain)
    (("solver", "time_step"), math.nan, "solver.time_step", "finite"),
    (("solver", "duration"), math.inf, "solver.duration", "finite"),
    (("solver", "free_vibration"), math.nan, "solver.free_vibration", "finite"),
    (("road", "approach_length"), math.nan, "road.approach_length", "finite"),
    (("vehicles", 0, "speed"), math.nan, "vehicles[0].speed", "finite"),
    (("bridge", "flexural_rigidity"), [5e9, math.nan], "bridge.flexural_rigidity[1]", "finite"),
    (("bridge", "damping_ratio"), [0.03, 0.03, 1.2], "bridge.damping_ratio[2]", "1.2"),
    (("bridge", "mass_per_length"), -1.0, "bridge.mass_per_length", "minimum"),
    (("solver", "time_stepp"), 0.01, "solver.time_stepp", "did you mean 'time_step'"),
    (("solver", "method"), "fast", "solver.method", "'fast' is not one of"),
]


@pytest.mark.parametrize(
    "path,value,key,words", SCENARIO_CASES, ids=[c[2] + ":" + repr(c[1]) for c in SCENARIO_CASES]
)
def test_scenario_error_names_the_key(path, value, key, words):
    with pytest.raises(ScenarioError) as err:
        load_scenario(_with(SCENARIO, path, value))
    text = str(err.value)
    assert text.startswith(key + ":"), text
    assert words in text and "\n" not in text, text


def test_valid_scenario_control():
    data, _ = load_scenario(SCENARIO)
    assert data["solver"]["time_step"] == 0.005


@pytest.mark.parametrize(
    "content,words",
    [
        (b"bridge: {spans: [20.0]\n  vehicles: [\n", "is not valid YAML"),  # syntax
        ("name: caf\u00e9\n".encode("latin-1"), "not UTF-8"),  # encoding
        (b"solver: {time_step: 0.01}\nsolver: {time_step: 0.02}\n", "given twice"),  # duplicate key
    ],
)
def test_unreadable_scenario_file_is_one_line_exit_2_no_output(tmp_path, content, words):
    scenario = tmp_path / "s.yaml"
    scenario.write_bytes(content)
    out = tmp_path / "event.nc"
    proc = subprocess.run(
        [sys.executable, "-m", "bridgevbi.cli", "simulate", str(scenario), "-o", str(out)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: scenario:") and words in lines[0], proc.stderr
    assert not out.exists()


def test_yaml_syntax_error_in_a_traffic_config_is_one_line(tmp_path):
    config = tmp_path / "traffic.yaml"
    config.write_text("n_vehicles: 10\nlanes: [{lane: 0\n")
    proc = subprocess.run(
        [sys.executable, "-m", "bridgevbi.cli", "traffic", str(config), "-o", str(tmp_path / "t.parquet")],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: config:") and "not valid YAML" in lines[0]
    assert not (tmp_path / "t.parquet").exists()


TINY = yaml.safe_load((ROOT / "tests" / "data" / "tiny_study.yaml").read_text())

STUDY_CASES = [
    (("solver", "time_stepp"), 0.01, "solver.time_stepp", "did you mean 'time_step'"),
    (("solver", "time_step"), -0.01, "solver.time_step", "minimum"),
    (("solver", "method"), "fast", "solver.method", "'fast' is not one of"),
    (("bridges", 0, "flexural_rigidity"), -8e9, "bridges[0].flexural_rigidity", "minimum"),
    (("bridges", 0, "damping_ratio"), [0.03, 0.03, 1.2], "bridges[span15].damping_ratio[2]", "1.2"),
    (("bridges", 0, "stations"), [20.0], "bridges[span15].stations[0]", "off the deck"),
    (("traffic", 0, "sampler", "spacing", "mean"), math.nan, "traffic[light].sampler.spacing.mean", "finite"),
    (("traffic", 1, "sampler", "operation"), "bussy", "traffic[dense].sampler.operation", "'bussy'"),
    (("traffic", 1, "name"), "light", "traffic[1].name", "twice"),
    (("road_clases",), ["A"], "road_clases", "did you mean 'road_classes'"),
    (("lead_in_length",), math.nan, "lead_in_length", "finite"),
]


@pytest.mark.parametrize(
    "path,value,key,words", STUDY_CASES, ids=[c[2] + ":" + repr(c[1]) for c in STUDY_CASES]
)
def test_study_config_error_names_the_full_key(path, value, key, words):
    with pytest.raises(ScenarioError) as err:
        check_study_config(_with(TINY, path, value), STUDY_SCHEMA)
    text = str(err.value)
    assert text.startswith(key + ":"), text
    assert words in text and "\n" not in text, text


def test_valid_study_configs_control():
    for path in [
        ROOT / "config" / "config.yaml",
        ROOT / "tests" / "data" / "tiny_study.yaml",
        *sorted((ROOT / "config" / "studies").glob("*.yaml")),
    ]:
        check_study_config(yaml.safe_load(path.read_text()), STUDY_SCHEMA)


def test_workflow_stops_before_any_job_with_one_line(tmp_path):
    """A misspelt solver key in a study config: exit status 2 while Snakemake parses the
    workflow, one line on stderr, no schema dump, no results folder."""
    bad = _with(TINY, ("solver", "time_stepp"), 0.01)
    bad["study"] = "ci_bad_config"
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(bad))
    proc = subprocess.run(
        [sys.executable, "-m", "snakemake", "--cores", "1", "--configfile", str(path)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 2, proc.stderr[-2000:]
    errors = [ln for ln in proc.stderr.splitlines() if ln.strip()]
    assert errors == [errors[0]] and errors[0].startswith("error: config: solver.time_stepp:"), proc.stderr[
        -2000:
    ]
    assert not (ROOT / "results" / "ci_bad_config").exists()


# --------------------------------------------------------------------------- events whose
# input cannot mean anything (errors) or is doubtful (warnings), before any solve

import warnings  # noqa: E402

import bridgevbi  # noqa: E402
from bridgevbi.errors import InputWarning  # noqa: E402


def _cli(tmp_path, scenario):
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(scenario))
    out = tmp_path / "event.nc"
    proc = subprocess.run(
        [sys.executable, "-m", "bridgevbi.cli", "simulate", str(path), "-o", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    return proc, out


EVENT_ERRORS = [
    # a vehicle past the deck, driving away from it
    (
        {
            "vehicles": [
                {"model": "moving_force", "parameters": {"load": 1e5}, "speed": 20.0, "position": 40.0}
            ]
        },
        "vehicles",
        "drives away",
    ),
    # driving towards it, but the duration ends first
    ({"solver": {"time_step": 0.005, "duration": 0.1}}, "vehicles", "end before it arrives"),
    # 50 m per step over a 20 m deck
    (
        {
            "vehicles": [
                {"model": "moving_force", "parameters": {"load": 1e5}, "speed": 100.0, "position": -5.0}
            ],
            "solver": {"time_step": 0.5},
        },
        "solver.time_step",
        "jumps the deck",
    ),
    # beta = 0.01 (gamma 0.5): stable only for omega dt <= 2.04; the 3rd mode is ~40 Hz
    (
        {"solver": {"time_step": 0.01, "newmark": {"beta": 0.01, "gamma": 0.5}}},
        "solver.newmark.beta",
        "stable only for omega dt",
    ),
    # 200 000 elements: a dense eigen-problem of 400 002 DOFs
    (
        {
            "bridge": {
                "spans": [20.0],
                "flexural_rigidity": 5e9,
                "mass_per_length": 4000.0,
                "modes": 3,
                "element_length": 1e-4,
            }
        },
        "bridge.element_length",
        "degrees of freedom",
    ),
    (
        {"bridge": {"spans": [20000.0], "flexural_rigidity": 5e9, "mass_per_length": 4000.0, "modes": 3}},
        "bridge.spans",
        "degrees of freedom",
    ),
]


@pytest.mark.parametrize("change,key,words", EVENT_ERRORS, ids=[c[2] for c in EVENT_ERRORS])
def test_event_that_cannot_mean_anything_is_refused(tmp_path, change, key, words):
    proc, out = _cli(tmp_path, {**SCENARIO, **change})
    assert proc.returncode == 2, proc.stderr + proc.stdout
    lines = proc.stderr.strip().splitlines()
    errors = [ln for ln in lines if not ln.startswith("warning: ")]  # warnings may come first
    assert len(errors) == 1 and errors[0].startswith(f"error: {key}:") and words in errors[0], proc.stderr
    assert not out.exists()


def test_unstable_newmark_never_returns_numbers():
    """The case of the issue: beta = 0.01 used to give a midspan displacement of 4.7e160 mm.
    With 10 modes the highest is about 100 f1 = 440 Hz, omega dt = 13.8 at 5 ms, beyond the
    limit 2.04; with the stability check switched off the response indeed grows without
    bound (the second half of this test), so the refusal is not over-cautious."""
    scenario = {
        **SCENARIO,
        "bridge": {**SCENARIO["bridge"], "modes": 10},
        "solver": {"time_step": 0.005, "newmark": {"beta": 0.01}},
    }
    with pytest.raises(ScenarioError, match=r"solver\.newmark\.beta"):
        bridgevbi.simulate(scenario)
    from bridgevbi.solve import checks

    real = checks.check_newmark_stability
    try:
        checks.check_newmark_stability = lambda *a, **k: None
        with np.errstate(all="ignore"):
            ds = bridgevbi.simulate(scenario)
    finally:
        checks.check_newmark_stability = real
    assert not np.all(np.abs(ds.displacement.values) < 1.0)  # > 1 m, inf or NaN


def test_memory_is_estimated_before_allocating(monkeypatch):
    """The histories of a run are estimated before any is allocated; a run needing more
    than half of the machine's memory is refused with the estimate. (A machine of 2 MB is
    pretended, so that an ordinary event is too big for it.) Far longer runs stop at the
    step cap, naming what makes them long: approaches of 1e5 m here."""
    from bridgevbi.solve import checks

    monkeypatch.setattr(checks, "machine_memory", lambda: 2e6)
    with pytest.raises(ScenarioError) as err:
        bridgevbi.simulate({**SCENARIO, "solver": {"time_step": 1e-4}})
    assert str(err.value).startswith("solver.time_step: the event needs about"), str(err.value)
    assert "more than half of this machine's 0.002 GB" in str(err.value), str(err.value)
    monkeypatch.undo()
    with pytest.raises(ScenarioError, match=r"^road\.approach_length: \d+ steps"):
        bridgevbi.simulate(
            {
                **SCENARIO,
                "road": {"approach_length": 1e5, "roughness": "none"},
                "vehicles": [
                    {"model": "moving_force", "parameters": {"load": 1e5}, "speed": 20.0, "position": -1e5}
                ],
                "solver": {"time_step": 1e-4},
            }
        )


def _warnings(scenario):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        ds = bridgevbi.simulate(scenario)
    return ds, [str(w.message) for w in caught if issubclass(w.category, InputWarning)]


def test_coarse_time_step_warns_and_says_why(tmp_path):
    """time_step 0.2 s on a 20 m span (f1 ~ 4.4 Hz, 1.1 steps per period) cannot resolve
    the bridge's vibration and underestimates the DAF, so the user is told; the run still
    completes (it can mean a quasi-static check)."""
    _ds, caught = _warnings({**SCENARIO, "solver": {"time_step": 0.2}})
    assert any(
        w.startswith("solver.time_step:") and "steps per period of the first bridge mode" in w for w in caught
    ), caught
    proc, out = _cli(tmp_path, {**SCENARIO, "solver": {"time_step": 0.2}})
    assert proc.returncode == 0 and out.exists()
    assert [ln for ln in proc.stderr.splitlines() if ln.startswith("warning: solver.time_step:")], proc.stderr


def test_a_bump_crossed_in_too_few_steps_warns():
    scenario = {
        **SCENARIO,
        "road": {
            "approach_length": 5.0,
            "roughness": "none",
            "features": [{"kind": "bump", "position": 10.0, "length": 0.1, "height": 0.01}],
        },
        "solver": {"time_step": 0.005},
    }
    _, caught = _warnings(scenario)
    assert any(w.startswith("road.features[0]:") and "time steps" in w for w in caught), caught


def test_a_vehicle_that_never_reaches_the_deck_warns_when_another_does():
    scenario = {
        **SCENARIO,
        "vehicles": SCENARIO["vehicles"]
        + [{"model": "moving_force", "parameters": {"load": 1e5}, "speed": 10.0, "position": 60.0}],
    }
    _, caught = _warnings(scenario)
    assert any(w.startswith("vehicles:") and "vehicles[1]" in w and "drives away" in w for w in caught), (
        caught
    )


def test_valid_events_give_no_input_warning():
    for scenario in (
        SCENARIO,
        ROOT / "config" / "scenarios" / "yang_yau_sprung_mass.yaml",
        ROOT / "config" / "scenarios" / "divine_truck_class_a.yaml",
    ):
        _, caught = _warnings(scenario)
        assert caught == [], (scenario, caught)


RIGID = {
    "body_mass": 2e4,
    "pitch_inertia": 1e5,
    "axle_offsets": [2.0, -2.0],
    "axle_masses": [500, 500],
    "suspension_stiffness": [1e6, 1e6],
    "suspension_damping": [1e4, 1e4],
    "tyre_stiffness": [3e6, 3e6],
    "tyre_damping": [0, 0],
}
VEHICLE_CASES = [
    ("moving_force", {"axle_loads": [], "axle_spacings": []}, "axle_loads", "empty"),
    ("moving_force", {"axle_loads": [[1e5, 1e5]], "axle_spacings": [3.0]}, "axle_loads", "nested"),
    ("moving_force", {"axle_loads": ["a", 1e5], "axle_spacings": [3.0]}, "axle_loads", "list of"),
    ("moving_force", {"axle_loads": [1e5, 1e5], "axle_spacings": [[3.0]]}, "axle_spacings", "nested"),
    ("rigid_truck", {**RIGID, "axle_offsets": [[2.0, -2.0]]}, "axle_offsets", "nested"),
    ("rigid_truck", {**RIGID, "axle_offsets": ["a", -2.0]}, "axle_offsets", "list of"),
    ("rigid_truck", {**RIGID, "axle_masses": [[500, 500]]}, "axle_masses", "nested"),
    # centre of mass ahead of both axles: the front axle would carry a negative load
    ("rigid_truck", {**RIGID, "axle_offsets": [5.0, 2.0]}, "axle_offsets", "centre of mass"),
    ("M2", {"axle_loads": [[1e5, 1e5, 1e5]]}, "axle_loads", "nested"),
]


@pytest.mark.parametrize(
    "model,params,name,words", VEHICLE_CASES, ids=[f"{c[0]}-{c[2]}-{c[3]}" for c in VEHICLE_CASES]
)
def test_malformed_vehicle_lists_name_the_parameter(model, params, name, words):
    """Used to end in numpy tracebacks (or, nested, in a numba typing error after 12 s)."""
    scenario = {
        **SCENARIO,
        "vehicles": [{"model": model, "parameters": params, "speed": 20.0, "position": -5.0}],
    }
    with pytest.raises(ScenarioError) as err:
        bridgevbi.simulate(scenario)
    text = str(err.value)
    assert text.startswith(f"vehicles[0].parameters.{name}:") and words in text, text


def test_iterative_steps_that_never_converge_are_reported():
    """A tolerance of 1e-15 m cannot be met within 2 iterations: the steps that stop at
    max_iterations without meeting it are counted in the attrs and flagged per step, and
    the user is warned. With a cap of 1 and a loose tolerance every step converges at its
    first iteration, so none is flagged although each stops at the cap."""
    scenario = {
        **SCENARIO,
        "vehicles": [
            {
                "model": "quarter_car",
                "speed": 20.0,
                "position": -5.0,
                "parameters": LIGHT_QUARTER_CAR,
            }
        ],
        "solver": {"time_step": 0.005, "method": "iterative", "tolerance": 1e-15, "max_iterations": 2},
    }
    ds, caught = _warnings(scenario)
    assert 0 < ds.attrs["steps_not_converged"] == int((~ds.converged.values).sum())
    assert (ds.iterations.values[~ds.converged.values] == 2).all()  # stopped by the cap
    assert any(w.startswith("solver.max_iterations:") for w in caught), caught
    ds, caught = _warnings(
        {**scenario, "solver": {**scenario["solver"], "tolerance": 1.0, "max_iterations": 1}}
    )
    assert ds.attrs["steps_not_converged"] == 0 and ds.converged.values.all() and not caught
    assert (ds.iterations.values == 1).all()


@pytest.mark.parametrize(
    "feature,words,error",
    [
        (
            {"kind": "bump", "position": 10.0, "length": 1.0, "height": 0.02},
            "shorter than the road's grid_spacing",
            True,
        ),
        (
            {"kind": "bump", "position": 500.0, "length": 10.0, "height": 0.02},
            "outside the simulated road",
            True,
        ),
        ({"kind": "bump", "position": 10.0, "length": 6.0, "height": 0.02}, "fewer than 4 points", False),
    ],
)
def test_road_features_the_grid_cannot_carry(feature, words, error):
    """A 1 m bump on a 2 m grid would vanish (the issue's 10 m grid lost a 1 m bump: DAF 1.07
    instead of 1.34): refused; one wholly beyond the simulated road too; one of 6 m on a 2 m
    grid is coarse but means something: a warning."""
    scenario = {
        **SCENARIO,
        "road": {"approach_length": 5.0, "roughness": "none", "grid_spacing": 2.0, "features": [feature]},
        "solver": {"time_step": 0.001},
    }
    if error:
        with pytest.raises(ScenarioError) as err:
            bridgevbi.simulate(scenario)
        assert str(err.value).startswith("road.features[0]:") and words in str(err.value)
    else:
        _, caught = _warnings(scenario)
        assert any(w.startswith("road.features[0]:") and words in w for w in caught), caught


def test_speed_beside_a_trajectory_is_refused():
    scenario = {
        **SCENARIO,
        "vehicles": [
            {
                "model": "moving_force",
                "parameters": {"load": 1e5},
                "speed": 20.0,
                "trajectory": {"time": [0.0, 2.0], "position": [-5.0, 35.0]},
            }
        ],
    }
    with pytest.raises(ScenarioError, match=r"^vehicles\[0\]\.speed: a trajectory prescribes"):
        bridgevbi.simulate(scenario)


@pytest.mark.parametrize(
    "err",
    [
        OSError(28, "No space left on device"),
        OSError(30, "Read-only file system"),
        RuntimeError("NetCDF: HDF error"),
    ],
)
def test_a_write_that_storage_refuses_is_one_line_and_leaves_nothing(tmp_path, monkeypatch, err):
    """A full disk (ENOSPC, or the HDF5 library's "HDF error" with the disk full) or a
    read-only folder: the command ends with one line naming the file and the reason, exit 1,
    no temporary file left and an earlier file of the same name untouched. (The machine
    runs as root, which ignores permissions, so the failure is injected.)"""
    from bridgevbi import io
    from bridgevbi.cli import main

    if isinstance(err, RuntimeError):
        monkeypatch.setattr(io.shutil, "disk_usage", lambda p: type("U", (), {"free": 4096})())
    out = tmp_path / "event.nc"
    out.write_bytes(b"an earlier result")

    def refuse(ds, path, **_):
        open(path, "wb").write(b"partial")
        raise err

    monkeypatch.setattr(io, "_to_netcdf", refuse)
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(SCENARIO))
    import contextlib
    import io as stdio

    stderr = stdio.StringIO()
    with contextlib.redirect_stderr(stderr):
        status = main(["simulate", str(path), "-o", str(out), "-q"])
    lines = [ln for ln in stderr.getvalue().splitlines() if ln.strip()]
    assert status == 1 and len(lines) == 1, lines
    assert lines[0].startswith(f"error: cannot write {out}:"), lines
    assert ("no space" in lines[0]) or ("read-only" in lines[0]), lines
    assert out.read_bytes() == b"an earlier result"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["event.nc", "s.yaml"]


@pytest.mark.parametrize(
    "change,key,words",
    [
        (
            {"bridge": {**SCENARIO["bridge"], "flexural_rigidity": 5e15}},
            "bridge.flexural_rigidity",
            "usual range",
        ),
        ({"bridge": {**SCENARIO["bridge"], "mass_per_length": 4.0}}, "bridge.mass_per_length", "usual range"),
        (
            {
                "vehicles": [
                    {"model": "moving_force", "parameters": {"load": 1e8}, "speed": 20.0, "position": -5.0}
                ]
            },
            "vehicles[0].parameters",
            "gross weight",
        ),
        (
            {
                "vehicles": [
                    {"model": "moving_force", "parameters": {"load": 1e5}, "speed": 80.0, "position": -5.0}
                ]
            },
            "vehicles[0].speed",
            "km/h",
        ),
        (
            {
                "vehicles": [
                    {"model": "M2", "speed": 20.0, "position": 2.0},
                    {"model": "M2", "speed": 20.0, "position": 0.0},
                ]
            },
            "vehicles[0]",
            "two vehicles in one place",
        ),
        (
            {
                "vehicles": [
                    {
                        "model": "moving_force",
                        "parameters": {"load": 1e5},
                        "speed": 20.0,
                        "position": -5.0,
                        "acceleration": 15.0,
                    }
                ]
            },
            "vehicles[0].acceleration",
            "tyres",
        ),
    ],
)
def test_implausible_input_runs_with_a_warning_naming_the_key(change, key, words):
    """Values probably in the wrong unit run, with a warning that gives the usual range."""
    ds, caught = _warnings({**SCENARIO, **change})
    assert ds.sizes["time"] > 1
    assert any(w.startswith(f"{key}:") and words in w for w in caught), caught


def test_a_long_run_names_the_key_that_makes_it_long():
    """free_vibration: 1e6 s used to be blamed on the time step."""
    with pytest.raises(ScenarioError, match=r"^solver\.free_vibration: "):
        bridgevbi.simulate({**SCENARIO, "solver": {"time_step": 0.005, "free_vibration": 1e6}})


def test_study_defaults_fill_only_a_built_in_beam():
    """The study schema's beam defaults (10 modes, damping 0.02, 0.5 m elements) used to be
    filled in for an imported model too, silently cutting a 50-mode file to 10 modes and
    replacing its measured damping; what a modal_file entry does not give stays the file's."""
    from snakemake.utils import validate

    config = {
        "bridges": [
            {"name": "imported", "modal_file": "modes.nc"},
            {"name": "beam", "spans": [10.0], "flexural_rigidity": 1e9, "mass_per_length": 1e3},
        ],
        "traffic": [{"name": "t"}],
    }
    validate(config, schema=str(ROOT / "workflow" / "schemas" / "config.schema.yaml"), set_default=True)
    imported, beam = config["bridges"]
    assert imported == {"name": "imported", "modal_file": "modes.nc"}
    assert (beam["modes"], beam["damping_ratio"], beam["element_length"]) == (10, 0.02, 0.5)


def test_station_off_an_imported_deck_stops_the_modal_stage(tmp_path):
    """An imported model's deck is known once the file is read: the modal stage refuses a
    station beyond it, naming the study key, before any solve."""
    from bridgevbi.bridge.beam import beam_modal_model
    from bridgevbi.io import write_netcdf_atomic
    from bridgevbi.study.pipeline import modal_stage

    path = tmp_path / "modes.nc"
    write_netcdf_atomic(beam_modal_model([20.0], 5e9, 4000.0, n_modes=4).to_dataset(), path)
    with pytest.raises(ScenarioError, match=r"^bridges\[imp\]\.stations\[1\]: 25.0 m is off the deck"):
        modal_stage({"name": "imp", "modal_file": str(path), "stations": [10.0, 25.0]}, tmp_path / "out.nc")
    assert not (tmp_path / "out.nc").exists()


def test_no_daf_where_the_static_effect_is_round_off():
    """At a simple support the static moment is round-off (the issue: 2e-7 N m, giving
    DAF_M = 2.4 million): NaN there, with the reason in the variable's note; the midspan
    DAF is unchanged, and close to the crawl-speed value 1 (5 % for alpha ~ 0.1)."""
    ds, caught = _warnings({**SCENARIO, "output": {"stations": [0.0, 10.0]}})
    daf = ds.daf_bending_moment.values
    assert np.isnan(daf[0]) and np.isfinite(daf[1]) and abs(daf[1] - 1.0) < 0.1
    assert "NaN at 0 m" in ds.daf_bending_moment.attrs["note"]
    assert np.isnan(ds.daf_displacement.values[0])
    assert any(w.startswith("output.stations: no bending moment DAF: NaN at 0 m") for w in caught), caught
    alone, caught = _warnings({**SCENARIO, "output": {"stations": [10.0]}})
    assert alone.daf_bending_moment.values[0] == daf[1] and "note" not in alone.daf_bending_moment.attrs
    assert caught == []
    support_only, _ = _warnings({**SCENARIO, "output": {"stations": [20.0]}})
    assert np.isnan(support_only.daf_bending_moment.values[0])  # the physical scale W L decides


def _modal_file(tmp_path, change=None):
    from bridgevbi.bridge.beam import beam_modal_model
    from bridgevbi.io import write_netcdf_atomic

    ds = beam_modal_model([20.0], 5e9, 4000.0, n_modes=4).to_dataset()
    if change is not None:
        ds = change(ds)
    path = tmp_path / "modes.nc"
    write_netcdf_atomic(ds, path)
    return str(path)


def _zero_mode_2(ds):
    shape = ds.mode_shape.values.copy()
    shape[..., 1] = 0.0
    return ds.assign(mode_shape=(ds.mode_shape.dims, shape))


@pytest.mark.parametrize(
    "bridge,key,words",
    [
        (
            lambda tmp: {"modal_file": _modal_file(tmp, _zero_mode_2)},
            "bridge.modal_file.mode_shape",
            "mode(s) 2 (of 4",
        ),
        (lambda tmp: {"modal_file": _modal_file(tmp), "modes": 10}, "bridge.modes", "holds 4"),
        (
            lambda tmp: {**SCENARIO["bridge"], "damping_ratio": [0.02] * 5},
            "bridge.damping_ratio",
            "5 ratios for 3 modes",
        ),
        (
            lambda tmp: {"modal_file": _modal_file(tmp), "damping_ratio": [0.02] * 6},
            "bridge.damping_ratio",
            "6 ratios for 4 modes",
        ),
    ],
)
def test_model_input_silently_ignored_or_incomplete_warns(tmp_path, bridge, key, words):
    """A mode with no vertical ordinate (an incomplete file), more modes asked for than a
    file holds, more damping ratios than modes: each used to be a silent choice."""
    ds, caught = _warnings({**SCENARIO, "bridge": bridge(tmp_path)})
    assert ds.sizes["time"] > 1
    assert any(w.startswith(f"{key}:") and words in w for w in caught), caught


WIM_HEADER = "timestamp,lane,direction,speed,axle_spacings,axle_loads\n"


def _run_cli(*args, cwd):
    return subprocess.run(
        [sys.executable, "-m", "bridgevbi.cli", *map(str, args)],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=300,
    )


@pytest.mark.parametrize(
    "name,content,args,words",
    [
        (
            "allbad.csv",
            WIM_HEADER + "x,0,1,20,3.0,50;50\ny,0,1,abc,3.0,50;50\n",
            ["--skip-bad-rows"],
            "no usable record",
        ),
        (
            "latin.csv",
            (WIM_HEADER + "2024-05-01T08:00:00,0,1,2\xe9,3.0,50;50\n").encode("latin-1"),
            [],
            "not UTF-8",
        ),
    ],
)
def test_wim_file_that_gives_nothing_is_refused(tmp_path, name, content, args, words):
    """Every row bad with --skip-bad-rows used to write an empty table with exit 0; a
    Latin-1 file ended in a UnicodeDecodeError traceback."""
    path = tmp_path / name
    path.write_bytes(content if isinstance(content, bytes) else content.encode())
    proc = _run_cli("wim", path, "-o", tmp_path / "t.parquet", *args, cwd=tmp_path)
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.strip().splitlines() == [proc.stderr.strip()] and words in proc.stderr, proc.stderr
    assert not (tmp_path / "t.parquet").exists()


def test_wim_speeds_in_kmh_and_loads_in_newtons_warn(tmp_path):
    path = tmp_path / "kmh.csv"
    path.write_text(
        WIM_HEADER + "2024-05-01T08:00:00,0,1,90,3.0,50;50\n2024-05-01T08:00:01,0,1,95,3.0,5000;5000\n"
    )
    proc = _run_cli("wim", path, "-o", tmp_path / "t.parquet", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    warned = [ln for ln in proc.stderr.splitlines() if ln.startswith("warning: ")]
    assert any("looks like km/h" in w for w in warned) and any("axle load above" in w for w in warned), (
        proc.stderr
    )


def test_platoons_longer_than_the_stream_are_refused(tmp_path):
    """`events --platoon 1000` on 20 vehicles used to write zero events with exit 0."""
    (tmp_path / "t.yaml").write_text("n_vehicles: 20\n")
    assert _run_cli("traffic", "t.yaml", "-o", "t.parquet", cwd=tmp_path).returncode == 0
    proc = _run_cli(
        "events", "t.parquet", "--bridge-length", 30, "--platoon", 1000, "-o", "e.parquet", cwd=tmp_path
    )
    assert proc.returncode == 2 and proc.stderr.startswith("error: --platoon: no event"), proc.stderr
    assert not (tmp_path / "e.parquet").exists()


@pytest.mark.parametrize(
    "config,key", [({"n_vehicles": 100_000_000}, "n_vehicles"), ({"duration": 1e9}, "duration")]
)
def test_traffic_too_big_for_memory_is_refused_before_sampling(config, key):
    """1e8 vehicles used to run for minutes and duration 1e9 s to exhaust the memory (the
    process was killed); the estimate refuses them at once."""
    import time

    from bridgevbi.traffic.sampler import sample_traffic

    t0 = time.perf_counter()
    with pytest.raises(ScenarioError, match=rf"^{key}: lane 0 would hold about"):
        sample_traffic(config)
    assert time.perf_counter() - t0 < 5.0


TRACTOR = {
    "axle_spacings": [3.5, 8.0, 1.3],
    "axle_loads": [60e3, 110e3, 100e3, 100e3],
    "tractor_axles": 2,
    "kingpin_position": 3.0,
    "tractor_body_mass": 6000.0,
    "tractor_pitch_inertia": 2e4,
    "trailer_pitch_inertia": 2e5,
    "axle_masses": [500] * 4,
    "suspension_stiffness": [1e6] * 4,
    "suspension_damping": [1e4] * 4,
    "tyre_stiffness": [3e6] * 4,
    "tyre_damping": [0] * 4,
}


def test_kingpin_outside_the_vehicle_is_refused_and_far_from_the_rear_axle_warns():
    def run(kingpin):
        return _warnings(
            {
                **SCENARIO,
                "vehicles": [
                    {
                        "model": "tractor_semitrailer",
                        "speed": 20.0,
                        "position": -5.0,
                        "parameters": {**TRACTOR, "kingpin_position": kingpin},
                    }
                ],
            }
        )

    _, caught = run(3.0)  # 0.5 m ahead of the tractor's rear axle: usual
    assert caught == []
    _, caught = run(9.0)  # 5.5 m behind it, still ahead of the trailer axles
    assert any(w.startswith("vehicles[0].parameters.kingpin_position:") for w in caught), caught
    with pytest.raises(ScenarioError, match=r"^vehicles\[0\]\.parameters\.kingpin_position: 12 m"):
        run(12.0)  # behind the trailer's first axle (11.5 m)


def test_csv_frequency_table_errors_name_that_file(tmp_path):
    """A bad modal mass or frequency in freqs.csv used to be reported as shapes.*; and a
    vehicle in a lane the model lacks names that vehicle."""
    import pandas as pd

    from bridgevbi.bridge.beam import beam_modal_model

    ds = beam_modal_model([20.0], 5e9, 4000.0, n_modes=3).to_dataset()
    pd.DataFrame(
        {"x": ds.x.values, **{f"mode_{i + 1}": ds.mode_shape.values[0, :, i] for i in range(3)}}
    ).to_csv(tmp_path / "shapes.csv", index=False)
    freq = ds.frequency.values
    for column, values, key in [
        ("modal_mass", [1.0, 1.0, -2.0], "modal_mass"),
        ("frequency", [freq[0], -5.0, freq[2]], "frequency"),
    ]:
        table = {"mode": [1, 2, 3], "frequency": freq, column: values}
        pd.DataFrame(table).to_csv(tmp_path / "freqs.csv", index=False)
        scenario = {
            **SCENARIO,
            "bridge": {
                "modal_file": {
                    "shapes": str(tmp_path / "shapes.csv"),
                    "frequencies": str(tmp_path / "freqs.csv"),
                }
            },
            "output": {"stations": [10.0], "recovery": "modal_sum"},
        }
        with pytest.raises(ScenarioError, match=rf"^bridge\.modal_file\.frequencies\.{key}:"):
            bridgevbi.simulate(scenario)
    two_lane = tmp_path / "two.nc"
    from bridgevbi.io import write_netcdf_atomic

    write_netcdf_atomic(beam_modal_model([20.0], 5e9, 4000.0, n_modes=3).with_lanes(2).to_dataset(), two_lane)
    scenario = {
        **SCENARIO,
        "bridge": {"modal_file": str(two_lane)},
        "output": {"stations": [10.0]},
        "vehicles": [SCENARIO["vehicles"][0], dict(SCENARIO["vehicles"][0], lane=2, position=-15.0)],
    }
    with pytest.raises(ScenarioError, match=r"^vehicles\[1\]\.lane: lane index 2 does not exist"):
        bridgevbi.simulate(scenario)


def test_a_profile_in_millimetres_warns(tmp_path):
    """A measured profile whose elevations reach 5 (mm read as m) runs, with a warning."""
    import pandas as pd

    pd.DataFrame(
        {"x": np.arange(-10.0, 40.0, 0.1), "elevation": 5.0 * np.sin(np.arange(-10.0, 40.0, 0.1))}
    ).to_csv(tmp_path / "p.csv", index=False)
    scenario = {
        **SCENARIO,
        "road": {
            "approach_length": 5.0,
            "roughness": "none",
            "features": [{"kind": "profile", "file": str(tmp_path / "p.csv")}],
        },
    }
    _, caught = _warnings(scenario)
    assert any(w.startswith("road.features[0].file:") and "in metres" in w for w in caught), caught


def test_approaches_too_long_to_leave_name_the_approach_length():
    """Approaches of 1e7 m used to be blamed on solver.duration."""
    with pytest.raises(ScenarioError, match=r"^road\.approach_length: a vehicle starts 1e\+07 m"):
        bridgevbi.simulate(
            {
                **SCENARIO,
                "road": {"approach_length": 1e7, "roughness": "none"},
                "vehicles": [
                    {"model": "moving_force", "parameters": {"load": 1e5}, "speed": 20.0, "position": -1e7}
                ],
            }
        )


def test_study_tables_say_where_there_is_no_daf():
    """The pier of two spans has no displacement DAF (the static displacement is zero
    there): the samples keep NaN, and daf_summary says so in its notes instead of a row of
    huge numbers."""
    from bridgevbi.study import summarize_event
    from bridgevbi.study.tables import daf_summary

    scenario = {
        **SCENARIO,
        "bridge": {**SCENARIO["bridge"], "spans": [20.0, 20.0], "modes": 4},
        "output": {"stations": [10.0, 20.0]},
    }
    samples = []
    for _i in range(2):
        ds, _ = _warnings(scenario)
        samples.append(summarize_event(ds, {"bridge": "two_span", "road_class": "A"}))
    import xarray as xr

    table = daf_summary(xr.concat(samples, dim="sample"))
    assert np.isfinite(table["mean"]).all()
    assert not ((table.station == 20.0) & (table.response == "displacement")).any()
    assert any(
        n.startswith("No displacement DAF at two_span, 20 m in 2 of 2 samples") for n in table.attrs["notes"]
    )


def test_a_stage_that_cannot_write_ends_with_one_line(tmp_path, capsys):
    """A full disk in a workflow stage: one line in the stage's log and on stderr, exit 1
    (Snakemake marks the job failed; the chunks already written stay for the rerun)."""
    from bridgevbi.errors import OutputError
    from bridgevbi.study.pipeline import stage_errors

    log = tmp_path / "stage.log"
    with pytest.raises(SystemExit) as stop:
        with stage_errors(log):
            raise OutputError(tmp_path / "samples.nc", "no space left on device")
    assert stop.value.code == 1
    assert (
        log.read_text().strip() == f"error: cannot write {tmp_path / 'samples.nc'}: no space left on device"
    )
    assert capsys.readouterr().err.strip().splitlines() == [log.read_text().strip()]


def test_a_wheelbase_longer_than_any_road_vehicle_warns():
    scenario = {
        **SCENARIO,
        "bridge": {**SCENARIO["bridge"], "spans": [40.0]},
        "road": {"approach_length": 45.0, "roughness": "none"},
        "vehicles": [
            {
                "model": "moving_force",
                "speed": 20.0,
                "position": -1.0,
                "parameters": {"axle_loads": [1e5, 1e5], "axle_spacings": [40.0]},
            }
        ],
    }
    _, caught = _warnings(scenario)
    assert any(
        w.startswith("vehicles[0].parameters: the front to rear axle distance is 40 m") for w in caught
    )
    from bridgevbi.solve.checks import PLAUSIBLE
    from bridgevbi.vehicles.database import load_vehicle_database, vehicle_from_database

    longest = max(vehicle_from_database(v).length for v in load_vehicle_database())
    assert longest < PLAUSIBLE["wheelbase"][1]  # no database vehicle warns


def test_vehicles_that_overlap_only_before_the_simulated_road_do_not_warn():
    """A stream keeps its vehicles apart near the deck only: worked back to t = 0, a faster
    vehicle that entered first may overlap a slower one far before the approach, where
    neither is simulated yet (here 25 and 15 m/s, 2 m apart at -260 m: 80 m apart when the
    leader reaches the approach). The default study gave this false alarm in 6 of 879
    samples."""
    far = [
        {"model": "M2", "speed": 25.0, "position": -260.0},
        {"model": "M2", "speed": 15.0, "position": -262.0},
        SCENARIO["vehicles"][0],
    ]
    _, caught = _warnings({**SCENARIO, "vehicles": far})
    assert not [w for w in caught if "two vehicles in one place" in w], caught
