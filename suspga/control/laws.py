"""Suspension control laws: what a controlled damper or actuator is told at each
controller sample, from the states a car's sensors give.

Sign conventions: v_body, v_wheel are the body's and the wheel's vertical velocities
(m/s, + = up), v_rel = v_body - v_wheel the suspension's extension rate; a force F is
along the extension (N, + = pushing body and wheel apart: up on the body). A passive
damper gives F = -c v_rel.

Semi-active laws set a damping coefficient c within [c_min, c_max] (N.s/m); the damper's
force follows the velocity continuously, F = -c(t) v_rel, and stays dissipative:

- ``on_off_skyhook`` (Karnopp, Crosby & Harwood 1974): c_max when v_body v_rel > 0
  (the damper's force then opposes the body's motion, as a damper to the sky would),
  else c_min.
- ``skyhook``, continuous and clipped: c = clip(c_sky v_body / v_rel, c_min, c_max) when
  v_body v_rel > 0, else c_min: the ideal skyhook force -c_sky v_body where a damper can
  give it.
- ``groundhook`` (Valasek et al. 1997): the wheel's velocity in place of the body's, its
  ideal force -c_ground v_wheel on the wheel: c = clip(-c_ground v_wheel / v_rel, c_min,
  c_max) when v_wheel v_rel < 0, else c_min.
- ``hybrid`` (Ahmadian 2004): alpha times the skyhook coefficient plus (1 - alpha) times
  the groundhook one (each 0 where its condition fails), clipped to [c_min, c_max].
- ``add``, acceleration-driven damping (Savaresi, Silani & Bittanti 2005): c_max when
  a_body v_rel > 0, else c_min.
- ``sh_add``, mixed skyhook-ADD (Savaresi & Spelta 2007): with the crossover
  w = 2 pi crossover_hz, the skyhook rule where a_body^2 <= w^2 v_body^2 (the body's
  motion slower than the crossover) and the ADD rule elsewhere.

Active laws set a force, limited to +-``force_limit`` (N) and delivered through a
first-order lag of corner frequency ``bandwidth_hz`` (0: none):

- ``skyhook_active``: F = -c_sky v_body, the ideal skyhook.
- ``lqr``: full state feedback F = -K x from the design's linear model
  (:mod:`.lqr`), the gain K solved per design from weights on the body's acceleration,
  the travel, the dynamic tyre load and the force; on the seat, half and full cars
  each corner's gain is its own quarter car's (decentralised).

What the laws read (:class:`Sensed`): the body's and the wheel's velocities, the body's
acceleration as an accelerometer averaged over the last timestep gives it, and (for
``lqr``) the travel, the tyre's deflection from static equilibrium and the actuator's
force: the full state, as a wheel-travel sensor, a tyre-load estimate and the
actuator's load cell give it.

Every law runs at ``rate_hz``: it samples the state at t_j = j / rate_hz and its command,
applied ``delay_s`` later, is held until the next one takes over. Before the first
command takes effect a semi-active damper is at c_min and an actuator at 0 N.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from suspga.control import lqr

SEMI_ACTIVE = ("on_off_skyhook", "skyhook", "groundhook", "hybrid", "add", "sh_add")
ACTIVE = ("skyhook_active", "lqr")
LAWS = SEMI_ACTIVE + ACTIVE

# control parameter -> (unit, description); each is a design value, so a gene
CONTROL_PARAMETERS: dict[str, tuple[str, str]] = {
    "c_min": ("N.s/m", "semi-active damper: the softest setting"),
    "c_max": ("N.s/m", "semi-active damper: the hardest setting"),
    "c_sky": ("N.s/m", "skyhook gain"),
    "c_ground": ("N.s/m", "groundhook gain"),
    "alpha": ("-", "hybrid: the skyhook share (0..1)"),
    "crossover_hz": ("Hz", "sh_add: where the skyhook rule hands over to ADD"),
    "force_limit": ("N", "active: the actuator's force limit"),
    "bandwidth_hz": ("Hz", "active: the actuator's corner frequency (0: no lag)"),
    "weight_body_accel": ("s^4/m^2", "lqr: the weight on the body's acceleration squared"),
    "weight_travel": ("1/m^2", "lqr: the weight on the travel squared"),
    "weight_tire_load": ("1/N^2", "lqr: the weight on the dynamic tyre load squared"),
    "weight_force": ("1/N^2", "lqr: the weight on the force squared"),
}
# lqr's numbers as the scenario nests them (``weights: {travel: 1e4}``) -> parameter
WEIGHTS = {
    "body_accel": "weight_body_accel",
    "travel": "weight_travel",
    "tire_load": "weight_tire_load",
    "force": "weight_force",
}
_NEEDS = {
    "on_off_skyhook": ("c_min", "c_max"),
    "skyhook": ("c_min", "c_max", "c_sky"),
    "groundhook": ("c_min", "c_max", "c_ground"),
    "hybrid": ("c_min", "c_max", "c_sky", "c_ground", "alpha"),
    "add": ("c_min", "c_max"),
    "sh_add": ("c_min", "c_max", "crossover_hz"),
    "skyhook_active": ("c_sky", "force_limit", "bandwidth_hz"),
    "lqr": (*WEIGHTS.values(), "force_limit", "bandwidth_hz"),
}
DEFAULTS = {"bandwidth_hz": 0.0}
# a controlled corner's metrics (``compose.control_metrics``) -> unit
METRICS = {
    "rms_control_force": "N",
    "max_abs_control_force": "N",
    "mean_actuator_power": "W",
    "mean_dissipated_power": "W",
    "time_at_c_min": "-",
    "time_at_c_max": "-",
    "time_at_force_limit": "-",
}


@dataclass(frozen=True)
class ControlSpec:
    """A corner's controller (the scenario's ``vehicle.control``).

    Attributes:
        law: one of :data:`LAWS`.
        rate_hz: the controller's sample rate, Hz (a whole number of timesteps).
        delay_s: from a sample to its command taking effect, s (whole timesteps).
    """

    law: str
    rate_hz: float
    delay_s: float = 0.0

    @property
    def active(self) -> bool:
        return self.law in ACTIVE


@dataclass(frozen=True)
class Sensed:
    """What a controller reads at one sample, for every design: (n,) arrays.

    Attributes:
        v_body, v_wheel: vertical velocities of the body (at the corner) and the
            wheel, m/s, + = up.
        a_body: the body's vertical acceleration, m/s^2, the mean over the last
            timestep (0 at the first sample).
        travel: the suspension's extension from static equilibrium, m.
        tire_deflection: the wheel's height above the road from static equilibrium, m
            (+ = the tyre unloading).
        actuator_force: an actuator's force along the extension, N (its load cell; 0
            for a damper).
    """

    v_body: np.ndarray
    v_wheel: np.ndarray
    a_body: np.ndarray
    travel: np.ndarray
    tire_deflection: np.ndarray
    actuator_force: np.ndarray

    @property
    def state(self) -> np.ndarray:
        """The corner's state [travel, v_body, tire_deflection, v_wheel, actuator_force],
        (n, 5)."""
        return np.stack(
            [self.travel, self.v_body, self.tire_deflection, self.v_wheel, self.actuator_force],
            axis=1,
        )


def parameter_names(law: str) -> tuple[str, ...]:
    """The control parameters ``law`` uses."""
    return _NEEDS[law]


def law_values(
    law: str,
    designs: Sequence[Mapping[str, float]],
    prefix: str = "",
    plant_of: Callable[[Mapping[str, float]], Mapping[str, float]] | None = None,
) -> tuple[dict[str, np.ndarray], list[str | None]]:
    """The numbers :func:`command` takes for every design of a batch: parameter name
    -> (n,), and for ``lqr`` each design's ``gain`` (n, 5) from its corner's quarter
    car (``plant_of``, as :func:`suspga.control.lqr.gain`); and per design None or why
    it has no controller (an LQR gain that cannot be solved)."""
    values = {name: np.array([d[prefix + name] for d in designs]) for name in _NEEDS[law]}
    why: list[str | None] = [None] * len(designs)
    if law == "lqr":
        values["gain"], why = lqr.gains(designs, prefix, plant_of)
    return values, why


def initial_command(law: str, values: Mapping[str, np.ndarray]) -> np.ndarray:
    """The command before the first sample takes effect: c_min, or 0 N, (n,)."""
    if law in ACTIVE:
        return np.zeros_like(np.asarray(values["force_limit"], dtype=float))
    return np.asarray(values["c_min"], dtype=float)


def command(law: str, values: Mapping[str, np.ndarray], sensed: Sensed) -> np.ndarray:
    """The command of ``law`` at one sample for every design, (n,): a damping
    coefficient (N.s/m, semi-active) or a force (N, active, limited).

    Args:
        law: one of :data:`LAWS`.
        values: parameter name -> (n,) values (:data:`CONTROL_PARAMETERS`); for
            ``lqr`` also ``gain``, (n, 5) (:func:`suspga.control.lqr.gains`).
        sensed: what the controller reads.
    """
    p = {k: np.asarray(v, dtype=float) for k, v in values.items()}
    v_body, v_wheel, a_body = sensed.v_body, sensed.v_wheel, sensed.a_body
    v_rel = v_body - v_wheel
    if law in ACTIVE:
        limit = p["force_limit"]
        if law == "skyhook_active":
            wanted = -p["c_sky"] * v_body
        else:
            wanted = -np.einsum("ij,ij->i", p["gain"], sensed.state)
        return np.clip(wanted, -limit, limit)
    c_min, c_max = p["c_min"], p["c_max"]
    if law == "on_off_skyhook":
        return np.where(v_body * v_rel > 0, c_max, c_min)
    if law == "add":
        return np.where(a_body * v_rel > 0, c_max, c_min)
    if law == "sh_add":
        w = 2 * np.pi * p["crossover_hz"]
        slow = a_body**2 <= (w * v_body) ** 2
        hard = np.where(slow, v_body * v_rel > 0, a_body * v_rel > 0)
        return np.where(hard, c_max, c_min)
    with np.errstate(divide="ignore", invalid="ignore"):
        sky = np.where(v_body * v_rel > 0, p.get("c_sky", 0.0) * v_body / v_rel, 0.0)
        ground = np.where(v_wheel * v_rel < 0, -p.get("c_ground", 0.0) * v_wheel / v_rel, 0.0)
    if law == "skyhook":
        wanted = sky
    elif law == "groundhook":
        wanted = ground
    elif law == "hybrid":
        wanted = p["alpha"] * sky + (1.0 - p["alpha"]) * ground
    else:
        raise ValueError(f"unknown control law {law!r}")
    return np.clip(np.nan_to_num(wanted, nan=0.0, posinf=0.0, neginf=0.0), c_min, c_max)


def force(law: str, command_value: np.ndarray, v_rel: np.ndarray) -> np.ndarray:
    """The force a command gives at extension rate ``v_rel`` (N, along the extension):
    -c v_rel for a semi-active damper; the force itself for an actuator (before its
    lag)."""
    return command_value if law in ACTIVE else -command_value * v_rel
