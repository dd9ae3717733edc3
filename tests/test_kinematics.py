"""Exit time of the vehicles: the closed form for uniform motion against a grid search with
bisection (the general method, also used for trajectories)."""

import numpy as np
import pytest

from bridgevbi.vehicles.kinematics import VehicleKinematics, _searched_exit, exit_time

DECK = (0.0, 40.0)


def cases():
    rng = np.random.default_rng(7)
    for _ in range(40):
        d = int(rng.choice([1, -1]))
        x0 = float(rng.uniform(-80, 10)) if d > 0 else float(rng.uniform(30, 120))
        yield (
            VehicleKinematics(
                x0, float(rng.uniform(1, 30)), d, float(rng.choice([0.0, 0.8, -0.5]) * rng.uniform())
            ),
            float(rng.uniform(0, 15)),
        )


@pytest.mark.parametrize("kin, length", list(cases()))
def test_closed_form_matches_the_search(kin, length):
    """The bisection stops at 1e-9 s: the two agree to 2e-9 s (None alike when a braking
    vehicle stops before its rear axle leaves the deck)."""
    got = exit_time([kin], [length], *DECK)
    ref = _searched_exit([kin], [length], *DECK, horizon=7200.0, step=0.05)
    if ref is None:
        assert got is None
    else:
        assert got == pytest.approx(ref, abs=2e-9)


def test_several_vehicles_and_edge_cases():
    a = VehicleKinematics(-10.0, 20.0, 1)  # rear leaves at (40 + 5 + 10)/20 = 2.75 s
    b = VehicleKinematics(60.0, 10.0, -1)  # rear leaves at (60 + 3 - 0)/10 = 6.3 s
    assert exit_time([a, b], [5.0, 3.0], *DECK) == pytest.approx(6.3, abs=1e-12)
    gone = VehicleKinematics(100.0, 10.0, 1)  # already past the deck
    assert exit_time([gone], [5.0], *DECK) == 0.0
    parked = VehicleKinematics(-10.0, 0.0, 1)
    assert exit_time([parked], [5.0], *DECK) is None
    slow = VehicleKinematics(-10.0, 0.001, 1)  # would take 55 000 s: beyond the horizon
    assert exit_time([slow], [5.0], *DECK) is None


@pytest.mark.parametrize("a", [1e-13, -1e-13, 1e-9, -1e-9, 1e-6])
def test_tiny_accelerations_approach_the_constant_speed_time(a):
    """t = 2D / (v + sqrt(v² + 2aD)) has no cancellation: for |a| → 0 it tends to D/v,
    with the first-order correction -a D² / (2 v³) (v = 20 m/s, D = 100 m)."""
    kin = VehicleKinematics(-55.0, 20.0, 1, a)  # rear axle 100 m from the exit end
    t = exit_time([kin], [5.0], *DECK)
    assert t == pytest.approx(5.0 - a * 100.0**2 / (2 * 20.0**3), abs=1e-12)
