"""Accuracy figures of the engine against the independent references of the test suite.

Run:  python benchmarks/verification_report.py     (about 1 minute)

Prints the measured errors that the tests bound; the tests hold the tolerances, this script
the numbers for closing notes and papers.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

# references.py lives with the tests, where pytest's configuration finds it; this script
# runs outside pytest, so it puts tests/ on the path itself.
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from references import (
    continuous_beam_frequencies,
    fryba_moving_force_displacement,
    influence_line_pycba,
    sprung_mass_on_beam,
)

import bridgevbi
from bridgevbi.bridge.beam import beam_modal_model

L, EI, M = 25.0, 2.87e9 * 2.9, 2303.0


def scenario(vehicles, modes, dt, spans=(L,), **solver):
    return {
        "bridge": {"spans": list(spans), "flexural_rigidity": EI, "mass_per_length": M, "modes": modes},
        "vehicles": vehicles,
        "road": {"approach_length": 0.0},
        "solver": {"time_step": dt, **solver},
        "output": {"stations": [sum(spans) / 2]},
    }


def fryba():
    f1 = np.pi / (2 * L**2) * np.sqrt(EI / M)
    print("Moving force vs Frýba series (200 terms), max midspan displacement:")
    for alpha in (0.05, 0.1, 0.25, 0.5, 0.75, 1.0):
        v = alpha * 2 * f1 * L
        dt = min(L / v / 4000, 1 / f1 / 200)
        ds = bridgevbi.simulate(
            scenario(
                [{"model": "moving_force", "parameters": {"load": 1e5}, "speed": v, "position": 0.0}],
                20,
                dt,
                free_vibration=1 / f1,
            )
        )
        ref = fryba_moving_force_displacement(L / 2, ds.time.values, L, EI, M, v, 1e5)
        ours = ds.displacement.values[:, 0]
        print(
            f"  alpha {alpha:4.2f}: DAF {ref.min() / (-1e5 * L**3 / 48 / EI):.4f}, peak error "
            f"{100 * abs(ours.min() / ref.min() - 1):.4f} %, history error "
            f"{100 * np.abs(ours - ref).max() / np.abs(ref).max():.4f} % of peak"
        )


def yang_yau():
    ref = sprung_mass_on_beam(L, EI, M, 5750.0, 1595e3, 0.0, 100 / 3.6, n_modes=20)
    for dt in (1e-3, 2e-4):
        ds = bridgevbi.simulate(
            scenario(
                [
                    {
                        "model": "sprung_mass",
                        "parameters": {"mass": 5750.0, "stiffness": 1595e3},
                        "speed": 100 / 3.6,
                        "position": 0.0,
                    }
                ],
                20,
                dt,
            )
        )
        t = ds.time.values
        keep = t <= ref["time"][-1]
        ours = ds.displacement.values[keep, 0]
        r = np.interp(t[keep], ref["time"], ref["midspan_displacement"])
        print(
            f"Yang-Yau sprung mass, dt {dt * 1e3:.1f} ms: peak {1e3 * ours.min():.4f} mm vs "
            f"{1e3 * ref['midspan_displacement'].min():.4f} mm (error "
            f"{100 * abs(ours.min() / ref['midspan_displacement'].min() - 1):.4f} %), history error "
            f"{100 * np.abs(ours - r).max() / np.abs(r).max():.4f} % of peak"
        )


def frequencies():
    worst = 0.0
    for spans in ([30.0], [40.0, 40.0], [40.0, 40.0, 40.0], [36.0, 58.42, 69.95, 58.42, 36.0]):
        fe = beam_modal_model(spans, 2.5e10, 1.2e4, n_modes=8).frequency
        ex = continuous_beam_frequencies(spans, 2.5e10, 1.2e4, 8)
        worst = max(worst, np.max(np.abs(fe / ex - 1)))
    two = beam_modal_model([40.0, 40.0], 1e10, 1e4, n_modes=2).frequency
    print(
        f"Continuous-beam frequencies (8 modes, 1-5 spans) vs exact: max relative error {worst:.2e}; "
        f"two equal spans f2/f1 = {two[1] / two[0]:.5f}"
    )


def statics():
    spans, loads, spacing = [30.0, 40.0, 30.0], [60e3, 120e3, 120e3], [4.0, 1.3]
    sc = {
        "bridge": {"spans": spans, "flexural_rigidity": 3e10, "mass_per_length": 1.5e4, "modes": 12},
        "vehicles": [
            {
                "model": "moving_force",
                "parameters": {"axle_loads": loads, "axle_spacings": spacing},
                "speed": 10.0,
                "position": 0.0,
            }
        ],
        "road": {"approach_length": 0.0},
        "solver": {"time_step": 0.02},
        "output": {"stations": [15.0, 30.0, 50.0]},
    }
    ds = bridgevbi.simulate(sc)
    t = ds.time.values
    offsets = np.concatenate([[0.0], -np.cumsum(spacing)])
    for resp, var in (("displacement", "static_displacement"), ("bending_moment", "static_bending_moment")):
        err = 0.0
        for k, st in enumerate([15.0, 30.0, 50.0]):
            ref = sum(
                np.where(
                    (10 * t + o >= 0) & (10 * t + o <= 100),
                    P * influence_line_pycba(spans, 3e10, st, np.clip(10 * t + o, 0, 100), resp),
                    0.0,
                )
                for P, o in zip(loads, offsets)
            )
            err = max(err, np.abs(ds[var].values[:, k] - ref).max())
        peak = float(np.abs(ds[var]).max())
        print(f"Static {resp} vs pycba (3 spans, 3 axles): max error {err / peak:.2e} of peak")


def main():
    frequencies()
    fryba()
    yang_yau()
    statics()


if __name__ == "__main__":
    main()
