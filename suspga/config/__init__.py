"""Configuration: scenario YAML -> a checked, frozen, passive ``Scenario``.

- :mod:`~suspga.config.yaml_reader`: safe YAML and typed, one-line-error access;
- :mod:`~suspga.config.loader`: the section parsers, the stability and run-length
  checks, ``--design`` parsing;
- :mod:`~suspga.config.scenario`: the records (``Scenario``, ``Gene``, ...).
"""

from suspga.config.loader import (
    check_design,
    default_scenario_path,
    free_genes,
    from_mapping,
    load,
    max_stable_timestep,
    parse_design,
)
from suspga.config.scenario import MAX_POPULATION, Gene, Scenario

__all__ = [
    "MAX_POPULATION",
    "Gene",
    "Scenario",
    "check_design",
    "default_scenario_path",
    "free_genes",
    "from_mapping",
    "load",
    "max_stable_timestep",
    "parse_design",
]
