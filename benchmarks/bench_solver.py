"""Solver speed: microseconds per time step, and the iterative method's cost and error.

Run:  python benchmarks/bench_solver.py        (under a minute on 2 cores)

Prints measured figures only; targets are in the README of this folder.  Times are the
kernel's wall time divided by the number of steps, after a warm-up run (numba compiled and
cached), on one core.
"""

from __future__ import annotations

import os

# one BLAS thread: set before numpy (and the BLAS it loads) is imported
os.environ.setdefault("OMP_NUM_THREADS", "1")

import platform
import time

import numpy as np

from bridgevbi.simulation import prepare
from bridgevbi.solve.recovery import contact_positions
from bridgevbi.solve.solvers import SOLVERS

THREE_SPAN = {
    "spans": [40.0, 40.0, 40.0],
    "flexural_rigidity": 1.5e11,
    "mass_per_length": 2.4e4,
    "damping_ratio": 0.02,
}


def timed(scenario, repeat=3, **solver_kwargs):
    event = prepare(scenario)
    method = event.method
    best = np.inf
    result = None
    for _ in range(repeat):
        result = SOLVERS[method](
            event.problem, event.models, newmark=event.newmark, store_vehicle=False, **solver_kwargs
        )
        best = min(best, result.wall_time)
    return event, result, best / event.problem.n_steps * 1e6


def ways(scenario, label):
    """The same event with each way of solving the modal equations: us/step and counts."""
    lines = []
    base = None
    for way in ("direct", "auto"):
        _, result, us = timed(scenario, modal_solve=way)
        base = base or us
        counts = ", ".join(f"{k} {v}" for k, v in result.modal_solves.items() if v)
        lines.append(
            f"  {label}, modal solve {way:<6}: {us:8.2f} us/step ({base / us:5.2f} x direct; steps: {counts})"
        )
    return lines


def vehicles_on_deck(event):
    p = event.problem
    pos = contact_positions(p.front_position, p.direction, p.contact_offset, p.con_ptr)
    on = (pos >= event.bridge.start) & (pos <= event.bridge.end)
    per_vehicle = np.add.reduceat(on, p.con_ptr[:-1], axis=1) > 0
    return per_vehicle.sum(axis=1)


def case_one_truck():
    sc = {
        "bridge": {
            "spans": [30.0],
            "flexural_rigidity": 5e10,
            "mass_per_length": 1.5e4,
            "modes": 10,
            "damping_ratio": 0.02,
        },
        "vehicles": [{"model": "DIVINE_steel", "speed": 20.0, "position": -30.0}],
        "road": {"approach_length": 30.0, "roughness": "B"},
        "solver": {"time_step": 0.001},
    }
    event, _, us = timed(sc)
    return f"10 modes, 1 six-axle truck (9 DOF), {event.problem.n_steps} steps: {us:.2f} us/step"


def case_fifteen_trucks():
    vehicles = []
    for k in range(15):
        lane = k % 2
        vehicles.append(
            {"model": "M3", "speed": 20.0, "lane": lane, "position": 12.0 + 15.0 * (k // 2) + 7.0 * lane}
        )
    sc = {
        "bridge": dict(THREE_SPAN, modes=50),
        "vehicles": vehicles,
        "road": {"approach_length": 10.0, "roughness": "A"},
        "solver": {"time_step": 0.001, "duration": 0.5},
    }
    event, _, us = timed(sc)
    n_on = vehicles_on_deck(event)
    head = (
        f"50 modes, {n_on.min()}-{n_on.max()} four-axle trucks (M3, 6 DOF each) on the deck, "
        f"{event.problem.n_steps} steps: {us:.2f} us/step"
    )
    return "\n".join([head, *ways(sc, "15 trucks")])


def case_many_modes():
    """One five-axle truck (M5) on the three-span girder with 50, 100 and 200 modes: the
    cost of a step must not jump with the mode count (Woodbury: 5 contacts, not 200 modes)."""
    lines = []
    for nm in (50, 100, 200):
        sc = {
            "bridge": dict(THREE_SPAN, modes=nm),
            "vehicles": [{"model": "M5", "speed": 25.0, "position": -20.0}],
            "road": {"approach_length": 20.0, "roughness": {"class": "B", "seed": 1}},
            "solver": {"time_step": 0.002},
        }
        event, _, us = timed(sc)
        lines.append(f"{nm} modes, 1 truck (M5), {event.problem.n_steps} steps: {us:.2f} us/step")
        lines.extend(ways(sc, f"{nm} modes"))
    return "\n".join(lines)


def busy_flow(n=100, mean_gap=15.0, speed=40 / 3.6, seed=2018):
    """Stand-in busy flow for the benchmark (the traffic sampler is issue #3): classes
    M1–M7 uniform, clear gaps gamma-distributed with mean ``mean_gap`` [m], two lanes."""
    rng = np.random.default_rng(seed)
    classes = [f"M{k}" for k in range(1, 8)]
    vehicles = []
    front = {0: -60.0, 1: -60.0}
    lengths = {"M1": 5, "M2": 8, "M3": 12, "M4": 12, "M5": 14, "M6": 16, "M7": 16}
    for i in range(n):
        lane = i % 2
        cls = classes[rng.integers(7)]
        vehicles.append({"model": cls, "speed": speed, "lane": lane, "position": front[lane]})
        front[lane] -= lengths[cls] + rng.gamma(4.0, mean_gap / 4.0)
    return vehicles


def case_tvdum():
    sc = {
        "bridge": dict(THREE_SPAN, modes=50),
        "vehicles": busy_flow(),
        "road": {"approach_length": 50.0, "roughness": {"class": "A", "seed": 1}},
        "solver": {"time_step": 0.01},
        "output": {"stations": [20.0, 60.0, 100.0]},
    }
    event, ref, us = timed(sc, repeat=2)
    n_on = vehicles_on_deck(event)
    counts = ", ".join(f"{k} {v}" for k, v in ref.modal_solves.items() if v)
    lines = [
        f"TVDUM case: 3 x 40 m, 50 modes, 100 vehicles (M1-M7), dt 0.01 s, "
        f"{event.problem.n_steps} steps, {n_on.max()} vehicles on the deck at most "
        f"({n_on[n_on > 0].mean():.1f} on average while occupied)",
        f"  coupled (TVDUM):            {us:8.2f} us/step, 1 solve per step (modal solves: {counts})",
    ]
    phi = event.bridge.shape_at(0, np.array([60.0]))[0]
    w_ref = ref.q @ phi
    for tol_mm in (0.05, 0.15, 0.30):
        sc_it = dict(sc, solver={"time_step": 0.01, "method": "iterative", "tolerance": tol_mm * 1e-3})
        _, res, us_it = timed(sc_it, repeat=2, tolerance=tol_mm * 1e-3, max_iterations=200)
        it = res.iterations[1:]
        w = res.q @ phi
        err_peak = abs(np.abs(w).max() - np.abs(w_ref).max()) / np.abs(w_ref).max()
        err_hist = np.abs(w - w_ref).max() / np.abs(w_ref).max()
        lines.append(
            f"  iterative, criterion {tol_mm:.2f} mm: {us_it:8.2f} us/step ({us_it / us:5.2f} x coupled), "
            f"iterations per step min/mean/max {it.min()}/{it.mean():.2f}/{it.max()}, "
            f"error of peak midspan (span 2) displacement {100 * err_peak:.3f} %, largest history error "
            f"{100 * err_hist:.3f} % of peak"
        )
    return "\n".join(lines)


def main():
    print(
        f"# bridgevbi solver benchmark, {time.strftime('%Y-%m-%d')}, "
        f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
        f"Python {platform.python_version()}"
    )
    print(case_one_truck())
    print(case_fifteen_trucks())
    print(case_many_modes())
    print(case_tvdum())


if __name__ == "__main__":
    main()
