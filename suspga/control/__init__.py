"""Controlled suspensions: semi-active dampers and active actuators. The rooms:
:mod:`.laws` (the control laws, their numbers and metrics: plain NumPy), :mod:`.lqr`
(the ``lqr`` law's gain per design, from the Riccati equation) and
:mod:`.compose` (a kind with a controlled corner: the MJCF it adds, its responses and
metrics); the simulator that runs a controller between steps is
``suspga.sim.controlled``, its independent reference ``suspga.reference.controlled``."""

from suspga.control.laws import (
    ACTIVE,
    CONTROL_PARAMETERS,
    DEFAULTS,
    LAWS,
    METRICS,
    SEMI_ACTIVE,
    WEIGHTS,
    ControlSpec,
    Sensed,
    command,
    force,
    initial_command,
    law_values,
    parameter_names,
)

__all__ = [
    "ACTIVE",
    "CONTROL_PARAMETERS",
    "DEFAULTS",
    "LAWS",
    "METRICS",
    "SEMI_ACTIVE",
    "WEIGHTS",
    "ControlSpec",
    "Sensed",
    "command",
    "force",
    "initial_command",
    "law_values",
    "parameter_names",
]
