"""The JSON schemas of the input files, and validation against them with one-line messages.

The schemas (``schemas/*.schema.json``: scenario, traffic sampler, automaton) document
every key with its units and default.  :func:`validate_against_schema` reports the first
problem as a :class:`~bridgevbi.errors.ScenarioError` naming the dotted key, the expected
form and the value found (for a ``oneOf``, the deepest branch's error; for a misspelt key,
the nearest allowed name); numbers must be finite (:data:`FiniteValidator`).
"""

from __future__ import annotations

import copy
import difflib
import json
import math
from collections.abc import Iterable, Mapping
from functools import lru_cache
from importlib import resources
from typing import Any, cast

import jsonschema
from jsonschema.exceptions import ValidationError

from bridgevbi.errors import ScenarioError


@lru_cache(maxsize=4)
def load_schema(name: str = "scenario") -> dict[str, Any]:
    """A JSON Schema shipped with the package."""
    text = resources.files("bridgevbi.config").joinpath("schemas").joinpath(f"{name}.schema.json").read_text()
    schema: dict[str, Any] = json.loads(text)
    return schema


def format_path(path: Iterable[object]) -> str:
    """``['vehicles', 0, 'speed']`` → ``vehicles[0].speed``."""
    out = ""
    for part in path:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out


def _finite_number(checker: object, instance: object) -> bool:
    # JSON has no NaN or infinity, and `minimum`/`maximum` comparisons with NaN are
    # false, so a NaN would pass every range check: a number must be finite
    return isinstance(instance, (int, float)) and not isinstance(instance, bool) and math.isfinite(instance)


def _finite_integer(checker: object, instance: object) -> bool:
    # a finite number is an int or a float (the check before the `and`)
    return _finite_number(checker, instance) and float(cast(float, instance)).is_integer()


#: Draft 2020-12 in which "number" and "integer" are finite.
FiniteValidator = jsonschema.validators.extend(
    jsonschema.Draft202012Validator,
    type_checker=jsonschema.Draft202012Validator.TYPE_CHECKER.redefine_many(
        {"number": _finite_number, "integer": _finite_integer}
    ),
)


def _deepest(error: ValidationError) -> ValidationError:
    """The sub-error that says what is wrong, for errors of ``oneOf``/``anyOf`` (whose own
    message, "is not valid under any of the given schemas", names neither key nor value)."""
    while error.context:
        # the alternative that got furthest, i.e. whose error is deepest in the instance;
        # among equals the one that is not a type mismatch (the user meant that branch)
        error = max(error.context, key=lambda e: (len(e.absolute_path), e.validator != "type"))
    return error


def _describe_value(value: object) -> str:
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def validate_against_schema(data: object, schema: Mapping[str, Any], root: str = "") -> None:
    """Raise ScenarioError for the first (most specific) schema violation.

    The error names the full key path (``root`` first) and says what is expected: the
    value at fault, the allowed keys (and the closest one for a misspelt key), and the
    key's description from the schema. Numbers must be finite (:data:`FiniteValidator`).
    """
    validator = FiniteValidator(schema)
    errors = [_deepest(e) for e in validator.iter_errors(data)]
    if not errors:
        return
    err = max(errors, key=lambda e: len(e.absolute_path))
    path = ([root] if root else []) + list(err.absolute_path)
    detail = err.message
    if err.validator == "additionalProperties":
        allowed = sorted(err.schema.get("properties", {}))
        unknown = sorted(set(err.instance) - set(allowed)) if isinstance(err.instance, dict) else []
        if unknown:
            path = path + [unknown[0]]
            close = difflib.get_close_matches(str(unknown[0]), allowed, n=1)
            detail = f"unknown key{' (did you mean ' + repr(close[0]) + '?)' if close else ''}"
        detail += f"; allowed keys: {allowed}"
    elif err.validator == "enum":
        detail = f"{_describe_value(err.instance)} is not one of {err.validator_value}"
    elif err.validator == "type" and isinstance(err.instance, float) and not math.isfinite(err.instance):
        detail = f"{err.instance} is not a finite number"
    desc = err.schema.get("description")
    if desc and err.validator not in ("additionalProperties", "required"):
        detail += f" (expected: {desc})"
    raise ScenarioError(format_path(path) or "scenario", detail)


def schema_default(name: str, dotted: str) -> Any:
    """The ``default`` of key ``dotted`` (``"solver.tolerance"``, ``"vehicles.lane"``) in the
    schema ``name``, looked up through ``properties`` and, for list entries, ``items``.

    The schemas are the one place defaults are written; code that fills a missing key reads
    them here.  A key without a default raises :class:`KeyError` (a programming error, not
    an input error).  The value is a JSON value (typed ``Any``: its type is the schema's).
    """
    node = load_schema(name)
    for part in dotted.split("."):
        while "properties" not in node and isinstance(node.get("items"), dict):
            node = node["items"]
        try:
            node = node["properties"][part]
        except KeyError:
            raise KeyError(f"{name} schema: no key {dotted!r}") from None
    if "default" not in node:
        raise KeyError(f"{name} schema: {dotted!r} has no default")
    return copy.deepcopy(node["default"])
