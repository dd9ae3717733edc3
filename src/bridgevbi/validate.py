"""Small checks of input values shared by the modules that parse scenario sections.

Each raises :class:`~bridgevbi.errors.ScenarioError` with the dotted key of the value, what
was expected (with its unit) and what was found, so that a bad value never reaches numpy.
The checks only check: a number comes back as ``float(value)``, a list as
``np.atleast_1d(np.asarray(value, dtype=float))``, exactly what the modules computed
before they shared these functions.

* :func:`number`, :func:`number_field`: one finite real number (optionally positive or
  non-negative), the second looked up in a mapping with an optional default;
* :func:`integer`: one integer in a range;
* :func:`numbers`: a flat, non-empty list of finite numbers, optionally one per axle or
  span (a single value standing for all);
* :func:`mapping`, :func:`check_keys`: a mapping and its allowed keys (an unknown key is
  named by its own path, with the closest allowed key as a hint).
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from bridgevbi.errors import ScenarioError


def describe(value: object, numeric: bool = False) -> str:
    """``repr(value)``, or for a string where a number was expected (``numeric``) a hint
    at the YAML 1.1 exponent pitfall when the string reads as a number."""
    if numeric and isinstance(value, str):
        try:
            float(value)
        except ValueError:
            return repr(value)
        # PyYAML (YAML 1.1) reads exponents without a decimal point, e.g. 5e-3, as strings.
        return f"the string {value!r} (write numbers unquoted; in YAML use 5.0e-3, not 5e-3)"
    return repr(value)


def _shown(value: object, limit: int = 60) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _kind(positive: bool, nonnegative: bool) -> str:
    return "positive" if positive else "non-negative" if nonnegative else "finite"


def _unit(unit: str | None) -> str:
    return f" [{unit}]" if unit else ""


def number(
    value: object, key: str, unit: str | None = None, *, positive: bool = False, nonnegative: bool = False
) -> float:
    """``float(value)`` for a finite real number, else a :class:`ScenarioError` at ``key``.

    Parameters
    ----------
    value : object
        A Python or numpy real number (not a bool, not a string).
    key : str
        Dotted key of the value, for the message.
    unit : str, optional
        Unit shown in the message, e.g. ``"m"`` or ``"N/m"``.
    positive, nonnegative : bool
        Also require ``value > 0`` or ``value >= 0``.
    """
    expected = f"expected a {_kind(positive, nonnegative)} number{_unit(unit)}"
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ScenarioError(key, f"{expected}, got {describe(value, numeric=True)}")
    v = float(value)
    if not math.isfinite(v):
        raise ScenarioError(key, f"{expected}, got {value!r}")
    if (positive and v <= 0.0) or (nonnegative and v < 0.0):
        raise ScenarioError(key, f"{expected}, got {value!r}")
    return v


def number_field(
    params: Mapping[str, Any],
    name: str,
    key: str,
    unit: str | None = None,
    *,
    default: float | None = None,
    positive: bool = False,
    nonnegative: bool = False,
) -> float:
    """:func:`number` of ``params[name]`` (key ``f"{key}.{name}"``); ``float(default)``
    when the name is absent and a default is given, else a "missing" error."""
    if name not in params:
        if default is not None:
            return float(default)
        raise ScenarioError(
            f"{key}.{name}", f"missing (expected a {_kind(positive, nonnegative)} number{_unit(unit)})"
        )
    return number(params[name], f"{key}.{name}", unit, positive=positive, nonnegative=nonnegative)


def integer(
    value: object,
    key: str,
    expected: str = "an integer",
    *,
    low: int | None = None,
    high: int | None = None,
    whole_floats: bool = False,
) -> int:
    """``int(value)`` for an integer in [``low``, ``high``], else an error saying
    ``expected {expected}``; ``whole_floats`` also takes 3.0 for 3 (YAML, JSON)."""
    v = value
    if whole_floats and isinstance(v, (float, np.floating)) and float(v).is_integer():
        v = int(v)
    if (
        isinstance(v, (bool, np.bool_))
        or not isinstance(v, (int, np.integer))
        or (low is not None and v < low)
        or (high is not None and v > high)
    ):
        raise ScenarioError(key, f"expected {expected}, got {describe(value, numeric=True)}")
    return int(v)


def numbers(
    value: object,
    key: str,
    what: str = "numbers",
    *,
    count: int | None = None,
    per: str = "entry",
    positive: bool = False,
    nonnegative: bool = False,
) -> NDArray[np.float64]:
    """``value`` as a flat, non-empty float array of finite numbers.

    A nested, empty or non-numeric list stops here with its key, not in numpy or in a
    compiled kernel.

    Parameters
    ----------
    value : object
        A number or a flat list of numbers.
    key : str
        Dotted key of the value, for the message.
    what : str
        What the numbers are, with their unit, e.g. ``"axle loads [N]"``.
    count : int, optional
        Required length; a single value is repeated to it (one value for every ``per``).
    per : str
        What each of the ``count`` values belongs to (``"axle"``, ``"span"``).
    positive, nonnegative : bool
        Also require every value > 0 or >= 0.
    """
    if isinstance(value, (str, bytes, Mapping)) or value is None:
        raise ScenarioError(key, f"expected a list of {what}, got {_shown(value)}")
    try:
        arr = np.atleast_1d(np.asarray(value, dtype=float))
    except (TypeError, ValueError):
        raise ScenarioError(key, f"expected a flat list of {what}, got {_shown(value)}") from None
    if arr.ndim != 1:
        raise ScenarioError(key, f"expected a flat list of {what}, got a nested list {_shown(value)}")
    if arr.size == 0:
        raise ScenarioError(key, f"expected at least one of {what}, got an empty list")
    if not np.all(np.isfinite(arr)):
        raise ScenarioError(key, f"expected finite {what}, got {arr.tolist()}")
    if count is not None:
        if arr.size == 1 and count > 1:
            arr = np.repeat(arr, count)
        if arr.size != count:
            raise ScenarioError(key, f"expected one value or one per {per} ({count}), got {arr.size}")
    if (positive and np.any(arr <= 0)) or (nonnegative and np.any(arr < 0)):
        raise ScenarioError(key, f"expected {_kind(positive, nonnegative)} {what}, got {arr.tolist()}")
    return arr


def mapping(value: object, key: str, what: str) -> Mapping[str, Any]:
    """``value`` if it is a mapping, else an error saying ``expected {what}``."""
    if not isinstance(value, Mapping):
        raise ScenarioError(key, f"expected {what}, got {describe(value)}")
    return value


def check_keys(
    given: Iterable[object], allowed: Iterable[object], key: str, *, problem: str = "unknown key"
) -> None:
    """Refuse the first name of ``given`` (a mapping's keys) that is not in ``allowed``.

    The error is at ``f"{key}.{name}"`` (``name`` alone for an empty ``key``) and reads
    ``"{problem} (did you mean 'closest'?); allowed keys: [...]"``, as the schema check's
    (:func:`bridgevbi.config.schema.validate_against_schema`).  A set of allowed names is
    listed sorted, a sequence in its own order.
    """
    names = sorted(allowed) if isinstance(allowed, (set, frozenset)) else list(allowed)
    for name in given:
        if name not in names:
            close = difflib.get_close_matches(str(name), [str(n) for n in names], n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise ScenarioError(
                f"{key}.{name}" if key else str(name), f"{problem}{hint}; allowed keys: {names}"
            )
