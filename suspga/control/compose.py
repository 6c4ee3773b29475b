"""A kind with a controlled corner: the controller's parameters (usable as genes), the
actuator and sensors the MJCF gets, its responses, metrics, signals and plot.

The controlled element is one ``general`` actuator on the corner's suspension joint,
named ``<prefix>control``:

- semi-active: affine gain on the joint's velocity, gainprm = (0, 0, -1), so that its
  force is ctrl * (-v_rel): the control is the damping coefficient c (N.s/m) and the
  force follows the velocity continuously within a step, F = -c v_rel;
- active: gain 1, the control is the force (N); with a bandwidth, ``filterexact``
  dynamics of time constant 1 / (2 pi bandwidth_hz) between the command and the force.

Its gear is the corner's sign (+1 where the joint's coordinate is the extension, -1
where it is the compression), so that the actuator's length is the extension. Sensors:
the actuator's force (``<prefix>control_force``, along the extension) and velocity
(``<prefix>control_velocity``, the extension rate); the simulator also records each
step's command as a column ``<prefix>control_command`` beside the sensors.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import field, fields, make_dataclass, replace
from typing import Any

import mujoco
import numpy as np

from suspga.control.laws import CONTROL_PARAMETERS, METRICS, ControlSpec, parameter_names
from suspga.ride import statistics as st
from suspga.vehicles.base import Parameter, Plot, Signal

_COMPOSED: dict[tuple[str, ControlSpec], Any] = {}
BOUND_TOLERANCE = 1e-9  # relative: a command at a bound within this is at it


def actuator_name(prefix: str) -> str:
    return prefix + "control"


def add_to_spec(
    model_spec: mujoco.MjSpec,
    corner: Any,
    prefix: str,
    spec: ControlSpec,
    values: Mapping[str, float],
) -> None:
    """Adds the controlled actuator and its two sensors on the corner's joint. The
    actuator's gear is the corner's sign, so that its length is the extension whatever
    the joint's coordinate: its force and velocity are along the extension."""
    joint = corner.joint
    name = actuator_name(prefix)
    if spec.active:
        bandwidth = values.get(prefix + "bandwidth_hz", 0.0)
        actuator = model_spec.add_actuator(
            name=name, target=joint, trntype=mujoco.mjtTrn.mjTRN_JOINT
        )
        actuator.gainprm[0] = 1.0
        actuator.gear[0] = corner.sign
        if bandwidth > 0:
            actuator.dyntype = mujoco.mjtDyn.mjDYN_FILTEREXACT
            actuator.dynprm[0] = 1.0 / (2 * np.pi * bandwidth)
    else:
        actuator = model_spec.add_actuator(
            name=name, target=joint, trntype=mujoco.mjtTrn.mjTRN_JOINT
        )
        actuator.gaintype = mujoco.mjtGain.mjGAIN_AFFINE
        actuator.gainprm[0] = 0.0
        actuator.gainprm[2] = -1.0
        actuator.gear[0] = corner.sign
    model_spec.add_sensor(
        name=name + "_force",
        type=mujoco.mjtSensor.mjSENS_ACTUATORFRC,
        objtype=mujoco.mjtObj.mjOBJ_ACTUATOR,
        objname=name,
    )
    model_spec.add_sensor(
        name=name + "_velocity",
        type=mujoco.mjtSensor.mjSENS_ACTUATORVEL,
        objtype=mujoco.mjtObj.mjOBJ_ACTUATOR,
        objname=name,
    )


# a controlled corner's responses, (n, nstep) each, as ``<prefix><name>`` fields
FORCE = "control_force_n"  # the actuator's force, N, + = extension
COMMAND = "control_command"  # its command: N.s/m (semi-active) or N (active)
VELOCITY = "control_velocity_mps"  # the corner's extension rate, m/s
POWER = "control_power_w"  # F v_rel, W, + = delivered to the car
_RESPONSES: dict[tuple[type, tuple[str, ...]], type] = {}


def with_controls(
    responses: Any, corners: Mapping[str, tuple[np.ndarray, np.ndarray, np.ndarray]]
) -> Any:
    """A kind's responses with each controlled corner's force, command and extension
    rate (prefix -> three (n, nstep) arrays) and their power, as fields of a subclass
    of the kind's responses class (made once per class and corners)."""
    values = {f.name: getattr(responses, f.name) for f in fields(responses)}
    for prefix, (force, command, velocity) in corners.items():
        values.update({
            prefix + FORCE: force, prefix + COMMAND: command, prefix + VELOCITY: velocity,
            prefix + POWER: force * velocity,
        })  # fmt: skip
    return _rebuild(type(responses), tuple(corners), values)


def _rebuild(base: type, prefixes: tuple[str, ...], values: dict[str, Any]) -> Any:
    """An instance of the controlled subclass of ``base`` (made here once, and so
    picklable: an instance pickles as this call)."""
    key = (base, prefixes)
    if key not in _RESPONSES:
        names = [p + n for p in prefixes for n in (FORCE, COMMAND, VELOCITY, POWER)]

        def reduce(self: Any) -> tuple:
            return _rebuild, (base, prefixes, {f.name: getattr(self, f.name) for f in fields(self)})

        _RESPONSES[key] = make_dataclass(
            f"Controlled{base.__name__}",
            [(n, np.ndarray | None, field(default=None)) for n in names],
            bases=(base,),
            frozen=True,
            namespace={"__reduce__": reduce},
        )
    return _RESPONSES[key](**values)


def compose(kind: Any, controls: tuple[tuple[str, ControlSpec], ...]) -> Any:
    """The kind with its controlled corners (corner prefix, controller); none: the
    kind itself. One object per choice (kept)."""
    if not controls:
        return kind
    key = (kind.name, controls)
    if key not in _COMPOSED:
        _COMPOSED[key] = _compose(kind, dict(controls))
    return _COMPOSED[key]


def _compose(kind: Any, chosen: dict[str, ControlSpec]) -> Any:
    parameters = dict(kind.parameters)
    metrics = dict(kind.metrics)
    sensors = list(kind.sensors)
    signals, plots = list(kind.signals), list(kind.plots)
    for prefix, spec in chosen.items():
        for name in parameter_names(spec.law):
            unit, description = CONTROL_PARAMETERS[name]
            key = prefix + name
            parameters[key] = Parameter(
                key, key, unit, description, None, may_be_zero=name in ("alpha", "bandwidth_hz")
            )
        metrics.update({prefix + k: u for k, u in METRICS.items()})
        name = actuator_name(prefix)
        sensors += [name + "_force", name + "_velocity"]
        where = prefix.rstrip("_").replace("_", " ")
        where = f"{where} " if where else ""
        unit = "N" if spec.active else "N.s/m"
        what = "force" if spec.active else "damping"
        signals += [
            Signal(name + "_force", prefix + FORCE, "N", f"{where}controlled force"),
            Signal(name + "_command", prefix + COMMAND, unit, f"{where}commanded {what}"),
            Signal(name + "_power", prefix + POWER, "W", f"{where}controlled power"),
            Signal(name + "_velocity", prefix + VELOCITY, "m/s", f"{where}extension rate"),
        ]
        plots += [
            Plot(name + "_force", f"{where}controlled force (N, + = extension)".capitalize(),
                 (name + "_force",), group=f"{where}control".capitalize()),
            Plot(name + "_command", f"{where}commanded {what} ({unit})".capitalize(),
                 (name + "_command",), group=f"{where}control".capitalize()),
            Plot(name + "_power",
                 f"{where}controlled power (W, + = delivered, - = dissipated)".capitalize(),
                 (name + "_power",), group=f"{where}control".capitalize()),
        ]  # fmt: skip
    base_extract, base_metrics, base_rig = kind.extract, kind.ride_metrics, kind.rig
    springs = {c.prefix: c.index for c in kind.corners}

    def extract(r: Any) -> Any:
        return with_controls(
            base_extract(r),
            {
                prefix: tuple(
                    r.value(actuator_name(prefix) + suffix)
                    for suffix in ("_force", "_command", "_velocity")
                )
                for prefix in chosen
            },
        )

    def rig(responses: Any, index: int, params: Mapping[str, float], x_m: np.ndarray) -> Any:
        drawn = base_rig(responses, index, params, x_m)
        drawn_springs = list(drawn.springs)
        for prefix, spec in chosen.items():
            i = springs[prefix]
            setting = control_setting(spec, responses, index, params, prefix)
            drawn_springs[i] = replace(drawn_springs[i], setting=setting)
        return replace(drawn, springs=tuple(drawn_springs))

    def ride_metrics(responses: Any, params: Sequence[Mapping[str, float]], **kw: Any) -> dict:
        out = base_metrics(responses, params, **kw)
        for prefix, spec in chosen.items():
            out.update(control_metrics(prefix, spec, responses, params))
        return st.blank_failed(out, responses.failure)

    return replace(
        kind,
        parameters=parameters,
        metrics=metrics,
        sensors=tuple(sensors),
        signals=tuple(signals),
        plots=tuple(plots),
        extract=extract,
        ride_metrics=ride_metrics,
        rig=rig,
        controls=tuple(chosen.items()),
    )


def control_setting(
    spec: ControlSpec, responses: Any, index: int, params: Mapping[str, float], prefix: str
) -> np.ndarray:
    """A design's setting over the run, (nstep,) from 0 to 1: (c - c_min) / (c_max -
    c_min) for a damper (0 where they are equal), |F| / force_limit for an actuator."""
    if spec.active:
        force = np.abs(getattr(responses, prefix + FORCE)[index])
        return force / params[prefix + "force_limit"]
    c_min, c_max = params[prefix + "c_min"], params[prefix + "c_max"]
    span = c_max - c_min
    command = getattr(responses, prefix + COMMAND)[index]
    return (command - c_min) / span if span > 0 else np.zeros_like(command)


def control_metrics(
    prefix: str,
    spec: ControlSpec,
    responses: Any,
    params: Sequence[Mapping[str, float]],
) -> dict[str, np.ndarray]:
    """One controlled corner's metrics, (n,) each: r.m.s. and peak force (N); the mean
    power the actuator delivers (positive F v_rel, W) and the mean power dissipated
    (positive -F v_rel, W); the fractions of time at c_min, at c_max (semi-active) and
    at the force limit (active; 0 where they do not apply)."""
    f, cmd, power = (getattr(responses, prefix + n) for n in (FORCE, COMMAND, POWER))
    zero = np.zeros(len(f))

    def share(bound: str) -> np.ndarray:
        level = np.array([[p[prefix + bound]] for p in params])
        near = np.abs(np.abs(cmd) - level) <= BOUND_TOLERANCE * np.maximum(np.abs(level), 1.0)
        return np.mean(near, axis=1)

    return {
        prefix + "rms_control_force": st.rms(f),
        prefix + "max_abs_control_force": st.max_abs(f),
        prefix + "mean_actuator_power": np.mean(np.maximum(power, 0.0), axis=1),
        prefix + "mean_dissipated_power": np.mean(np.maximum(-power, 0.0), axis=1),
        prefix + "time_at_c_min": zero if spec.active else share("c_min"),
        prefix + "time_at_c_max": zero if spec.active else share("c_max"),
        prefix + "time_at_force_limit": share("force_limit") if spec.active else zero,
    }
