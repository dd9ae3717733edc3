"""Spatial engine speed (issue 11, §5): the TVDUM busy flow with spatial vehicles on spatial
decks, per time step, against the planar TVDUM case.

Run:  python benchmarks/bench_spatial.py        (a few minutes on 2 cores)

The busy flow of ``bench_solver.py`` (100 vehicles M1-M7, two lanes, 3 x 40 m, 50 modes,
dt = 0.01 s), and the same vehicles as the database's spatial models M1_3d ... M7_3d
(TVDUM's 3D DOF sets, 4 n_z + 4 and 4 n_z + 7; their spatial values from Zhou & Chen's heavy
truck, ``data/vehicles/SOURCES.md`` §7a), on the beam, on a spine (GJ, I_p) and on a
five-girder grillage of the same spans, each with 50 modes: these decks do not move
laterally, so the vehicles' lateral DOFs, uncoupled (springs at the roll axes), are left
out of the solve; and on a spine with lateral modes, where they are solved, and the same
with the lateral springs 0.5 m above the roll axes. Prints measured figures only; the
kernel's wall time over its steps, best of two runs after a warm-up, on one core.
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")

import platform
import time

from bench_solver import THREE_SPAN, busy_flow, timed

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


def spatial(vehicles, spring_height=None):
    """The vehicles as the database's M1_3d ... M7_3d (with ``spring_height`` [m]: their
    upper lateral springs that high above the roll axes)."""
    extra = {} if spring_height is None else {"parameters": {"lateral_spring_height": spring_height}}
    return [dict(v, model=v["model"] + "_3d", **extra) for v in vehicles]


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
        ("spine with lateral modes, lateral DOFs", LATERAL_SPINE, solid),
        ("the same, lateral springs 0.5 m high", LATERAL_SPINE, spatial(planar, spring_height=0.5)),
    ]
    for label, bridge, vehicles in rows:
        event, us = case(bridge, vehicles)
        print(
            f"{label:45s}: {us:7.2f} us/step ({us / base:4.2f} x planar), "
            f"{event.problem.contact_offset.size} contacts, {event.bridge.n_lanes} wheel lines"
        )


if __name__ == "__main__":
    main()
