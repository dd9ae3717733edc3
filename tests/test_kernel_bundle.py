"""The kernels' one argument bundle: read-only contiguous arrays and plain scalars (one numba
type for every caller), and every field named in the legend of the kernels module."""

import re

import numpy as np

from bridgevbi.simulation import prepare
from bridgevbi.solve import kernels
from bridgevbi.solve.kernels import KernelInputs
from bridgevbi.solve.solvers import kernel_inputs
from bridgevbi.warmup import _TINY_EVENT


def test_bundle_arrays_are_read_only_and_contiguous_and_scalars_plain():
    event = prepare(_TINY_EVENT, rng=np.random.default_rng(0))
    inputs = kernel_inputs(event.problem, event.newmark, event.models, store_vehicle=False)
    assert isinstance(inputs, KernelInputs)
    scalars = {
        "n_steps": int,
        "store_vehicle": bool,
        "rx0": float,
        "rdx": float,
        "dt": float,
        "n_forces": int,
    }
    for name, value in inputs._asdict().items():
        if name in scalars:
            assert type(value) is scalars[name], name
        else:
            assert isinstance(value, np.ndarray), name
            assert value.flags.c_contiguous and not value.flags.writeable, name
    assert inputs.n_steps == event.problem.n_steps and inputs.store_vehicle is False


def test_legend_names_every_field():
    legend = "\n".join(line for line in open(kernels.__file__, encoding="utf-8") if line.startswith("#"))
    words = set(re.findall(r"[A-Za-z_][A-Za-z_0-9]*", legend))
    missing = [f for f in KernelInputs._fields if f not in words]
    assert not missing, missing
