"""Malformed and implausible inputs through the command line, counted by outcome.

Each case writes its input files into a fresh folder and runs ``python -m bridgevbi.cli
<command>`` there, in a process of its own (4 GiB of memory, 120 s), then classifies what
happened:

- ``error``: exit status 2 (or 1 for a file that cannot be written) with one ``error:`` line
  naming a key, and no output file;
- ``warning``: exit status 0 with at least one one-line ``warning:``;
- ``traceback``: a Python traceback, or the process killed for memory or time;
- ``accepted``: exit status 0 without a warning, for input that should not pass silently.

Usage::

    python benchmarks/input_corpus.py            # the package on the path
    PYTHONPATH=/old/checkout/src python benchmarks/input_corpus.py   # an older version

It prints one line per case and the counts. The cases follow issue 9's classes; the test
suite (tests/test_input_errors.py) asserts the messages of most of them.
"""

from __future__ import annotations

import math
import resource
import subprocess
import sys
import tempfile
from pathlib import Path

import yaml

import bridgevbi

BASE = {
    "bridge": {"spans": [20.0], "flexural_rigidity": 5e9, "mass_per_length": 4000.0, "modes": 3},
    "vehicles": [{"model": "moving_force", "parameters": {"load": 1e5}, "speed": 20.0, "position": -5.0}],
    "road": {"approach_length": 5.0, "roughness": "none"},
    "solver": {"time_step": 0.005},
}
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
WIM = "timestamp,lane,direction,speed,axle_spacings,axle_loads\n"


def scenario(**changes):
    out = yaml.safe_load(yaml.safe_dump(BASE))
    for path, value in changes.items():
        node = out
        parts = path.split("__")
        for p in parts[:-1]:
            node = node[int(p)] if isinstance(node, list) else node[p]
        last = parts[-1]
        if isinstance(node, list):
            node[int(last)] = value
        else:
            node[last] = value
    return out


def vehicle(model, params, **extra):
    return [{"model": model, "parameters": params, "speed": 20.0, "position": -5.0, **extra}]


#: (name, command, files {name: text or bytes or mapping}, extra args)
CASES = [
    # --- tracebacks of the issue
    ("time_step NaN", "simulate", {"s.yaml": scenario(solver__time_step=math.nan)}, []),
    ("duration inf", "simulate", {"s.yaml": scenario(solver={"time_step": 0.005, "duration": math.inf})}, []),
    (
        "free_vibration NaN",
        "simulate",
        {"s.yaml": scenario(solver={"time_step": 0.005, "free_vibration": math.nan})},
        [],
    ),
    (
        "axle_loads empty",
        "simulate",
        {"s.yaml": scenario(vehicles=vehicle("moving_force", {"axle_loads": [], "axle_spacings": []}))},
        [],
    ),
    (
        "axle_loads nested",
        "simulate",
        {
            "s.yaml": scenario(
                vehicles=vehicle("moving_force", {"axle_loads": [[1e5, 1e5]], "axle_spacings": [3.0]})
            )
        },
        [],
    ),
    (
        "axle_loads text",
        "simulate",
        {
            "s.yaml": scenario(
                vehicles=vehicle("moving_force", {"axle_loads": ["a", 1e5], "axle_spacings": [3.0]})
            )
        },
        [],
    ),
    (
        "axle_offsets nested",
        "simulate",
        {"s.yaml": scenario(vehicles=vehicle("rigid_truck", {**RIGID, "axle_offsets": [[2.0, -2.0]]}))},
        [],
    ),
    (
        "axle_offsets text",
        "simulate",
        {"s.yaml": scenario(vehicles=vehicle("rigid_truck", {**RIGID, "axle_offsets": ["a", -2.0]}))},
        [],
    ),
    (
        "axle_masses nested",
        "simulate",
        {"s.yaml": scenario(vehicles=vehicle("rigid_truck", {**RIGID, "axle_masses": [[500, 500]]}))},
        [],
    ),
    ("scenario not UTF-8", "simulate", {"s.yaml": "name: caf\u00e9\n".encode("latin-1")}, []),
    ("scenario YAML syntax", "simulate", {"s.yaml": b"bridge: {spans: [20.0]\n  vehicles: [\n"}, []),
    (
        "duplicate YAML key",
        "simulate",
        {"s.yaml": b"solver: {time_step: 0.01}\nsolver: {time_step: 0.02}\n"},
        [],
    ),
    ("traffic YAML syntax", "traffic", {"t.yaml": b"n_vehicles: 10\nlanes: [{lane: 0\n"}, []),
    (
        "WIM not UTF-8",
        "wim",
        {"w.csv": (WIM + "2024-05-01T08:00:00,0,1,2\u00e9,3.0,50;50\n").encode("latin-1")},
        [],
    ),
    (
        "span 20 km",
        "simulate",
        {
            "s.yaml": scenario(
                bridge={"spans": [20000.0], "flexural_rigidity": 5e9, "mass_per_length": 4000.0, "modes": 3}
            )
        },
        [],
    ),
    (
        "element_length 1e-4",
        "simulate",
        {"s.yaml": scenario(bridge={**BASE["bridge"], "element_length": 1e-4})},
        [],
    ),
    (
        "approach_length 1e7",
        "simulate",
        {
            "s.yaml": scenario(
                road={"approach_length": 1e7, "roughness": "none"},
                vehicles=[
                    {"model": "moving_force", "parameters": {"load": 1e5}, "speed": 20.0, "position": -1e7}
                ],
            )
        },
        [],
    ),
    ("traffic duration 1e9", "traffic", {"t.yaml": {"duration": 1e9}}, []),
    ("traffic n_vehicles 1e8", "traffic", {"t.yaml": {"n_vehicles": 100_000_000}}, []),
    # --- events that never load the deck
    (
        "vehicle past the deck, driving away",
        "simulate",
        {
            "s.yaml": scenario(
                vehicles=[
                    {"model": "moving_force", "parameters": {"load": 1e5}, "speed": 20.0, "position": 40.0}
                ]
            )
        },
        [],
    ),
    (
        "duration too short to reach the deck",
        "simulate",
        {"s.yaml": scenario(solver={"time_step": 0.005, "duration": 0.1})},
        [],
    ),
    (
        "speed jumps the deck",
        "simulate",
        {
            "s.yaml": scenario(
                vehicles=[
                    {"model": "moving_force", "parameters": {"load": 1e5}, "speed": 100.0, "position": -5.0}
                ],
                solver={"time_step": 0.5},
            )
        },
        [],
    ),
    # --- numerics
    ("time_step 0.2 s (f1 4.4 Hz)", "simulate", {"s.yaml": scenario(solver={"time_step": 0.2})}, []),
    (
        "Newmark beta 0.01",
        "simulate",
        {
            "s.yaml": scenario(
                bridge={**BASE["bridge"], "modes": 10}, solver={"time_step": 0.005, "newmark": {"beta": 0.01}}
            )
        },
        [],
    ),
    (
        "1 m bump on a 2 m grid",
        "simulate",
        {
            "s.yaml": scenario(
                road={
                    "approach_length": 5.0,
                    "roughness": "none",
                    "grid_spacing": 2.0,
                    "features": [{"kind": "bump", "position": 10.0, "length": 1.0, "height": 0.02}],
                }
            )
        },
        [],
    ),
    (
        "iterative never converges",
        "simulate",
        {
            "s.yaml": scenario(
                vehicles=vehicle(
                    "quarter_car",
                    {
                        "sprung_mass": 4000.0,
                        "unsprung_mass": 400.0,
                        "suspension_stiffness": 4e5,
                        "suspension_damping": 1e4,
                        "tyre_stiffness": 2e6,
                        "tyre_damping": 1e3,
                    },
                ),
                solver={"time_step": 0.005, "method": "iterative", "tolerance": 1e-15, "max_iterations": 2},
            )
        },
        [],
    ),
    # --- stations where a DAF means nothing
    ("station at a support", "simulate", {"s.yaml": scenario(output={"stations": [0.0]})}, []),
    # --- plausibility
    ("EI 5e15", "simulate", {"s.yaml": scenario(bridge={**BASE["bridge"], "flexural_rigidity": 5e15})}, []),
    (
        "mass per length 4 kg/m",
        "simulate",
        {"s.yaml": scenario(bridge={**BASE["bridge"], "mass_per_length": 4.0})},
        [],
    ),
    (
        "gross weight 100 MN",
        "simulate",
        {"s.yaml": scenario(vehicles=vehicle("moving_force", {"load": 1e8}))},
        [],
    ),
    (
        "speed 80 m/s (km/h?)",
        "simulate",
        {
            "s.yaml": scenario(
                vehicles=[
                    {"model": "moving_force", "parameters": {"load": 1e5}, "speed": 80.0, "position": -5.0}
                ]
            )
        },
        [],
    ),
    (
        "centre of mass outside the axles",
        "simulate",
        {"s.yaml": scenario(vehicles=vehicle("rigid_truck", {**RIGID, "axle_offsets": [5.0, 2.0]}))},
        [],
    ),
    (
        "two vehicles in one place",
        "simulate",
        {
            "s.yaml": scenario(
                vehicles=[
                    {"model": "M2", "speed": 20.0, "position": 2.0},
                    {"model": "M2", "speed": 20.0, "position": 0.0},
                ]
            )
        },
        [],
    ),
    (
        "acceleration 15 m/s2",
        "simulate",
        {
            "s.yaml": scenario(
                vehicles=[
                    {
                        "model": "moving_force",
                        "parameters": {"load": 1e5},
                        "speed": 20.0,
                        "position": -5.0,
                        "acceleration": 15.0,
                    }
                ]
            )
        },
        [],
    ),
    (
        "WIM speeds in km/h",
        "wim",
        {"w.csv": WIM + "2024-05-01T08:00:00,0,1,90,3.0,50;50\n2024-05-01T08:00:01,0,1,95,3.0,50;50\n"},
        [],
    ),
    ("WIM axle loads in N", "wim", {"w.csv": WIM + "2024-05-01T08:00:00,0,1,20,3.0,50000;50000\n"}, []),
    # --- input silently ignored or overridden
    (
        "speed beside a trajectory",
        "simulate",
        {
            "s.yaml": scenario(
                vehicles=[
                    {
                        "model": "moving_force",
                        "parameters": {"load": 1e5},
                        "speed": 20.0,
                        "trajectory": {"time": [0.0, 2.0], "position": [-5.0, 35.0]},
                    }
                ]
            )
        },
        [],
    ),
    (
        "more damping ratios than modes",
        "simulate",
        {"s.yaml": scenario(bridge={**BASE["bridge"], "damping_ratio": [0.02] * 5})},
        [],
    ),
    (
        "feature outside the road",
        "simulate",
        {
            "s.yaml": scenario(
                road={
                    "approach_length": 5.0,
                    "roughness": "none",
                    "features": [{"kind": "bump", "position": 500.0, "length": 1.0, "height": 0.02}],
                }
            )
        },
        [],
    ),
    # --- empty results
    (
        "WIM every row bad, skipped",
        "wim",
        {"w.csv": WIM + "x,0,1,20,3.0,50;50\ny,0,1,abc,3.0,50;50\n"},
        ["--skip-bad-rows"],
    ),
    # --- messages that name the key
    (
        "approach_length NaN",
        "simulate",
        {"s.yaml": scenario(road={"approach_length": math.nan, "roughness": "none"})},
        [],
    ),
    (
        "free_vibration 1e6",
        "simulate",
        {"s.yaml": scenario(solver={"time_step": 0.005, "free_vibration": 1e6})},
        [],
    ),
    ("unknown solver key", "simulate", {"s.yaml": scenario(solver={"time_stepp": 0.005})}, []),
    (
        "damping ratio 1.2 in a list",
        "simulate",
        {"s.yaml": scenario(bridge={**BASE["bridge"], "damping_ratio": [0.03, 0.03, 1.2]})},
        [],
    ),
]

#: Valid controls: they must run without error or warning.
CONTROLS = [
    ("control: moving force", "simulate", {"s.yaml": BASE}, []),
    (
        "control: M2 truck on class B",
        "simulate",
        {
            "s.yaml": scenario(
                vehicles=[{"model": "M2", "speed": 20.0, "position": -10.0}],
                road={"approach_length": 10.0, "roughness": "B"},
            )
        },
        [],
    ),
    ("control: WIM", "wim", {"w.csv": WIM + "2024-05-01T08:00:00,0,1,20,3.5;1.3,60;100;100\n"}, []),
]


def _write(folder: Path, files: dict) -> None:
    for name, content in files.items():
        path = folder / name
        if isinstance(content, dict):
            path.write_text(yaml.safe_dump(content))
        elif isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content)


def _args(command: str, folder: Path, extra) -> list[str]:
    if command == "simulate":
        return ["simulate", str(folder / "s.yaml"), "-o", str(folder / "out.nc"), "-q", *extra]
    if command == "traffic":
        return ["traffic", str(folder / "t.yaml"), "-o", str(folder / "out.parquet"), *extra]
    if command == "wim":
        return ["wim", str(folder / "w.csv"), "-o", str(folder / "out.parquet"), *extra]
    raise ValueError(command)


#: Limits of one case's process: what a machine would refuse (memory) or a user give up
#: waiting for (time); reaching either counts as a crash, like a traceback.
MEMORY_LIMIT = 4 * 2**30
TIME_LIMIT = 120


def _limit_memory():
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))


def run_case(case) -> tuple[str, str]:
    """(outcome, first line of what the user saw), from ``python -m bridgevbi.cli`` run as
    a user runs it, in a process of its own with :data:`MEMORY_LIMIT` and :data:`TIME_LIMIT`."""
    _name, command, files, extra = case
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        _write(folder, files)
        try:
            proc = subprocess.run(
                [sys.executable, "-m", "bridgevbi.cli", *_args(command, folder, extra)],
                capture_output=True,
                text=True,
                timeout=TIME_LIMIT,
                cwd=folder,
                preexec_fn=_limit_memory,
            )
        except subprocess.TimeoutExpired:
            return "traceback", f"(no answer within {TIME_LIMIT} s)"
        lines = [ln for ln in proc.stderr.splitlines() if ln.strip()]
        if "Traceback (most recent call last)" in proc.stderr or proc.returncode < 0:
            last = lines[-1] if lines else f"(killed, signal {-proc.returncode})"
            return "traceback", last[:160]
        wrote = any(p.name.startswith("out") for p in folder.iterdir())
        if proc.returncode != 0:
            errors = [ln for ln in lines if ln.startswith("error: ")]
            one_line = len(errors) == 1 and len([ln for ln in lines if not ln.startswith("warning: ")]) == 1
            return ("error" if one_line and not wrote else "error (unclear)"), (errors or lines or [""])[0][
                :160
            ]
        warned = [ln for ln in lines if ln.startswith("warning: ") or "Warning" in ln]
        if warned:
            return "warning", warned[0][:160]
        return "accepted", ""


def main() -> int:
    print(f"bridgevbi {bridgevbi.__version__} from {Path(bridgevbi.__file__).parent}")
    counts = {}
    for case in CASES:
        outcome, text = run_case(case)
        counts[outcome] = counts.get(outcome, 0) + 1
        print(f"{outcome:16s} {case[0]:40s} {text}")
    print()
    for case in CONTROLS:
        outcome, text = run_case(case)
        print(f"{'ok' if outcome == 'accepted' else 'CONTROL ' + outcome:16s} {case[0]:40s} {text}")
    print()
    print(
        f"{len(CASES)} malformed or implausible inputs: "
        + ", ".join(f"{k} {v}" for k, v in sorted(counts.items()))
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
