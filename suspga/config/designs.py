"""Design values: a parameter's value within physical limits, the ``design:`` genes, and
a design given in code or on the command line checked against a scenario's genes."""

from __future__ import annotations

import math
from typing import Any

from suspga.config.scenario import (
    Gene,
    Scenario,
)
from suspga.config.yaml_reader import Reader, did_you_mean, number
from suspga.errors import InputError
from suspga.vehicles.base import Kind, Parameter

# beyond these a value is a typo or an attack, not a vehicle (SI units)
PHYSICAL_LIMITS = {
    "N/m": 1e10,
    "N.s/m": 1e9,
    "kg": 1e6,
    "kg.m^2": 1e8,
    "m": 50.0,
    "m/s": 100.0,
    "-": 100.0,
    "N/m^2": 1e13,
    "N/m^3": 1e16,
    "N": 1e9,
    "Hz": 1e5,
    "s^4/m^2": 1e12,  # control weights (suspga.control.laws)
    "1/m^2": 1e12,
    "1/N^2": 1e12,
}


def parameter_value(r: Reader, key: str, raw: Any, parameter: Parameter) -> float:
    """A parameter's value from the YAML: a number of its sign (positive; at least 0
    when it may be absent, any sign when signed), within physical limits."""
    value = number(
        raw,
        r,
        key,
        positive=not (parameter.signed or parameter.may_be_zero),
        minimum=0.0 if parameter.may_be_zero and not parameter.signed else None,
    )
    return _physical(r, key, value, parameter)


def _physical(r: Reader, key: str, value: float, parameter: Parameter) -> float:
    limit = PHYSICAL_LIMITS[parameter.unit]
    if abs(value) > limit:
        raise r.error(key, f"{value:g} {parameter.unit} is beyond any vehicle (at most {limit:g})")
    return value


def read_design(data: Any, file: str, kind: Kind) -> tuple[Gene, ...]:
    r = Reader(data, file, "design", set(kind.parameters))
    genes = []
    for name, value in r.data.items():
        p = kind.parameters[name]
        if isinstance(value, list):
            if len(value) != 2:
                raise r.error(name, f"bounds must be [min, max], got {len(value)} values")
            low, high = (parameter_value(r, name, v, p) for v in value)
            if low > high:
                raise r.error(name, f"inverted bounds [{low:g}, {high:g}]")
        else:
            low = high = parameter_value(r, name, value, p)
        genes.append(Gene(name, low, high))
    return tuple(genes)


def parse_design(
    scenario: Scenario, assignments: list[str], *, source: str = "--design"
) -> dict[str, float]:
    """Parses ``name=value`` assignments against the scenario's genes.

    Args:
        scenario: the scenario (bounds).
        assignments: e.g. ``["ks=71744", "cs=48774"]``; a gene at most once.
        source: name used in error messages.

    Returns:
        name -> value for the named genes; midpoints for the genes not named.
    """
    values: dict[str, object] = {}
    for item in assignments:
        key, sep, text = item.partition("=")
        key = key.strip()
        if not sep:
            raise InputError(f"expected name=value, got {item!r}", file=source)
        if key in values:
            raise InputError("given twice", file=source, key=key)
        try:
            values[key] = float(text)
        except ValueError:
            raise InputError(f"not a number: {text!r}", file=source, key=key) from None
    return check_design(scenario, values, source=source)


def check_design(scenario: Scenario, design: Any, *, source: str = "design") -> dict[str, float]:
    """A design checked against the scenario's genes.

    Args:
        scenario: the scenario (bounds).
        design: gene name -> value (SI units).
        source: name used in error messages.

    Returns:
        name -> value of every gene, in the scenario's order; the genes not given at
        their midpoints.
    """
    if not isinstance(design, dict):
        raise InputError(
            f"a design must be a mapping gene -> value, got {type(design).__name__}", file=source
        )
    by_name = {g.name: g for g in scenario.design}
    values = {g.name: g.midpoint for g in scenario.design}
    for key, value in design.items():
        if key not in by_name:
            raise InputError(
                f"not a design gene ({did_you_mean(str(key), by_name)}genes: {', '.join(by_name)})",
                file=source,
                key=str(key),
            )
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise InputError(f"not a number: {value!r}", file=source, key=key)
        value = float(value)
        gene = by_name[key]
        if not math.isfinite(value) or not gene.low <= value <= gene.high:
            raise InputError(
                f"{value:g} is outside the bounds [{gene.low:g}, {gene.high:g}]",
                file=source,
                key=key,
            )
        values[key] = value
    return values


def free_genes(scenario: Scenario) -> tuple[Gene, ...]:
    """The genes an optimiser may move.

    Raises:
        InputError: every gene is pinned (``design``).
    """
    if not scenario.genes:
        raise InputError(
            "no free gene to optimise (every gene is pinned)", file=scenario.source, key="design"
        )
    return scenario.genes
