"""Controlled suspensions: semi-active dampers and active actuators. The rooms:
:mod:`.laws` (the control laws, their numbers and metrics: plain NumPy) and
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
    ControlSpec,
    command,
    force,
    initial_command,
    parameter_names,
)

__all__ = [
    "ACTIVE",
    "CONTROL_PARAMETERS",
    "DEFAULTS",
    "LAWS",
    "METRICS",
    "SEMI_ACTIVE",
    "ControlSpec",
    "command",
    "force",
    "initial_command",
    "parameter_names",
]
