"""The scenario schema is the one place scenario defaults are written.

A scenario without its optional keys simulates exactly as with the schema's defaults written
out; :func:`schema_default` refuses a key without a default; and no module of the package
retypes a schema default as a literal (``.get("lane", 0)``), except the documented ones.
"""

from __future__ import annotations

import ast
import copy
import json
import warnings
from pathlib import Path

import numpy as np
import pytest
import yaml

import bridgevbi
from bridgevbi.config.scenario import Scenario
from bridgevbi.config.schema import load_schema, schema_default

PACKAGE = Path(bridgevbi.__file__).parent

BRIDGE = {"spans": [20.0], "flexural_rigidity": 5e9, "mass_per_length": 4000.0}
QUARTER_CAR = {
    "sprung_mass": 6000.0,
    "unsprung_mass": 600.0,
    "suspension_stiffness": 6e5,
    "tyre_stiffness": 2.5e6,
    "suspension_damping": 1e4,
}
SPARSE = {
    "bridge": BRIDGE,
    "vehicles": [{"model": "quarter_car", "parameters": QUARTER_CAR, "speed": 20.0, "position": -5.0}],
    # a short approach and a coarse step keep the event small; everything else is left out
    "road": {"approach_length": 5.0},
    "solver": {"time_step": 0.005},
}

#: Literal defaults still written in modules that read their own section of the scenario
#: (they are also called without a scenario, by the study and the tests): (module, key).
#: Each equals the schema's default, which this test checks; a new one fails the test.
EXCEPTIONS = {
    # the study's configuration (the workflow's config schema) as its own module reads it
    ("study/pipeline.py", "lane"),
    ("study/pipeline.py", "method"),  # traffic[].events.method: presence
    # a table's own attribute (the confidence of its intervals), not lifetime.confidence
    ("study/tables.py", "confidence"),
}

#: The study config schema (a Snakemake workflow file, beside the package's own schemas).
STUDY_SCHEMA = Path(__file__).resolve().parents[1] / "workflow" / "schemas" / "config.schema.yaml"


def _defaults(node: dict, path: str = "") -> dict[str, object]:
    """Dotted key -> default of every key of a schema's plain ``properties`` (and ``items``)."""
    out = {}
    for key, sub in node.get("properties", {}).items():
        dotted = f"{path}.{key}" if path else key
        if "default" in sub:
            out[dotted] = sub["default"]
        out.update(_defaults(sub, dotted))
        if isinstance(sub.get("items"), dict):
            out.update(_defaults(sub["items"], dotted))
    return out


def _written_out(scenario: dict) -> dict:
    """``scenario`` with the default of every solver, output, vehicle and beam key it omits."""
    full = copy.deepcopy(scenario)
    for section, keys in (
        ("solver", ("method", "free_vibration", "newmark", "tolerance", "max_iterations")),
        ("output", ("lane", "vehicle_response", "recovery")),
        ("road", ("approach_length", "roughness", "lanes_correlated", "features", "tyre_patch_length")),
        ("bridge", ("modes", "damping_ratio", "element_length")),
    ):
        part = full.setdefault(section, {})
        for key in keys:
            part.setdefault(key, schema_default("scenario", f"{section}.{key}"))
    for vehicle in full["vehicles"]:
        for key in ("direction", "acceleration", "lane"):
            vehicle.setdefault(key, schema_default("scenario", f"vehicles.{key}"))
    full.setdefault("seed", schema_default("scenario", "seed"))
    full.setdefault("name", schema_default("scenario", "name"))
    return full


def test_a_scenario_without_optional_keys_simulates_with_the_schema_defaults():
    full = _written_out(SPARSE)
    assert full != SPARSE and full["solver"]["max_iterations"] == 100
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sparse, written = bridgevbi.simulate(SPARSE), bridgevbi.simulate(full)
    # the stored scenario is the one given, without the defaults filled in
    assert json.loads(sparse.attrs["scenario"]) == SPARSE
    assert json.loads(written.attrs["scenario"]) == full
    for ds in (sparse, written):
        for key in ("scenario", "solver_wall_time_s"):
            ds.attrs.pop(key)
    assert sparse.attrs == written.attrs
    assert set(sparse.variables) == set(written.variables)
    for name in sparse.variables:
        np.testing.assert_array_equal(sparse[name].values, written[name].values)
    assert sparse.identical(written)


def test_the_typed_scenario_takes_the_schema_defaults():
    sc = Scenario.load(SPARSE)
    assert sc.solver.method == schema_default("scenario", "solver.method")
    assert sc.solver.tolerance == schema_default("scenario", "solver.tolerance")
    assert (sc.solver.newmark_beta, sc.solver.newmark_gamma) == (0.25, 0.5)
    assert sc.solver.time_step == 0.005 and sc.solver.duration is None
    assert sc.output.recovery == "mode_acceleration" and sc.output.stations is None
    assert sc.lanes == (0,) and sc.seed == 0 and sc.approach_length == 5.0
    assert sc.road == {} and sc.given == SPARSE
    # a partial newmark mapping takes the other parameter's default
    sc = Scenario.load({**SPARSE, "solver": {"newmark": {"beta": 0.3}}})
    assert (sc.solver.newmark_beta, sc.solver.newmark_gamma) == (0.3, 0.5)
    assert Scenario.load({**SPARSE, "road": {}}).approach_length == 50.0


@pytest.mark.parametrize(
    "dotted", ["solver.time_step", "bridge.spans", "vehicles.speed", "road.grid_spacing"]
)
def test_schema_default_of_a_key_without_one_is_a_key_error(dotted):
    with pytest.raises(KeyError, match="has no default"):
        schema_default("scenario", dotted)
    with pytest.raises(KeyError, match="no key"):
        schema_default("scenario", "solver.tolerence")


def test_schema_default_reads_through_lists_and_copies():
    assert schema_default("scenario", "vehicles.lane") == 0
    assert schema_default("scenario", "road.features.extend") == "zero"
    newmark = schema_default("scenario", "solver.newmark")
    newmark["beta"] = 1.0
    assert schema_default("scenario", "solver.newmark")["beta"] == 0.25


def test_every_scenario_key_is_documented():
    def walk(node, path):
        for key, sub in node.get("properties", {}).items():
            dotted = f"{path}.{key}" if path else key
            yield dotted, sub
            yield from walk(sub, dotted)
            if isinstance(sub.get("items"), dict):
                yield from walk(sub["items"], dotted)

    keys = dict(walk(load_schema("scenario"), ""))
    assert [k for k, sub in keys.items() if not sub.get("description")] == []
    for key in (
        "road.roughness",
        "road.lanes_correlated",
        "road.features",
        "road.features.kind",
        "road.tyre_patch_length",
        "road.grid_spacing",
    ):
        assert key in keys


def _literal(node):
    try:
        return ast.literal_eval(node)
    except ValueError:
        return _literal


def _retyped_defaults() -> set[tuple[str, str]]:
    """(module, key) of every ``x.get("key", literal)``, ``x.pop(...)`` or
    ``x.setdefault(...)`` in the package where some key of that name, in the package's
    schemas or the study's, has that literal (same type) as its default."""
    by_key: dict[str, list] = {}
    schemas = [load_schema(name) for name in ("scenario", "traffic", "automaton")]
    schemas.append(yaml.safe_load(STUDY_SCHEMA.read_text(encoding="utf-8")))
    for schema in schemas:
        for dotted, value in _defaults(schema).items():
            by_key.setdefault(dotted.rsplit(".", 1)[-1], []).append(value)
    found = set()
    for path in sorted(PACKAGE.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if not (
                isinstance(node, ast.Call)
                and isinstance(node.func, ast.Attribute)
                and node.func.attr in ("get", "pop", "setdefault")
                and len(node.args) == 2
                and isinstance(node.args[0], ast.Constant)
                and node.args[0].value in by_key
            ):
                continue
            value = _literal(node.args[1])
            if any(value == d and type(value) is type(d) for d in by_key[node.args[0].value]):
                found.add((path.relative_to(PACKAGE).as_posix(), node.args[0].value))
    return found


def test_no_module_retypes_a_schema_default():
    found = _retyped_defaults()
    assert found - EXCEPTIONS == set(), "read these from the schema (schema_default) instead"


def test_the_exception_list_holds_only_live_exceptions():
    # an entry whose literal is gone (read from the schema now) is taken off the list
    assert EXCEPTIONS - _retyped_defaults() == set()
