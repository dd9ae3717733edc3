"""The shared small checks (bridgevbi.validate): the key, what was expected (with its unit)
and what was found in every message; values returned exactly as the modules converted them
before (float(value), np.asarray(value, float))."""

import math

import numpy as np
import pytest

from bridgevbi.errors import ScenarioError
from bridgevbi.validate import check_keys, describe, integer, mapping, number, number_field, numbers


def _message(call, *args, **kw):
    with pytest.raises(ScenarioError) as err:
        call(*args, **kw)
    return err.value.key, str(err.value)


def test_number_returns_float_of_the_value():
    for v in (3, 2.5, np.float32(0.1), np.int64(7), -0.0):
        out = number(v, "k", "m")
        assert type(out) is float and out == float(v)
    assert number(0.0, "k", nonnegative=True) == 0.0


@pytest.mark.parametrize(
    "value,kw,words",
    [
        ("5e-3", {}, "the string '5e-3' (write numbers unquoted"),
        ("abc", {}, "got 'abc'"),
        (True, {}, "got True"),
        (None, {}, "got None"),
        (math.nan, {}, "expected a finite number [m], got nan"),
        (math.inf, {"positive": True}, "expected a positive number [m], got inf"),
        (0.0, {"positive": True}, "expected a positive number [m], got 0.0"),
        (-1.0, {"nonnegative": True}, "expected a non-negative number [m], got -1.0"),
    ],
)
def test_number_messages(value, kw, words):
    key, text = _message(number, value, "road.x", "m", **kw)
    assert key == "road.x" and words in text, text


def test_number_field_default_missing_and_unit():
    assert number_field({}, "damping", "p", "N s/m", default=0.0, nonnegative=True) == 0.0
    key, text = _message(number_field, {}, "mass", "p", "kg", positive=True)
    assert key == "p.mass" and "missing (expected a positive number [kg])" in text
    key, text = _message(number_field, {"mass": -2.0}, "mass", "p", "kg", positive=True)
    assert key == "p.mass" and "expected a positive number [kg], got -2.0" in text
    assert "[" not in _message(number, "x", "k")[1].split("got")[0]  # no unit, no brackets


def test_integer():
    assert integer(np.int64(3), "k", low=0) == 3 and type(integer(np.int64(3), "k")) is int
    assert integer(2.0, "k", whole_floats=True) == 2
    for bad in (2.0, True, -1, 5, "1"):
        key, text = _message(integer, bad, "k", "an integer in [0, 4]", low=0, high=4)
        assert key == "k" and text.startswith("k: expected an integer in [0, 4], got"), text
    assert "got 2.5" in _message(integer, 2.5, "k", whole_floats=True)[1]


def test_numbers_values_and_per_item_counts():
    arr = numbers([1, 2.5], "k", "loads [N]")
    np.testing.assert_array_equal(arr, np.asarray([1, 2.5], dtype=float))
    np.testing.assert_array_equal(numbers(5e9, "k", count=3, per="span"), [5e9, 5e9, 5e9])
    np.testing.assert_array_equal(numbers((0.0, 1.0), "k", count=2, nonnegative=True), [0.0, 1.0])


@pytest.mark.parametrize(
    "value,kw,words",
    [
        ("1.0", {}, "expected a list of loads [N], got '1.0'"),
        ({"a": 1}, {}, "expected a list of loads [N]"),
        ([[1.0, 2.0]], {}, "nested list"),
        (["a", 1.0], {}, "expected a flat list of loads [N]"),
        ([], {}, "got an empty list"),
        ([1.0, math.nan], {}, "expected finite loads [N], got [1.0, nan]"),
        ([1.0, 2.0], {"count": 3, "per": "axle"}, "expected one value or one per axle (3), got 2"),
        ([1.0, 0.0], {"positive": True}, "expected positive loads [N], got [1.0, 0.0]"),
        ([1.0, -1.0], {"nonnegative": True}, "expected non-negative loads [N], got [1.0, -1.0]"),
    ],
)
def test_numbers_messages(value, kw, words):
    key, text = _message(numbers, value, "v.axle_loads", "loads [N]", **kw)
    assert key == "v.axle_loads" and words in text, text


def test_mapping_and_describe():
    assert mapping({"a": 1}, "k", "a mapping") == {"a": 1}
    assert "expected a mapping, got [1]" in _message(mapping, [1], "k", "a mapping")[1]
    assert describe("x") == "'x'" and describe("1", numeric=True).startswith("the string '1'")


def test_check_keys_names_the_key_with_a_hint():
    check_keys({"class": "A", "seed": 1}, ("class", "seed"), "road.roughness")
    key, text = _message(check_keys, {"class": "A", "sead": 1}, ("class", "seed"), "road.roughness")
    assert key == "road.roughness.sead"
    assert text.endswith("unknown key (did you mean 'seed'?); allowed keys: ['class', 'seed']"), text
    key, text = _message(check_keys, {"zzz": 1}, {"mass", "damping"}, "", problem="unknown parameter")
    assert key == "zzz" and text.endswith("unknown parameter; allowed keys: ['damping', 'mass']"), text
