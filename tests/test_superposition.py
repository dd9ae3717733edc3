"""The compiled influence-line superposition (bridgevbi.solve.superposition) against the
numpy operations it replaces.

Reference: :func:`bridgevbi.bridge.modal.hermite_interpolate` and :func:`numpy.interp`
(``left = right = 0``) on the same tables, times the loads, summed contact by contact.
Tolerance: none, equal bit for bit: the compiled loop repeats the same floating-point
operations in the same order (no fused multiply-add, no reassociation), which is what
lets the study's lean path equal bridgevbi.simulate exactly.
"""

from __future__ import annotations

import numpy as np
import pytest

from bridgevbi.bridge.modal import hermite_interpolate
from bridgevbi.solve.superposition import HERMITE, LINEAR, add_influence


def _case(seed: int, n_x: int = 41, n_st: int = 3, m: int = 500):
    rng = np.random.default_rng(seed)
    x = np.cumsum(rng.uniform(0.2, 1.5, n_x))
    values = rng.normal(size=(n_x, n_st))
    slopes = rng.normal(size=(n_x, n_st))
    # inside, outside, on the points, at both ends
    positions = np.concatenate(
        [rng.uniform(x[0] - 3.0, x[-1] + 3.0, m), x, [x[0], x[-1], np.nextafter(x[-1], np.inf)]]
    )
    load = rng.normal(1e5, 3e4, positions.size)
    weight = rng.normal(8e4, 1e4, positions.size)
    start = rng.normal(size=(positions.size, n_st))  # sums already holding other contacts
    return x, values, slopes, positions, load, weight, start


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_hermite_sums_equal_numpy_bit_for_bit(seed):
    x, values, slopes, positions, load, weight, start = _case(seed)
    il = hermite_interpolate(x, values, slopes, positions)
    want_dyn = start + il * load[:, None]
    want_st = start + il * weight[:, None]
    dyn, st = start.copy(), start.copy()
    add_influence(HERMITE, x, values, slopes, positions, load, weight, dyn, st, True)
    np.testing.assert_array_equal(dyn, want_dyn)
    np.testing.assert_array_equal(st, want_st)


@pytest.mark.parametrize("seed", [4, 5])
def test_linear_sums_equal_numpy_interp_bit_for_bit(seed):
    x, values, _, positions, load, weight, start = _case(seed)
    table = np.ascontiguousarray(values.T)  # (n_st, n_x), as ModalBridge.influence_tables
    il = np.stack([np.interp(positions, x, row, left=0.0, right=0.0) for row in table], axis=1)
    dyn, st = start.copy(), start.copy()
    add_influence(LINEAR, x, table, np.zeros((0, 0)), positions, load, weight, dyn, st, True)
    np.testing.assert_array_equal(dyn, start + il * load[:, None])
    np.testing.assert_array_equal(st, start + il * weight[:, None])


def test_without_static_only_the_dynamic_sum_changes():
    x, values, slopes, positions, load, _, start = _case(6)
    dyn = start.copy()
    add_influence(HERMITE, x, values, slopes, positions, load, np.zeros(0), dyn, np.zeros((0, 0)), False)
    il = hermite_interpolate(x, values, slopes, positions)
    np.testing.assert_array_equal(dyn, start + il * load[:, None])


def test_a_unit_load_at_a_point_gives_the_table_value():
    """Independent of numpy: at a table point the line is the tabulated ordinate."""
    x, values, slopes, _, _, _, _ = _case(7)
    for j in (0, 10, x.size - 1):
        dyn = np.zeros((1, values.shape[1]))
        add_influence(
            HERMITE, x, values, slopes, x[j : j + 1], np.ones(1), np.zeros(0), dyn, np.zeros((0, 0)), False
        )
        np.testing.assert_allclose(dyn[0], values[j], rtol=1e-15, atol=0)
