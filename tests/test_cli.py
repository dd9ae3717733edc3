"""Command line: a good scenario writes a complete NetCDF, a bad one writes nothing."""

import subprocess
import sys

import pytest
import xarray as xr
import yaml
from inputs import LIGHT_QUARTER_CAR

from bridgevbi.cli import main

GOOD = {
    "bridge": {"spans": [20.0], "flexural_rigidity": 5e9, "mass_per_length": 4000.0, "modes": 4},
    "vehicles": [
        {
            "model": "quarter_car",
            "parameters": LIGHT_QUARTER_CAR,
            "speed": 20.0,
            "position": -10.0,
        }
    ],
    "road": {"approach_length": 10.0, "roughness": "B"},
}


def _write(tmp_path, data, name="s.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    return path


def test_simulate_writes_netcdf(tmp_path, capsys):
    out = tmp_path / "event.nc"
    assert main(["simulate", str(_write(tmp_path, GOOD)), "-o", str(out)]) == 0
    ds = xr.open_dataset(out)
    assert ds.displacement.sizes["station"] == 1
    assert ds.attrs["sign_convention"].startswith("vertical displacement")
    assert "DAF_w" in capsys.readouterr().out


def test_exponent_numbers_in_yaml_are_numbers(tmp_path):
    """PyYAML reads 5e9 as a string; scenarios must accept it as a number."""
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(GOOD).replace("5000000000.0", "5e9"))
    assert "5e9" in path.read_text()
    assert main(["simulate", str(path), "-q"]) == 0


def test_invalid_scenario_exits_2_and_writes_nothing(tmp_path):
    bad = yaml.safe_load(yaml.safe_dump(GOOD))
    bad["vehicles"][0]["parameters"]["tyre_stiffness"] = -1.0
    out = tmp_path / "event.nc"
    proc = subprocess.run(
        [sys.executable, "-m", "bridgevbi.cli", "simulate", str(_write(tmp_path, bad)), "-o", str(out)],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 2
    assert "vehicles[0].parameters.tyre_stiffness" in proc.stderr
    assert "Traceback" not in proc.stderr
    assert not out.exists() and not list(tmp_path.glob("*.nc*"))


def test_unknown_key_is_named(tmp_path, capsys):
    bad = dict(GOOD, solver={"metod": "coupled"})
    assert main(["simulate", str(_write(tmp_path, bad))]) == 2
    assert "solver" in capsys.readouterr().err


def test_summary_prints_the_signed_peak_moment_at_a_pier(tmp_path, capsys):
    """Over the pier of two equal spans a load anywhere gives a hogging moment, so the
    peak moment printed is negative, it is the one the DAF is made of (max|M|), and its
    static value matches the two-span influence-line peak.

    Reference: for two equal spans L and a unit load at distance a from the end support,
    the pier moment is -a(L² - a²)/(4L²) (three-moment equation); its extreme is at
    a = L/√3, -L/(6√3) per unit load. A single 100 kN moving force at 5 m/s (speed parameter
    α = v/(2 f₁ L) ≈ 0.03, so DAF within a few per cent of 1)
    then gives -100e3 · L/(6√3) static; 1 % tolerance for the load-position sampling of
    the 2 ms time steps and the FE influence line.
    """
    import numpy as np

    L = 20.0
    scenario = {
        "bridge": {"spans": [L, L], "flexural_rigidity": 5e9, "mass_per_length": 4000.0, "modes": 6},
        "vehicles": [
            {"model": "moving_force", "parameters": {"load": 100e3}, "speed": 5.0, "position": -1.0}
        ],
        "road": {"approach_length": 1.0, "roughness": "none"},
        "solver": {"method": "moving_force", "time_step": 0.002},
        "output": {"stations": [L]},
    }
    assert main(["simulate", str(_write(tmp_path, scenario))]) == 0
    line = next(ln for ln in capsys.readouterr().out.splitlines() if ln.startswith("station"))
    moment = float(line.split("peak moment")[1].split("kN m")[0])
    static = float(line.split("hogging (static")[1].split("kN m")[0])
    assert moment < 0 and static < 0, line
    expected = -100e3 * L / (6 * np.sqrt(3)) / 1e3
    assert static == pytest.approx(expected, rel=0.01), line
    assert abs(moment) == pytest.approx(abs(static), rel=0.05), line  # crawl: DAF ~ 1
