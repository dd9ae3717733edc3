"""The coupled kernel's ways of solving a step's condensed modal equations (eq. 2 of
:mod:`bridgevbi.solve.solvers`) agree with the direct solve, and each is taken where it
should be.

Reference: the direct solve (assembled matrix, Gaussian elimination with partial
pivoting), the kernel's method before Woodbury and the iteration were added.

Tolerances, of the largest value of each history: each way solves the same linear system to
round-off (about 1e-15 relative per step; the iteration stops when a sweep changes no
coordinate by more than 1e-14 of the largest one), and Newmark's recursion (average
acceleration, unconditionally stable) carries a step's round-off forward without
amplifying it.  Measured over the 10²-10³ steps of these events: q, z, z̈ and the contact
forces within 1e-12, so 1e-10 for them.  The modal rates come from differences of q,
q̈ = a0 (q_n+1 − q_n) − …, with a0 = 4/Δt² and Δt = 2 ms: that multiplies the round-off of q
(relative to a q̈ dominated by the higher modes) to 2e-11 for q̇ and 5e-11 for q̈, so 1e-9
for them.  A real error (a wrong term of eq. 2) shifts every history by percent.
"""

from __future__ import annotations

import numpy as np
import pytest
from inputs import QUARTER_CAR

from bridgevbi.simulation import prepare
from bridgevbi.solve.kernels import MODAL_SOLVES, _locate, _locate_from
from bridgevbi.solve.solvers import modal_solve_counts, solve_coupled

TOLERANCE = 1e-10
#: the modal velocity and acceleration: differences of q (docstring)
RATE_TOLERANCE = 1e-9

# the soft deck is meant to be outside the usual range (its InputWarning says so)
pytestmark = pytest.mark.filterwarnings("ignore::bridgevbi.errors.InputWarning")

THREE_SPAN = {"spans": [40.0, 40.0, 40.0], "flexural_rigidity": 1.5e11, "mass_per_length": 2.4e4}


def _platoon(n: int) -> list[dict]:
    return [
        {"model": "M3", "speed": 20.0, "lane": k % 2, "position": 12.0 + 15.0 * (k // 2)} for k in range(n)
    ]


#: (scenario, the way ``auto`` must take on most loaded steps)
CASES = {
    # one truck on a deck of 120 modes: Woodbury (6 contacts against 120 modes)
    "one truck, 120 modes": (
        {
            "bridge": dict(THREE_SPAN, modes=120, damping_ratio=0.02),
            "vehicles": [{"model": "M5", "speed": 25.0, "position": -10.0}],
            "road": {"approach_length": 10.0, "roughness": {"class": "B", "seed": 3}},
            "solver": {"time_step": 0.004},
        },
        "woodbury",
    ),
    # 14 four-axle trucks (56 contacts) on 30 modes: the matrix-free iteration
    "platoon, 30 modes": (
        {
            "bridge": dict(THREE_SPAN, modes=30, damping_ratio=0.02),
            "vehicles": _platoon(14),
            "road": {"approach_length": 10.0, "roughness": {"class": "A", "seed": 4}},
            "solver": {"time_step": 0.002, "duration": 0.6},
        },
        "iteration",
    ),
    # four 10 t quarter cars on a soft 6 m deck of 1.8 t with 2 modes (first 3.5 Hz): the
    # cars' stiffness rivals K̂_B, the iteration stops contracting and hands most loaded
    # steps to the direct solve
    "soft deck, heavy cars": (
        {
            "bridge": {
                "spans": [6.0],
                "flexural_rigidity": 1e6,
                "mass_per_length": 300.0,
                "modes": 2,
                "damping_ratio": 0.01,
            },
            "vehicles": [
                {"model": "quarter_car", "parameters": QUARTER_CAR, "speed": 2.0, "position": -1.0 - 1.5 * k}
                for k in range(4)
            ],
            "road": {"approach_length": 7.0},
            "solver": {"time_step": 0.02},
        },
        "fallback",
    ),
}


def _solve(scenario: dict, way: str):
    event = prepare(scenario)
    return solve_coupled(
        event.problem, event.models, newmark=event.newmark, store_vehicle=True, modal_solve=way
    )


@pytest.fixture(scope="module", params=sorted(CASES))
def case(request):
    scenario, expected = CASES[request.param]
    return request.param, expected, {way: _solve(scenario, way) for way in MODAL_SOLVES}


def _close(a: np.ndarray, b: np.ndarray) -> float:
    """Largest difference over the largest value (NaN where both are NaN: inactive)."""
    assert np.array_equal(np.isnan(a), np.isnan(b))
    return float(np.nanmax(np.abs(a - b)) / np.nanmax(np.abs(b)))


def test_every_way_agrees_with_the_direct_solve(case):
    name, _, results = case
    ref = results["direct"]
    for way, res in results.items():
        for field in ("q", "q_velocity", "q_acceleration", "z", "z_acceleration", "contact_force"):
            err = _close(getattr(res, field), getattr(ref, field))
            tol = RATE_TOLERANCE if field in ("q_velocity", "q_acceleration") else TOLERANCE
            assert err <= tol, f"{name}, {way}: {field} differs by {err:.2e} of its largest value"


def test_auto_takes_the_expected_way(case):
    name, expected, results = case
    counts = results["auto"].modal_solves
    loaded = sum(counts[k] for k in ("direct", "woodbury", "iteration", "fallback"))
    assert loaded > 0
    assert counts[expected] > loaded / 2, f"{name}: {counts}"
    assert results["direct"].modal_solves["direct"] == loaded
    # forced ways do what they are told (the iteration may still fall back)
    assert results["woodbury"].modal_solves["woodbury"] == loaded
    forced = results["iteration"].modal_solves
    assert forced["iteration"] + forced["fallback"] == loaded
    if expected == "iteration":
        # the default study's regime: few sweeps per step (4 measured here, 4-6 in bench_solver)
        assert forced["sweeps"] / forced["iteration"] <= 8


def test_iterations_output_stays_one_for_the_coupled_method(case):
    _, _, results = case
    assert np.all(results["auto"].iterations == 1)


def test_modal_solve_counts_decodes_the_diagnostic():
    diag = np.array([1, 0, 1, 2, 2, 7, -5, 3], dtype=np.int64)  # step 0 (statics) not counted
    assert modal_solve_counts(diag) == {
        "none": 1,
        "direct": 1,
        "woodbury": 2,
        "iteration": 2,
        "fallback": 1,
        "sweeps": 4 + 0 + 2,
    }


def test_unknown_way_is_refused_by_name():
    event = prepare(CASES["soft deck, heavy cars"][0])
    with pytest.raises(ValueError, match="modal_solve must be one of"):
        solve_coupled(event.problem, event.models, modal_solve="lu")


def test_grid_search_from_a_hint_finds_the_binary_search_cell():
    """_locate_from with any hint (right, neighbouring, far, off the grid) returns the cell
    of the plain binary search, nodes and ends included."""
    rng = np.random.default_rng(7)
    grid = np.cumsum(rng.uniform(0.2, 1.0, 60))
    xs = np.concatenate([rng.uniform(grid[0] - 1.0, grid[-1] + 1.0, 400), grid, [grid[0], grid[-1]]])
    for x in xs:
        want = _locate(grid, x)
        for hint in (-1, 0, want, want - 1, want + 1, want + 5, grid.size - 2, grid.size + 3):
            assert _locate_from(grid, x, hint) == want, (x, hint)
