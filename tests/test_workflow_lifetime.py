"""The lifetime stages of the workflow end to end on a tiny study (20 blocks): every output
is written, the tables have their rows, the engine's static peaks of the solved block-maximum
events agree with the static pass's block maxima, and a lifetime key given badly stops the
run before any job, naming the key."""

import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr
import yaml

ROOT = Path(__file__).resolve().parents[1]
TINY = ROOT / "tests" / "data" / "tiny_lifetime.yaml"
SNAKEMAKE = [sys.executable, "-m", "snakemake"]
OUT = Path(tempfile.mkdtemp(prefix="bridgevbi-lifetime-"))

pytestmark = pytest.mark.skipif(shutil.which("snakemake") is None, reason="snakemake not installed")


def run(*args, timeout=600):
    args = [*args, "--config", f"results_dir={OUT}"]
    return subprocess.run(SNAKEMAKE + list(args), cwd=ROOT, capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="module")
def study():
    proc = run("--cores", "2", "--configfile", str(TINY), "--quiet")
    assert proc.returncode == 0, proc.stderr[-3000:]
    yield OUT / "ci_lifetime"
    shutil.rmtree(OUT, ignore_errors=True)


@pytest.mark.slow
def test_lifetime_outputs(study):
    ex = study / "extremes"
    static = xr.load_dataset(ex / "span15" / "static.nc")
    dynamic = xr.load_dataset(ex / "span15" / "dynamic.nc")
    stats = xr.load_dataset(ex / "span15.nc")
    assert static.sizes["block"] == 20 and list(static.response.values) == ["bending_moment", "displacement"]
    assert static.attrs["vehicles_per_day"] > 0
    # every critical event solved once per road class, with its fatigue damage
    assert set(dynamic.road_class.values) == {"B"}
    assert (dynamic.critical.values == 1).sum() >= 20
    assert (dynamic.static_fatigue_damage.values > 0).any() and (dynamic.fatigue_damage.values > 0).any()
    # the engine's static peak of each block-maximum event (solved: it is critical) equals
    # the static pass's block maximum within 5 %: both sample a moment cusp on a grid
    # (0.02 s here, 0.01 s in the engine), missing up to v dt / 2 of travel of the peak
    moment = static.block_maximum.sel(response="bending_moment").values[:, 0]
    events = static.block_maximum_event.sel(response="bending_moment").values[:, 0]
    peaks = dict(zip(dynamic.event_id.values.tolist(), dynamic.peak_static_bending_moment.values[:, 0]))
    engine = np.array([peaks[int(e)] for e in events])
    np.testing.assert_allclose(engine, np.abs(moment), rtol=0.05)
    assert np.all(moment > 0)  # midspan: sagging
    # each block's dynamic maximum is at least the dynamic peak of its static-maximum event,
    # which is solved: above 0.9 of the static maximum (the DAF of a solved event seldom
    # falls below 0.95 on these roads)
    dyn = stats.block_maximum.sel(case="dynamic B", response="bending_moment").values[:, 0]
    stat = stats.block_maximum.sel(case="static", response="bending_moment").values[:, 0]
    assert np.all(dyn >= 0.9 * stat)
    ext = pd.read_csv(study / "tables" / "extremes.csv")
    assert set(ext.case) == {"static", "dynamic B"} and set(ext.return_period_years) == {75, 100, 1000}
    assert len(ext) == 2 * 2 * 3  # responses x cases x periods at one station
    assert ext.loc[ext.case == "dynamic B", "dynamic_ratio"].notna().all()
    fat = pd.read_csv(study / "tables" / "fatigue.csv")
    assert len(fat) == 1 and fat.static_damage_per_year.iloc[0] > 0
    assert "DFF" in (study / "tables" / "fatigue.md").read_text()
    for name in ("return_levels", "gev_qq", "mean_residual_life", "dynamic_vs_static"):
        assert (study / "figures" / "lifetime" / f"{name}_span15.png").stat().st_size > 10_000


@pytest.mark.slow
def test_a_bad_lifetime_key_stops_the_run_naming_it(tmp_path):
    cfg = yaml.safe_load(TINY.read_text())
    cfg["lifetime"]["traffic"] = "cars"
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(cfg))
    proc = run("--cores", "1", "--configfile", str(path), "--dry-run")
    assert proc.returncode != 0
    assert "error: config: lifetime.traffic:" in proc.stderr
