"""Nonlinear suspension components: damper curves, progressive springs, bump and
rebound stops and a tyre that cannot pull, built natively in MuJoCo (no callbacks).

A *corner* is one suspension (a joint whose coordinate is the suspension extension,
positive when the body rises from the wheel) over one tyre actuator. Its components
are chosen in the scenario; each linear setting adds nothing to the MJCF, so a
scenario without components compiles exactly the linear model. How each part is made
(MuJoCo's XML reference for ``general`` actuators, ``forcerange`` and a tendon's
two-value ``springlength``; the clamp after gain and bias is ``mj_fwdActuation`` in
MuJoCo's ``engine_forward.c``, the damping-ratio rewrite ``engine_setconst.c``):

- **damper curve** (bilinear with a knee, or a force-velocity table): the joint's
  linear damping is replaced by a sum of affine ``general`` actuators on the joint,
  each clamped by its ``forcerange`` (MuJoCo clamps after gain and bias), one per
  segment of the piecewise-linear curve: ``clip(b0 + b2*v, lo, hi)``. Every ``b2`` is
  <= 0: a positive one on an actuator with zero gain would be read by the compiler as
  a damping *ratio* and replaced (:func:`verify` fails loudly if any written value
  differs from the compiled one).
- **progressive spring**: the joint's polynomial stiffness (``jnt_stiffnesspoly``).
- **stops**: fixed tendons on the joint with a two-value ``springlength`` (a dead
  band: no force inside it, a spring outside), placed per design around the static
  ride height.
- **lift-off tyre**: the tyre actuator's ``forcerange = [0, inf]``: its total force,
  damping included, never pulls the wheel down.

Sign conventions: damper tables are dyno curves, force (N) against damper velocity
(m/s), both positive in extension (rebound); a damper resists its motion, so its force
has the sign of its velocity. Travel and clearances are measured from static ride
height. Arrays are numpy, SI units.

The package's rooms: :mod:`.curves` (force curves), :mod:`.corner` (the records),
:mod:`.laws` (one design's force laws), :mod:`.mjcf` (the MuJoCo build and writes),
:mod:`.metrics` (a corner's metrics), :mod:`.compose` (a kind with its components).
"""

from suspga.vehicles.components.compose import compose
from suspga.vehicles.components.corner import (
    BILINEAR,
    COMPONENT_PARAMETERS,
    Corner,
    CornerSpec,
    corner_values,
    from_json,
    parameter_names,
    to_json,
)
from suspga.vehicles.components.curves import (
    BAND_M,
    DAMPER_KINDS,
    SPRING_KINDS,
    DamperCurve,
    bilinear,
    stop_curve,
)
from suspga.vehicles.components.laws import Fitted
from suspga.vehicles.components.metrics import AIRBORNE_RATIO, METRICS, corner_metrics, longest_run
from suspga.vehicles.components.mjcf import (
    add_to_spec,
    preload_springs,
    sensor_fields,
    static_weight,
    verify,
    write,
)

__all__ = [
    "AIRBORNE_RATIO",
    "BAND_M",
    "BILINEAR",
    "COMPONENT_PARAMETERS",
    "DAMPER_KINDS",
    "METRICS",
    "SPRING_KINDS",
    "Corner",
    "CornerSpec",
    "DamperCurve",
    "Fitted",
    "add_to_spec",
    "bilinear",
    "compose",
    "corner_metrics",
    "corner_values",
    "from_json",
    "longest_run",
    "parameter_names",
    "preload_springs",
    "sensor_fields",
    "static_weight",
    "stop_curve",
    "to_json",
    "verify",
    "write",
]
