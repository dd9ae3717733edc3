"""Input files: YAML reading, the JSON schemas (``schemas/``) and validation against them.

* :mod:`~bridgevbi.config.loading`: YAML read strictly (UTF-8, duplicate keys refused,
  numbers in exponent notation kept numbers) and a scenario loaded and validated;
* :mod:`~bridgevbi.config.schema`: the schemas, validation with one-line messages that
  name the key, and finite numbers only.
"""

from bridgevbi._lazy import lazy_exports

__getattr__, __dir__, __all__ = lazy_exports(
    __name__,
    {
        "load_scenario": ".loading",
        "load_schema": ".schema",
        "read_yaml_checked": ".loading",
        "validate_against_schema": ".schema",
    },
)
