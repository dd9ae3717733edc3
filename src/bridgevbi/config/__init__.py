"""Input files: YAML reading, the JSON schemas (``schemas/``) and validation against them.

* :mod:`~bridgevbi.config.loading`: YAML read strictly (UTF-8, duplicate keys refused,
  numbers in exponent notation kept numbers) and a scenario loaded and validated;
* :mod:`~bridgevbi.config.schema`: the schemas, validation with one-line messages that
  name the key, and finite numbers only.
"""

from bridgevbi.config.loading import load_scenario, read_yaml_checked
from bridgevbi.config.schema import load_schema, validate_against_schema

__all__ = ["load_schema", "load_scenario", "read_yaml_checked", "validate_against_schema"]
