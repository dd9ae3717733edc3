"""numba kernels: one compiled version for every caller, compiled once per machine, and a
study's workers load it from the cache instead of compiling it."""

import subprocess
import sys

import numpy as np
from inputs import QUARTER_CAR

import bridgevbi
from bridgevbi.bridge.beam import beam_modal_model
from bridgevbi.io import write_netcdf_atomic
from bridgevbi.solve import solvers
from bridgevbi.warmup import warm_up


def _scenario(bridge, speed=15.0, method="coupled"):
    return {
        "bridge": bridge,
        "vehicles": [{"model": "quarter_car", "parameters": QUARTER_CAR, "speed": speed, "position": -10.0}],
        "road": {"approach_length": 10.0, "roughness": "B"},
        "solver": {"time_step": 0.01, "method": method},
    }


def _modal_file(tmp_path):
    path = tmp_path / "modes.nc"
    write_netcdf_atomic(beam_modal_model([20.0], 5e9, 1e4, n_modes=4).to_dataset(), path)
    return str(path)


def test_every_caller_runs_one_compiled_version(tmp_path):
    """A built-in beam (arrays built in place), an imported modal file (read-only arrays
    from the cache of modal files) and the warm-up's event all call the same compiled
    version of each kernel: the read-only flag is part of numba's argument type, and a
    second version would be compiled (15-30 s) by whichever caller came second."""
    beam = {"spans": [20.0], "flexural_rigidity": 5e9, "mass_per_length": 1e4, "modes": 4}
    for method in ("coupled", "iterative"):
        bridgevbi.simulate(_scenario(beam, method=method), rng=np.random.default_rng(1))
        bridgevbi.simulate(
            _scenario({"modal_file": _modal_file(tmp_path)}, method=method), rng=np.random.default_rng(1)
        )
    warm_up()
    assert len(solvers._coupled_kernel.overloads) == 1
    assert len(solvers._iterative_kernel.overloads) == 1


STUDY_SCRIPT = """
import json, sys
from bridgevbi.study import run_samples
from bridgevbi.warmup import cache_state

if __name__ == "__main__":
    scenarios = json.loads(sys.argv[1])
    lines = []
    ds = run_samples(scenarios, sys.argv[2], chunk_size=1, n_workers=2, seed=3, log=lines.append)
    print(json.dumps({"parent_compiled": cache_state()["coupled"]["compiled"],
                      "workers_compiled": ds.attrs["kernel_compiled_processes"],
                      "workers_loaded": ds.attrs["kernel_loaded_processes"], "log": lines}))
"""


def test_on_an_empty_cache_the_parent_compiles_once_and_the_workers_load(tmp_path):
    """A study started on an empty numba cache (a fresh NUMBA_CACHE_DIR, as on a new
    machine): the calling process compiles the kernel once, its two dask workers load it
    from the cache and compile nothing; a later process compiles nothing either. Without
    the warm-up each worker would compile in its first chunk; with two array types the
    workers' read-only modal arrays would need a second version."""
    import json
    import os

    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba_cache")}
    script = tmp_path / "study.py"
    script.write_text(STUDY_SCRIPT)
    modal = _modal_file(tmp_path)
    scenarios = [_scenario({"modal_file": modal}, speed=14.0 + i) for i in range(4)]
    proc = subprocess.run(
        [sys.executable, str(script), json.dumps(scenarios), str(tmp_path / "chunks")],
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    assert out["parent_compiled"] == 1, out
    assert out["workers_compiled"] == 0 and out["workers_loaded"] >= 1, out
    again = subprocess.run(
        [
            sys.executable,
            "-c",
            "from bridgevbi.warmup import warm_up; print(warm_up(('coupled',))['coupled']['compiled'])",
        ],
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert again.stdout.strip() == "0", again.stdout + again.stderr


def test_warmup_command_reports_the_kernels(capsys):
    """`bridgevbi warmup` (README: once per machine of an external cluster) warms both
    kernels and says for each whether it was loaded or compiled."""
    from bridgevbi.cli import main

    assert main(["warmup"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("numba kernels coupled: ") and "iterative: " in out
