"""Spatial engine speed (issue 11, §5): the TVDUM busy flow with spatial vehicles on spatial
decks, per time step, against the planar TVDUM case.

Run:  python benchmarks/bench_spatial.py        (a few minutes on 2 cores)

The busy flow of ``bench_solver.py`` (100 vehicles M1-M7, two lanes, 3 x 40 m, 50 modes,
dt = 0.01 s), and the same vehicles as spatial models: each database entry's parameters
plus a 1.8 m track and a roll radius of gyration of 0.6 m for every body (benchmark
assumptions: the TVDUM paper gives no spatial parameters; they change the cost not at all),
on the beam, on a spine (GJ, I_p) and on a five-girder grillage of the same spans, each
with 50 modes; and with lateral DOFs (TVDUM's 4 n_z + 4 and 4 n_z + 7: the lateral springs
in Zhou & Chen's ratios to the vertical ones, upper 0.75 × the suspension, lower 1/3 of the
tyre, the dampers equal to the vertical ones; springs 0.5 m above the roll axes) on a spine
with lateral modes.  Prints measured figures only; the kernel's wall time over its steps, best
of two runs after a warm-up, on one core.
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")

import platform
import time

from bench_solver import THREE_SPAN, busy_flow, timed

from bridgevbi.vehicles.database import load_vehicle_database

LANES = [{"offset": -1.8}, {"offset": 1.8}]
SPINE = dict(THREE_SPAN, torsional_rigidity=2.0e11, polar_mass_moment=4.0e5)
LATERAL_SPINE = dict(SPINE, lateral_flexural_rigidity=1.5e12)
GRILLAGE = {
    "spans": THREE_SPAN["spans"],
    "damping_ratio": 0.02,
    "grillage": {
        "girder_offsets": {"count": 5, "spacing": 2.5},
        "girder": {"flexural_rigidity": 3.0e10, "torsional_rigidity": 2.0e9, "mass_per_length": 4.8e3},
        "transverse": {"thickness": 0.22, "elastic_modulus": 3.4e10},
        "diaphragms": {"x": "supports", "flexural_rigidity": 5.0e9, "torsional_rigidity": 1.0e9},
    },
}


def spatial(vehicles):
    """The vehicles as rigid_truck_3d / tractor_semitrailer_3d with the benchmark's track
    and roll radii."""
    db = load_vehicle_database()
    out = []
    for v in vehicles:
        entry = db[v["model"]]
        params = dict(entry["parameters"], track_width=1.8)
        if entry["model"] == "rigid_truck":
            params["roll_radius_of_gyration"] = 0.6
        else:
            params.update(tractor_roll_radius_of_gyration=0.6, trailer_roll_radius_of_gyration=0.6)
        out.append(dict(v, model=entry["model"] + "_3d", parameters=params))
    return out


def with_lateral(vehicles):
    """The spatial vehicles with lateral DOFs (module docstring)."""
    out = []
    for v in vehicles:
        p = dict(v["parameters"])
        p.update(
            lateral_suspension_stiffness=[0.75 * k for k in p["suspension_stiffness"]],
            lateral_suspension_damping=p.get("suspension_damping", 0.0),
            lateral_tyre_stiffness=[k / 3 for k in p["tyre_stiffness"]],
            lateral_tyre_damping=p.get("tyre_damping", 0.0),
            lateral_spring_height=0.5,
        )
        out.append(dict(v, parameters=p))
    return out


def case(bridge, vehicles, contact="unilateral"):
    sc = {
        "bridge": dict(bridge, modes=50, lanes=LANES),
        "vehicles": vehicles,
        "road": {"approach_length": 50.0, "roughness": {"class": "A", "seed": 1}, "track_spacing": 1.8},
        "solver": {"time_step": 0.01, "contact": contact},
        "output": {"stations": [20.0, 60.0, 100.0], "recovery": "modal_sum"},
    }
    event, _result, us = timed(sc, repeat=2)
    return event, us


def main():
    print(
        f"# bridgevbi spatial-engine benchmark, {time.strftime('%Y-%m-%d')}, "
        f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
        f"Python {platform.python_version()}"
    )
    planar = busy_flow()
    solid = spatial(planar)
    event, base = case(THREE_SPAN, planar, contact="attached")
    print(
        f"planar TVDUM case (beam, planar vehicles, attached tyres): {base:7.2f} us/step, "
        f"{event.problem.n_steps} steps, {event.problem.contact_offset.size} contacts"
    )
    rows = [
        ("beam, planar vehicles, unilateral contact", THREE_SPAN, planar),
        ("beam, spatial vehicles (2 wheels an axle)", THREE_SPAN, solid),
        ("spine (torsion), spatial vehicles", SPINE, solid),
        ("grillage (5 girders), spatial vehicles", GRILLAGE, solid),
        ("spine with lateral modes, lateral DOFs", LATERAL_SPINE, with_lateral(solid)),
    ]
    for label, bridge, vehicles in rows:
        event, us = case(bridge, vehicles)
        print(
            f"{label:45s}: {us:7.2f} us/step ({us / base:4.2f} x planar), "
            f"{event.problem.contact_offset.size} contacts, {event.bridge.n_lanes} wheel lines"
        )


if __name__ == "__main__":
    main()
