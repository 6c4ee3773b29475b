"""A corner (one suspension over one tyre, as a kind declares it) and the components a
scenario chooses for it (``CornerSpec``), their parameter names and their JSON form."""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from suspga.vehicles.base import GRAVITY_MPS2
from suspga.vehicles.components.curves import DamperCurve


@dataclass(frozen=True)
class Corner:
    """Where a kind's components attach: one suspension joint over one tyre.

    Attributes:
        prefix: prefix of its parameter names (``""``; ``front_`` on the half car).
        joint: the suspension joint (coordinate = extension, m).
        tyre: the tyre actuator under it.
        ks: the parameter holding its linear spring rate (N/m).
        cs: the parameter holding its linear damping (N.s/m).
        static_load: parameters -> the static force in its spring (N): the weight
            it carries.
        responses: a batch of the kind's responses -> this corner's (travel from
            ride height (n, nstep) m, its rate (n, nstep) m/s, total tyre force (n,
            nstep) N, static tyre load (n,) N), read from the sensors named
            :attr:`velocity_sensor` and :attr:`tyre_sensor`.
        fields: the responses attributes holding its (suspension velocity, total tyre
            force, damper force) read from those sensors and :attr:`damper_sensor`, and
            its (spring force, stop force) that ``Kind.derive`` adds.
        index: its place among the kind's replay springs and wheels.
        sign: +1 when the joint's coordinate is the extension (the body nested in the
            wheel), -1 when it is the compression (the wheel nested in the body).
        preloaded: the kind preloads the spring so that the corner rests at joint
            coordinate 0 (its ``rest``); the builder then sets that preload for a
            progressive spring too.
        kt, ct, mus: the parameters holding its tyre's stiffness (N/m) and damping
            (N.s/m) and its unsprung mass (kg).
        line: a linkage corner's spring line, its two sites (on the body, on the arm
            or strut): ``joint`` then names the spatial tendon between them, whose
            length is the extension coordinate, and a damper acts along it (its
            motion ratio the geometry's); empty: a joint corner.
    """

    prefix: str
    joint: str
    tyre: str
    ks: str
    cs: str
    static_load: Callable[[Mapping[str, float]], float]
    responses: Callable[[Any], tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]
    fields: tuple[str, str, str, str, str]
    index: int = 0
    sign: float = 1.0
    preloaded: bool = False
    kt: str = "kt"
    ct: str = "ct"
    mus: str = "mus"
    line: tuple[str, ...] = ()

    def quarter_car(self, p: Mapping[str, float]) -> dict[str, float]:
        """The corner's own quarter car (a decentralised controller's model): its
        spring ``ks`` and tyre ``kt``, ``ct``, its unsprung mass ``mus`` and as ``ms``
        the sprung mass its spring carries at rest (its static load / g), kg."""
        return {
            "ks": p[self.ks], "kt": p[self.kt], "ct": p[self.ct],
            "ms": self.static_load(p) / GRAVITY_MPS2, "mus": p[self.mus],
        }  # fmt: skip

    def joint_curve(self, curve: DamperCurve) -> DamperCurve:
        """The damper curve in the joint's coordinate: the joint force is minus it at
        the joint velocity (mirrored when the coordinate is the compression)."""
        if self.sign > 0:
            return curve
        return DamperCurve(-curve.velocity_mps[::-1], -curve.force_n[::-1])

    @property
    def velocity_sensor(self) -> str:
        """The ``jointvel`` sensor the builder adds on its suspension joint (a line
        corner's: ``tendonvel`` on its spring's line)."""
        return self.prefix + "susp_vel"

    @property
    def damper_sensor(self) -> str:
        """The ``tendonactfrc`` sensor the builder adds for a nonlinear damper: the sum
        of its segments' forces on its tendon (the joint's coordinate; minus the damper
        force)."""
        return self.prefix + "damper_force"

    @property
    def damper_tendon(self) -> str:
        """The fixed tendon (the joint, coefficient 1) a nonlinear damper acts through."""
        return self.prefix + "damper"

    @property
    def tyre_sensor(self) -> str:
        """The ``actuatorfrc`` sensor the builder adds on its tyre: the total tyre force
        at each sample time (the clamped one, for a lift-off tyre)."""
        return self.prefix + "tire_load"


@dataclass(frozen=True)
class CornerSpec:
    """A corner's chosen components (the scenario's ``vehicle:`` sections).

    Attributes:
        damper: ``linear`` (the joint damping, ``cs``), ``bilinear`` (its five
            parameters are design values) or ``table``.
        table: for ``table``, the dyno curve as read from its file (before the
            motion ratio): (velocities m/s, forces N), tuples so that the choice
            hashes.
        table_source: where the table came from (for messages).
        spring: ``linear``, ``progressive`` (``spring_k2``, ``spring_k3``) or ``table``.
        spring_table: for ``table``: force against compression from its unloaded
            length ((m, ...), (N, ...), from (0, 0)); it carries nothing beyond its
            free length and continues with its last slope.
        bump_stop, rebound_stop: whether each stop is fitted (its clearance and
            stiffness are design values).
        bump_table, rebound_table: a stop's force against its deflection beyond
            contact ((m, ...), (N, ...), from (0, 0)), an elastomer's curve, instead of
            a stiffness; None: a linear stop.
        lift_off: the tyre cannot pull.
    """

    damper: str = "linear"
    table: tuple[tuple[float, ...], tuple[float, ...]] | None = field(default=None, repr=False)
    table_source: str = ""
    spring: str = "linear"
    bump_stop: bool = False
    rebound_stop: bool = False
    lift_off: bool = False
    bump_table: tuple[tuple[float, ...], tuple[float, ...]] | None = field(default=None, repr=False)
    rebound_table: tuple[tuple[float, ...], tuple[float, ...]] | None = field(
        default=None, repr=False
    )
    spring_table: tuple[tuple[float, ...], tuple[float, ...]] | None = field(
        default=None, repr=False
    )

    @property
    def nonlinear(self) -> bool:
        return self != CornerSpec()


# parameter name (without the corner prefix) -> (unit, description)
COMPONENT_PARAMETERS: dict[str, tuple[str, str]] = {
    "bump_low": ("N.s/m", "damper bump (compression) slope below the knee"),
    "bump_high": ("N.s/m", "damper bump slope beyond the knee"),
    "rebound_low": ("N.s/m", "damper rebound (extension) slope below the knee"),
    "rebound_high": ("N.s/m", "damper rebound slope beyond the knee"),
    "knee": ("m/s", "damper knee velocity"),
    "motion_ratio": ("-", "damper velocity over wheel velocity (default 1)"),
    "spring_k2": ("N/m^2", "progressive spring: force term k2*d^2 (d = compression)"),
    "spring_k3": ("N/m^3", "progressive spring: force term k3*d^3"),
    "bump_stop_clearance": ("m", "compression from ride height before the bump stop"),
    "bump_stop_stiffness": ("N/m", "bump stop rate"),
    "rebound_stop_clearance": ("m", "extension from ride height before the rebound stop"),
    "rebound_stop_stiffness": ("N/m", "rebound stop rate"),
}
BILINEAR = ("bump_low", "bump_high", "rebound_low", "rebound_high", "knee")


def parameter_names(spec: CornerSpec) -> tuple[str, ...]:
    """The component parameters a corner with ``spec`` uses (without its prefix)."""
    names: list[str] = []
    if spec.damper == "bilinear":
        names += [*BILINEAR, "motion_ratio"]
    if spec.damper == "table":
        names.append("motion_ratio")
    if spec.spring == "progressive":
        names += ["spring_k2", "spring_k3"]
    for stop in ("bump", "rebound"):
        if getattr(spec, f"{stop}_stop"):
            names.append(f"{stop}_stop_clearance")
            if getattr(spec, f"{stop}_table") is None:
                names.append(f"{stop}_stop_stiffness")
    return tuple(names)


def corner_values(corner: Corner, values: Mapping[str, float]) -> dict[str, float]:
    """A design's parameters for one corner, prefix removed; ``ks``/``cs`` as ``ks``/
    ``cs`` whatever the kind calls them."""
    n = len(corner.prefix)
    out = {k[n:]: v for k, v in values.items() if k.startswith(corner.prefix)}
    out["ks"], out["cs"] = values[corner.ks], values[corner.cs]
    return out


def to_json(components: tuple[tuple[str, CornerSpec], ...]) -> str:
    """The components as JSON (a log's metadata)."""
    return json.dumps([[prefix, asdict(spec)] for prefix, spec in components])


def from_json(text: str) -> tuple[tuple[str, CornerSpec], ...]:
    """Components from :func:`to_json`."""
    out = []
    for prefix, fields in json.loads(text):
        for key in ("table", "bump_table", "rebound_table", "spring_table"):  # lists to tuples
            if fields.get(key) is not None:
                fields[key] = tuple(map(tuple, fields[key]))
        out.append((prefix, CornerSpec(**fields)))
    return tuple(out)
