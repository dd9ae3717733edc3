"""Checks of a study config before any job of the workflow runs.

The workflow (``workflow/rules/common.smk``) calls :func:`check_study_config` while Snakemake
parses it, so a typo, a negative time step or a station beyond the deck stops the run at
once with one line naming the key's full path and what was expected, instead of failing in
the solve stage after every upstream stage, behind a dask traceback. The checks are:

- the study schema (``workflow/schemas/config.schema.yaml``), with finite numbers only
  (:data:`bridgevbi.config.schema.FiniteValidator`);
- the sections the study passes on to the package, against the package's own schemas: each
  bridge's scenario section and the ``solver`` section (the scenario schema's ``bridge`` and
  ``solver``), and each stream's ``sampler`` (``traffic.schema.json``);
- what no schema can say: unique bridge and stream names, and output stations on the deck
  of a built-in beam (0 <= x <= sum of the spans [m]).
"""

from __future__ import annotations

import yaml

from bridgevbi.config.loading import coerce_numbers
from bridgevbi.config.schema import load_schema, validate_against_schema
from bridgevbi.errors import ScenarioError
from bridgevbi.study.pipeline import bridge_scenario_section


def load_study_schema(path) -> dict:
    """The study config schema (YAML) at ``path``."""
    with open(path, encoding="utf-8") as fh:
        return yaml.safe_load(fh)


def _unique(items, what: str) -> None:
    names = [item.get("name") for item in items]
    for i, name in enumerate(names):
        if name in names[:i]:
            raise ScenarioError(f"{what}[{i}].name", f"{name!r} is used twice; names must be unique")


def _stations_on_deck(bridges) -> None:
    for bridge in bridges:
        spans, stations = bridge.get("spans"), bridge.get("stations")
        if not spans or not stations:
            continue
        length = float(sum(spans))
        for j, x in enumerate(stations):
            if not 0.0 <= float(x) <= length:
                raise ScenarioError(
                    f"bridges[{bridge['name']}].stations[{j}]",
                    f"{x} m is off the deck; expected 0 <= x <= {length:g} m (the sum of the spans)",
                )


def check_study_config(config: dict, schema: dict) -> dict:
    """Validate a study config; return it with exponent strings made numbers.

    Parameters
    ----------
    config : dict
        The study config as Snakemake read it (YAML 1.1, so "2.0e10" may be a string).
    schema : dict
        The study config schema (:func:`load_study_schema`).

    Returns
    -------
    dict
        ``config`` with exponent strings made floats (defaults are not filled in here).

    Raises
    ------
    ScenarioError
        The first problem, with the key's full path (``bridges[0].spans[1]``,
        ``traffic[busy].sampler.spacing``, ``solver.time_step``).
    """
    config = coerce_numbers(dict(config))
    validate_against_schema(config, schema)
    _unique(config["bridges"], "bridges")
    _unique(config["traffic"], "traffic")
    bridge_schema = load_schema("scenario")["properties"]["bridge"]
    for bridge in config["bridges"]:
        validate_against_schema(
            bridge_scenario_section(bridge), bridge_schema, root=f"bridges[{bridge['name']}]"
        )
    for stream in config["traffic"]:
        if "sampler" in stream:
            validate_against_schema(
                stream["sampler"], load_schema("traffic"), root=f"traffic[{stream['name']}].sampler"
            )
    if "solver" in config:
        validate_against_schema(
            config["solver"], load_schema("scenario")["properties"]["solver"], root="solver"
        )
    _stations_on_deck(config["bridges"])
    return config
