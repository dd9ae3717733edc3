"""Installation as a user gets it: the README's extras bring what its commands need, and a
normal (non-editable) wheel installed outside the checkout finds its package data."""

import os
import re
import subprocess
import sys
import sysconfig
from importlib import metadata
from pathlib import Path

import pytest
import tomllib
from packaging.requirements import Requirement

ROOT = Path(__file__).resolve().parents[1]


def _closure(requirements):
    """Names of the installed distributions that ``requirements`` pull in, transitively,
    with their extras, as pip resolves them (markers evaluated for this interpreter)."""
    seen, todo = set(), [Requirement(r) for r in requirements]
    while todo:
        req = todo.pop()
        key = (req.name.lower().replace("_", "-"), tuple(sorted(req.extras)))
        if key in seen:
            continue
        seen.add(key)
        try:
            dist_requires = metadata.requires(req.name) or []
        except metadata.PackageNotFoundError:
            continue
        for text in dist_requires:
            sub = Requirement(text)
            # `extra == "reports"` holds only when the extra was asked for; other markers
            # (python_version, platform) are evaluated for this interpreter
            if sub.marker is None or any(sub.marker.evaluate({"extra": e}) for e in (*req.extras, "")):
                todo.append(sub)
    return {name for name, _ in seen}


def test_workflow_extra_brings_what_the_report_needs():
    """`snakemake --report` (README) imports pygments; the README's install of the
    workflow extra, without the test extra (pytest brings pygments too), must bring it."""
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    needed = project["dependencies"] + project["optional-dependencies"]["workflow"]
    report_module = Path(
        metadata.distribution("snakemake").locate_file("snakemake/report/html_reporter/__init__.py")
    )
    assert re.search(r"^\s*(from|import) pygments", report_module.read_text(), re.M), (
        "snakemake's report no longer imports pygments: revisit this test"
    )
    assert "pygments" in _closure(needed)


@pytest.mark.slow
@pytest.mark.skipif(os.environ.get("BRIDGEVBI_SKIP_WHEEL_TEST") == "1", reason="asked to skip")
def test_wheel_installed_outside_the_checkout_runs_a_database_vehicle(tmp_path):
    """Build the wheel, install it without its dependencies into a fresh virtual
    environment outside the checkout (the dependencies come from this environment's
    site-packages through PYTHONPATH, which processes no .pth file, so the editable
    install of the checkout is not visible), and simulate a database truck there."""
    wheels = tmp_path / "wheels"
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--quiet", "-w", str(wheels), str(ROOT)],
        check=True,
        capture_output=True,
        timeout=600,
    )
    wheel = next(wheels.glob("bridgevbi-*.whl"))
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True, timeout=120)
    python = venv / "bin" / "python"
    subprocess.run(
        [sys.executable, "-m", "pip", "--python", str(python), "install", "--no-deps", "--quiet", str(wheel)],
        check=True,
        capture_output=True,
        timeout=300,
    )
    work = tmp_path / "elsewhere"
    work.mkdir()
    (work / "truck.yaml").write_text(
        "bridge: {spans: [20.0], flexural_rigidity: 2.0e10, mass_per_length: 1.2e4, modes: 4}\n"
        "vehicles: [{model: DIVINE_steel, speed: 20.0, position: -20.0}]\n"
        "road: {approach_length: 20.0, roughness: none}\n"
        "solver: {method: moving_force, time_step: 0.01}\n"
    )
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "BRIDGEVBI_VEHICLE_DATABASE")}
    env["PYTHONPATH"] = sysconfig.get_paths()["purelib"]
    where = subprocess.run(
        [
            str(python),
            "-c",
            "import bridgevbi, bridgevbi.vehicles.database as d; "
            "print(bridgevbi.__file__); print(d.default_database_path())",
        ],
        cwd=work,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert where.returncode == 0, where.stderr
    module, database = where.stdout.split()
    assert Path(module).is_relative_to(venv) and Path(database).is_relative_to(venv), where.stdout
    assert not Path(module).is_relative_to(ROOT)
    assert (Path(module).parent / "py.typed").exists()  # PEP 561: type checkers use the hints
    proc = subprocess.run(
        [str(venv / "bin" / "bridgevbi"), "simulate", "truck.yaml", "-o", "truck.nc"],
        cwd=work,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "DAF_w" in proc.stdout and (work / "truck.nc").stat().st_size > 1000
