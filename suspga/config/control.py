"""Reading a corner's controller from its scenario (``vehicle.control``): the law, its
sample rate and delay, and its numbers, each a parameter value and so possibly a gene
(``c_max: [2000, 9000]`` under ``design:``). Problems raise
:class:`~suspga.errors.InputError` naming the file and key."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from suspga.config.designs import PHYSICAL_LIMITS
from suspga.config.yaml_reader import Reader
from suspga.control import (
    CONTROL_PARAMETERS,
    DEFAULTS,
    LAWS,
    WEIGHTS,
    ControlSpec,
    lqr,
    parameter_names,
)
from suspga.errors import InputError

# the lqr weights nest under ``weights:`` (their genes are ``weight_<name>``)
KEYS = {"law", "rate_hz", "delay_s", "weights"} | (set(CONTROL_PARAMETERS) - set(WEIGHTS.values()))
# the kinds with a controlled reference
CONTROLLED_KINDS = ("quarter_car", "quarter_car_seat", "half_car", "full_car")
TIMESTEP_TOLERANCE = 1e-6  # relative: a rate or a delay this close is whole timesteps


def control_keys(corners: tuple[Any, ...]) -> list[str]:
    """The ``vehicle:`` key of each corner's controller: ``control`` on a quarter car,
    ``front_control`` ... on the half and full cars (none on a linkage corner)."""
    return [c.prefix + "control" for c in corners if not c.line]


def read_control(
    veh: Reader, kind: Any, base: dict[str, float], components: Mapping[str, Any]
) -> tuple[tuple[str, ControlSpec], ...]:
    """The controlled corners ((prefix, spec), ...) and their numbers (with the corner's
    prefix), written into ``base`` (name -> SI value); empty without a controller.
    ``components``: the corners' nonlinear components (prefix -> ``CornerSpec``): a
    nonlinear damper and a controller cannot share a corner."""
    out = []
    for corner in kind.corners:
        key = corner.prefix + "control"
        if veh.has(key) and kind.name not in CONTROLLED_KINDS:
            raise veh.error(
                key,
                f"a controller is available on the {', the '.join(CONTROLLED_KINDS)}, "
                f"not on the {kind.name}",
            )
        if veh.has(key):
            spec = _read_one(veh, key, kind, corner.prefix, base, components)
            out.append((corner.prefix, spec))
    controlled = {prefix for prefix, _ in out}
    for corner in kind.corners:  # a passive damping shared by corners (an axle's cs_f)
        for other in kind.corners:
            if corner.prefix in controlled and other.cs == corner.cs:
                if other.prefix not in controlled:
                    raise veh.error(
                        other.prefix + "control",
                        f"missing: {corner.prefix}control replaces the damping {corner.cs}, "
                        f"which {other.prefix.rstrip('_')} shares (give both a controller)",
                    )
    return tuple(out)


def _read_one(
    veh: Reader,
    key: str,
    kind: Any,
    prefix: str,
    base: dict[str, float],
    components: Mapping[str, Any],
) -> ControlSpec:
    chosen = components.get(prefix)
    if chosen is not None and chosen.damper != "linear":
        raise veh.error(
            prefix + "damper", f"a {chosen.damper} damper and a controller on the same corner"
        )
    r = Reader(veh.raw(key), veh.file, veh.sub(key), KEYS)
    law = r.choice("law", LAWS)
    rate = r.number("rate_hz", positive=True)
    delay = r.number("delay_s", 0.0, minimum=0.0)
    used = parameter_names(law)
    for name in KEYS - {"law", "rate_hz", "delay_s"}:
        needed = name in used or (name == "weights" and law == "lqr")
        if r.has(name) and not needed:
            shown = ", ".join(n for n in used if n not in WEIGHTS.values())
            raise r.error(name, f"not a number of the {law} law (it uses {shown})")
    weights = None
    if r.has("weights"):
        weights = Reader(r.raw("weights"), r.file, r.sub("weights"), set(WEIGHTS))
    for name in used:
        short = next((k for k, v in WEIGHTS.items() if v == name), None)
        source, key = (weights, short) if short else (r, name)
        if source is not None and source.has(key):
            unit = CONTROL_PARAMETERS[name][0]
            value = source.number(key, minimum=0.0)
            limit = PHYSICAL_LIMITS[unit]
            if value > limit:
                raise source.error(
                    key, f"{value:g} {unit} is beyond any vehicle (at most {limit:g})"
                )
            base[prefix + name] = value
        elif name in DEFAULTS:
            base[prefix + name] = DEFAULTS[name]
    return ControlSpec(law, rate, delay)


def check_control(scenario: Any, genes: Mapping[str, Any]) -> None:
    """What needs the timestep and the genes: the rate and delay in whole timesteps, the
    passive damper not a gene nor nonlinear on a controlled corner, every number of the
    law given, c_min <= c_max and 0 <= alpha <= 1 over the genes' bounds."""
    kind = scenario.kind
    file = scenario.source
    dt = scenario.simulation.timestep_s
    for prefix, spec in kind.controls:
        key = f"vehicle.{prefix}control"
        steps = 1.0 / (spec.rate_hz * dt)
        if steps < 1 - TIMESTEP_TOLERANCE or abs(steps - round(steps)) > TIMESTEP_TOLERANCE * steps:
            raise InputError(
                f"{spec.rate_hz:g} Hz is not a whole number of {dt:g} s timesteps "
                f"({steps:.4g} per sample)",
                file=file,
                key=f"{key}.rate_hz",
            )
        delay = spec.delay_s / dt
        if abs(delay - round(delay)) > TIMESTEP_TOLERANCE * max(delay, 1.0):
            raise InputError(
                f"{spec.delay_s:g} s is not a whole number of {dt:g} s timesteps",
                file=file,
                key=f"{key}.delay_s",
            )
        if prefix + "bandwidth_hz" in genes:
            raise InputError(
                f"the actuator's lag is built into the model: not a gene (set {key}.bandwidth_hz)",
                file=file,
                key=f"design.{prefix}bandwidth_hz",
            )
        corner = next(c for c in kind.corners if c.prefix == prefix)
        if corner.cs in genes:
            raise InputError(
                f"the {spec.law} controller replaces the passive damping {corner.cs}: "
                "not a gene here",
                file=file,
                key=f"design.{corner.cs}",
            )
        low, high = {}, {}
        for name in parameter_names(spec.law):
            full = prefix + name
            if full in genes:
                low[name], high[name] = genes[full].low, genes[full].high
            elif full in scenario.vehicle:
                low[name] = high[name] = scenario.vehicle[full]
            else:
                short = next((k for k, v in WEIGHTS.items() if v == name), None)
                raise InputError(
                    f"missing (the {spec.law} law needs it; or make {full} a gene)",
                    file=file,
                    key=f"{key}.weights.{short}" if short else f"{key}.{name}",
                )
        if "c_min" in low and low["c_max"] < high["c_min"]:
            raise InputError(
                f"c_min (up to {high['c_min']:g}) can exceed c_max (from {low['c_max']:g})",
                file=file,
                key=f"{key}.c_min",
            )
        if "alpha" in high and not (0.0 <= low["alpha"] and high["alpha"] <= 1.0):
            raise InputError("must lie within 0 and 1", file=file, key=f"{key}.alpha")
        for name in ("c_max", "c_sky", "force_limit"):
            if name in low and not (low[name] > 0 and math.isfinite(high[name])):
                raise InputError("must be positive", file=file, key=f"{key}.{name}")
        if spec.law == "lqr":
            _check_gain(scenario, corner, low, f"{key}.weights")


def _check_gain(scenario: Any, corner: Any, low: Mapping[str, float], key: str) -> None:
    """The base design's LQR gain on its corner's quarter car, with each weight at its
    lowest: weights that leave the Riccati equation without a stabilising solution are
    refused here, not found design by design in the run."""
    prefix = corner.prefix
    params = {**scenario.parameters(), **{prefix + k: v for k, v in low.items()}}
    try:
        lqr.gain(params, prefix, corner.quarter_car)
    except ValueError as exc:
        raise InputError(str(exc), file=scenario.source, key=key) from None
