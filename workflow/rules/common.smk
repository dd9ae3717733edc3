import json

from snakemake.utils import validate

from bridgevbi.scenario import coerce_numbers
from bridgevbi.study.pipeline import FIGURES, TABLES

# Snakemake reads YAML 1.1, where 2.0e10 is a string; make such values numbers first.
config.update(coerce_numbers(dict(config)))
validate(config, schema="../schemas/config.schema.yaml", set_default=True)

STUDY = config["study"]
RESULTS = f"results/{STUDY}"
BRIDGES = {b["name"]: b for b in config["bridges"]}
TRAFFIC = {t["name"]: t for t in config["traffic"]}
if len(BRIDGES) != len(config["bridges"]):
    raise ValueError("config: bridges[].name must be unique")
if len(TRAFFIC) != len(config["traffic"]):
    raise ValueError("config: traffic[].name must be unique")

wildcard_constraints:
    bridge="|".join(BRIDGES),
    traffic="|".join(TRAFFIC),


def canonical(obj):
    """Params as sorted-key JSON, so that reordering keys in the config reruns nothing."""
    return json.dumps(obj, sort_keys=True)


def traffic_index(wildcards):
    return list(TRAFFIC).index(wildcards.traffic)


def scenario_file(wildcards):
    return f"config/scenarios/{wildcards.scenario}.yaml"


def all_events(wildcards=None):
    return [f"{RESULTS}/events/{b}/{t}.parquet" for b in BRIDGES for t in TRAFFIC]


def all_summaries(wildcards=None):
    return [f"{RESULTS}/events/{b}/{t}_summary.csv" for b in BRIDGES for t in TRAFFIC]


def all_modal(wildcards=None):
    return [f"{RESULTS}/modal/{b}.nc" for b in BRIDGES]


def all_roughness(wildcards=None):
    return [f"{RESULTS}/roughness/{b}.nc" for b in BRIDGES]
