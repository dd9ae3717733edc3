"""Small checks of input values shared by the modules that parse scenario sections.

Each raises :class:`~bridgevbi.errors.ScenarioError` with the dotted key of the value, what
was expected (with its unit) and what was found, so that a bad value never reaches numpy.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from bridgevbi.errors import ScenarioError


def describe(value, numeric: bool = False) -> str:
    if numeric and isinstance(value, str):
        try:
            float(value)
        except ValueError:
            return repr(value)
        # PyYAML (YAML 1.1) reads exponents without a decimal point, e.g. 5e-3, as strings.
        return f"the string {value!r} (write numbers unquoted; in YAML use 5.0e-3, not 5e-3)"
    return repr(value)


def number(value, key: str, unit: str, *, positive: bool = False,
            nonnegative: bool = False) -> float:
    """Validate a finite real number and return it as float."""
    kind = "positive" if positive else "non-negative" if nonnegative else "finite"
    expected = f"expected a {kind} number [{unit}]"
    if isinstance(value, (bool, np.bool_)) or not isinstance(
        value, (int, float, np.integer, np.floating)
    ):
        raise ScenarioError(key, f"{expected}, got {describe(value, numeric=True)}")
    v = float(value)
    if not math.isfinite(v):
        raise ScenarioError(key, f"{expected}, got {value!r}")
    if (positive and v <= 0.0) or (nonnegative and v < 0.0):
        raise ScenarioError(key, f"{expected}, got {value!r}")
    return v


def mapping(value, key: str, what: str) -> Mapping:
    if not isinstance(value, Mapping):
        raise ScenarioError(key, f"expected {what}, got {describe(value)}")
    return value


def check_keys(mapping: Mapping, allowed: Sequence[str], key: str) -> None:
    for name in mapping:
        if name not in allowed:
            raise ScenarioError(
                f"{key}.{name}", f"unknown key; expected one of: {', '.join(allowed)}"
            )
