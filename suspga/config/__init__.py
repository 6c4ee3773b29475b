"""Configuration: scenario YAML -> a checked, frozen, passive ``Scenario``.

- :mod:`~suspga.config.yaml_reader`: safe YAML and typed, one-line-error access;
- :mod:`~suspga.config.loader`: a scenario file or mapping read section by section;
- :mod:`~suspga.config.paths`: the shipped files, ``vehicle.model`` and the MJCF's kind;
- :mod:`~suspga.config.roads`: the ``road:`` section;
- :mod:`~suspga.config.components`: the nonlinear components and their tables;
- :mod:`~suspga.config.designs`: parameter values, genes, a design checked against them;
- :mod:`~suspga.config.optimisers`: the ``objective``, ``ga`` and NSGA-II sections;
- :mod:`~suspga.config.checks`: run length, memory and integrator stability;
- :mod:`~suspga.config.scenario`: the records (``Scenario``, ``Gene``, ...).
"""

from suspga.config.checks import max_stable_timestep
from suspga.config.designs import check_design, free_genes, parse_design
from suspga.config.loader import from_mapping, load
from suspga.config.paths import default_scenario_path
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
