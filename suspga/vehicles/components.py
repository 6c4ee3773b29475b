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
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass, field, replace
from functools import cached_property
from typing import Any

import numpy as np

from suspga.ride import statistics as st
from suspga.vehicles.base import GRAVITY_MPS2, Parameter, Plot, Signal

BAND_M = 1e3  # the far edge of a one-sided stop's dead band: never reached
DAMPER_KINDS = ("linear", "bilinear", "table")
SPRING_KINDS = ("linear", "progressive", "table")


@dataclass(frozen=True, eq=False)
class DamperCurve:
    """A damper's force against its velocity, piecewise linear, extended linearly
    beyond its end points.

    Attributes:
        velocity_mps: (n,) strictly increasing velocities with 0 among them, m/s
            (+ = extension).
        force_n: (n,) forces, N, with the sign of the velocity (0 at 0).
    """

    velocity_mps: np.ndarray
    force_n: np.ndarray

    def __eq__(self, other: object) -> bool:
        """Equal samples, bit for bit (arrays compared whole)."""
        if not isinstance(other, DamperCurve):
            return NotImplemented
        return np.array_equal(self.velocity_mps, other.velocity_mps) and np.array_equal(
            self.force_n, other.force_n
        )

    def __hash__(self) -> int:
        return hash((self.velocity_mps.tobytes(), self.force_n.tobytes()))

    def force(self, v: np.ndarray) -> np.ndarray:
        """Force (N) at velocities ``v`` (m/s, any shape)."""
        x, f = self.velocity_mps, self.force_n
        v = np.asarray(v, dtype=float)
        inner = np.interp(v, x, f)
        low = f[0] + (v - x[0]) * (f[1] - f[0]) / (x[1] - x[0])
        high = f[-1] + (v - x[-1]) * (f[-1] - f[-2]) / (x[-1] - x[-2])
        return np.where(v < x[0], low, np.where(v > x[-1], high, inner))

    def at_wheel(self, motion_ratio: float) -> DamperCurve:
        """The curve seen at the wheel for a damper moving ``motion_ratio`` times the
        wheel: v_damper = r v_wheel, F_wheel = r F_damper."""
        if motion_ratio == 1.0:
            return self
        return DamperCurve(self.velocity_mps / motion_ratio, self.force_n * motion_ratio)

    def terms(self) -> list[tuple[float, float, float, float]]:
        """The clamped affine actuators whose sum is the joint force -F(v): per segment
        (b0, b2, lo, hi) with force ``clip(b0 + b2*v, lo, hi)`` and b2 <= 0."""
        x, f = self.velocity_mps, self.force_n
        zero = int(np.flatnonzero(x == 0.0)[0])
        out = []
        for i in range(len(x) - 1):
            slope = (f[i + 1] - f[i]) / (x[i + 1] - x[i])  # >= 0 for a damper
            if i >= zero:  # extension side: 0 below x[i], saturating at x[i+1]
                lo = -np.inf if i == len(x) - 2 else -slope * (x[i + 1] - x[i])
                out.append((slope * x[i], -slope, lo, 0.0))
            else:  # compression side: 0 above x[i+1], saturating below x[i]
                hi = np.inf if i == 0 else slope * (x[i + 1] - x[i])
                out.append((slope * x[i + 1], -slope, 0.0, hi))
        return out


def bilinear(
    bump_low: float, bump_high: float, rebound_low: float, rebound_high: float, knee: float
) -> DamperCurve:
    """The asymmetric two-slope damper: |F| = c_low |v| up to the knee, c_low knee +
    c_high (|v| - knee) beyond, bump (compression) and rebound slopes apart (N.s/m;
    knee in m/s)."""
    v = np.array([-2 * knee, -knee, 0.0, knee, 2 * knee])
    f = np.array(
        [
            -(bump_low + bump_high) * knee,
            -bump_low * knee,
            0.0,
            rebound_low * knee,
            (rebound_low + rebound_high) * knee,
        ]
    )
    return DamperCurve(v, f)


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

    def joint_curve(self, curve: DamperCurve) -> DamperCurve:
        """The damper curve in the joint's coordinate: the joint force is minus it at
        the joint velocity (mirrored when the coordinate is the compression)."""
        if self.sign > 0:
            return curve
        return DamperCurve(-curve.velocity_mps[::-1], -curve.force_n[::-1])

    @property
    def velocity_sensor(self) -> str:
        """The ``jointvel`` sensor the builder adds on its suspension joint."""
        return self.prefix + "susp_vel"

    @property
    def damper_sensor(self) -> str:
        """The ``jointactfrc`` sensor the builder adds for a nonlinear damper: the sum
        of its segments' forces on the joint (minus the damper force)."""
        return self.prefix + "damper_force"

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


def stop_curve(table: tuple[tuple[float, ...], tuple[float, ...]]) -> DamperCurve:
    """An elastomer stop's table as a curve of its deflection beyond contact (m ->
    N), zero before contact (its first point is (0, 0)), continued with its last
    slope."""
    x, f = (np.array(a, dtype=float) for a in table)
    return DamperCurve(np.concatenate([[-1.0], x]), np.concatenate([[0.0], f]))


@dataclass(frozen=True)
class Fitted:
    """One corner with its components, for one design: the forces as functions
    (numpy), shared by the model writer, the metrics and the reference.

    Attributes:
        spec: the chosen components.
        values: the design's parameters for this corner (prefix removed).
    """

    spec: CornerSpec
    values: Mapping[str, float]

    def damper(self) -> DamperCurve | None:
        """The wheel-frame damper curve, or None for the linear damper."""
        return self._curve

    @cached_property
    def _curve(self) -> DamperCurve | None:
        v = self.values
        if self.spec.damper == "bilinear":
            curve = bilinear(*(v[k] for k in BILINEAR))
        elif self.spec.damper == "table":
            curve = DamperCurve(*(np.array(a, dtype=float) for a in self.spec.table))
        else:
            return None
        return curve.at_wheel(v.get("motion_ratio", 1.0))

    def damper_force(self, velocity_mps: np.ndarray) -> np.ndarray:
        """Damper force (N, + = resisting extension) at suspension velocities."""
        curve = self.damper()
        if curve is None:
            return self.values["cs"] * np.asarray(velocity_mps)
        return curve.force(velocity_mps)

    def spring_force(self, compression_m: np.ndarray) -> np.ndarray:
        """Spring force (N, + = pushing the body up) at compressions from its unloaded
        length."""
        d = np.asarray(compression_m)
        if self.spec.spring == "table":
            return np.where(d > 0.0, stop_curve(self.spec.spring_table).force(d), 0.0)
        f = self.values["ks"] * d
        if self.spec.spring == "progressive":
            f = f + self.values["spring_k2"] * d**2 + self.values["spring_k3"] * d**3
        return f

    def static_compression(self, load_n: float) -> float:
        """The spring's compression (m) under its static load."""
        if self.spec.spring == "table":
            x, f = (np.array(a, dtype=float) for a in self.spec.spring_table)
            if load_n <= f[-1]:
                return float(np.interp(load_n, f, x))
            return float(x[-1] + (load_n - f[-1]) * (x[-1] - x[-2]) / (f[-1] - f[-2]))
        ks = self.values["ks"]
        if self.spec.spring == "linear":
            return load_n / ks
        k2, k3 = self.values["spring_k2"], self.values["spring_k3"]
        roots = np.roots([k3, k2, ks, -load_n] if k3 else [k2, ks, -load_n])
        real = sorted(r.real for r in roots if abs(r.imag) < 1e-9 * abs(r) and r.real > 0)
        if not real:
            raise ValueError("the progressive spring carries no static load")
        return float(real[0])

    def max_damping(self) -> float:
        """The steepest slope of its damper curve, N.s/m (``cs`` when linear)."""
        curve = self.damper()
        if curve is None:
            return self.values["cs"]
        return float(np.max(np.diff(curve.force_n) / np.diff(curve.velocity_mps)))

    def stop_rate(self) -> float:
        """The stiffer engaged stop's rate, N/m (0 without stops; a table's steepest
        slope): what a stop adds to the spring once it touches."""
        rates = []
        for stop in ("bump", "rebound"):
            if not getattr(self.spec, f"{stop}_stop"):
                continue
            table = getattr(self.spec, f"{stop}_table")
            if table is None:
                rates.append(self.values[f"{stop}_stop_stiffness"])
            else:
                c = stop_curve(table)
                rates.append(float(np.max(np.diff(c.force_n) / np.diff(c.velocity_mps))))
        return max(rates, default=0.0)

    def stop_law(self, stop: str, deflection_m: np.ndarray) -> np.ndarray:
        """A fitted stop's force (N, >= 0) at deflections beyond contact (m, >= 0)."""
        table = getattr(self.spec, f"{stop}_table")
        d = np.asarray(deflection_m, dtype=float)
        if table is None:
            return self.values[f"{stop}_stop_stiffness"] * d
        return np.where(d > 0.0, stop_curve(table).force(d), 0.0)

    def stop_force(self, travel_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(bump, rebound) stop forces (N, >= 0, magnitudes) at travels from ride
        height (m, + = extension)."""
        t = np.asarray(travel_m)
        v = self.values
        bump = np.zeros_like(t, dtype=float)
        rebound = np.zeros_like(t, dtype=float)
        if self.spec.bump_stop:
            bump = self.stop_law("bump", np.maximum(-v["bump_stop_clearance"] - t, 0.0))
        if self.spec.rebound_stop:
            rebound = self.stop_law("rebound", np.maximum(t - v["rebound_stop_clearance"], 0.0))
        return bump, rebound

    def spring_rate(self, compression_m: float) -> float:
        """The tabulated spring's rate (N/m) at a compression: its segment's slope."""
        curve = stop_curve(self.spec.spring_table)
        x = curve.velocity_mps
        i = int(np.clip(np.searchsorted(x, compression_m, side="right") - 1, 0, len(x) - 2))
        return float((curve.force_n[i + 1] - curve.force_n[i]) / (x[i + 1] - x[i]))

    def spring_terms(self, ref: float, sign: float) -> list[tuple[float, ...]]:
        """A tabulated spring as clamped affine actuators on its joint: (b0, b1, lo,
        hi) per segment, force ``clip(b0 + b1 q, lo, hi)`` at joint coordinate q, for a
        joint whose unloaded length is at q = ``ref`` and whose extension is ``sign``
        q: the joint force is sign S(d), d = sign (ref - q)."""
        x, f = (np.array(a, dtype=float) for a in self.spec.spring_table)
        # H(u) = -sign S(-sign u), u = q - ref: rising through 0 at the free length,
        # flat beyond it (the spring unseated)
        if sign > 0:
            u, h = np.concatenate([-x[::-1], [1.0]]), np.concatenate([-f[::-1], [0.0]])
        else:
            u, h = np.concatenate([[-1.0], x]), np.concatenate([[0.0], f])
        return [(b0 - b2 * ref, b2, lo, hi) for b0, b2, lo, hi in DamperCurve(u, h).terms()]

    def stop_terms(self, stop: str, ride: float, sign: float) -> list[tuple[float, ...]]:
        """A tabulated stop as clamped affine actuators on its joint: per segment
        (b0, b1, lo, hi), force ``clip(b0 + b1 q, lo, hi)`` at joint coordinate q,
        for a corner whose extension is ``sign`` q and is ``ride`` at ride height."""
        c = self.values[f"{stop}_stop_clearance"]
        curve = stop_curve(getattr(self.spec, f"{stop}_table"))
        if stop == "bump":  # engaged below x = 0, x = e - ride + c; pushes +e
            x, h = -curve.velocity_mps[::-1], -curve.force_n[::-1]
            offset = c - ride
        else:  # engaged above x = 0, x = e - ride - c; pushes -e
            x, h = curve.velocity_mps, curve.force_n
            offset = -c - ride
        out = []
        for b0, b2, lo, hi in DamperCurve(x, h).terms():
            # the force along e is clip(b0 + b2 x); along q it is sign times that
            low, high = sorted((sign * lo, sign * hi))
            out.append((sign * (b0 + b2 * offset), b2, low, high))
        return out


def corner_values(corner: Corner, values: Mapping[str, float]) -> dict[str, float]:
    """A design's parameters for one corner, prefix removed; ``ks``/``cs`` as ``ks``/
    ``cs`` whatever the kind calls them."""
    n = len(corner.prefix)
    out = {k[n:]: v for k, v in values.items() if k.startswith(corner.prefix)}
    out["ks"], out["cs"] = values[corner.ks], values[corner.cs]
    return out


def sensor_fields(readout: Any, corners: Sequence[Corner]) -> dict[str, np.ndarray | None]:
    """The responses fields a kind's corners fill from the sensors the builder adds,
    (n, nstep) each, None where a corner has none (a linear one): the extension rate
    is ``sign`` times the joint's velocity, the damper force (+ = resisting
    extension) minus ``sign`` times the joint's actuator force, the tyre's total
    force its actuator's."""
    out: dict[str, np.ndarray | None] = {}
    has = readout.slices
    for c in corners:
        velocity, tyre, damper = c.fields[:3]
        out[velocity] = (
            c.sign * readout.value(c.velocity_sensor) if c.velocity_sensor in has else None
        )
        out[tyre] = readout.value(c.tyre_sensor) if c.tyre_sensor in has else None
        out[damper] = -c.sign * readout.value(c.damper_sensor) if c.damper_sensor in has else None
    return out


def preload_springs(
    model: Any, prefix: str, corners: Sequence[Corner], values: Mapping[str, float]
) -> None:
    """Sets each corner's spring reference length (``qpos_spring``) so that at joint
    coordinate 0 it carries its static load (``Corner.static_load(values)``, scaled to
    the model's gravity): a preloaded kind's design ride height (its ``rest``). A joint
    without stiffness is left alone."""
    scale = -float(model.opt.gravity[2]) / GRAVITY_MPS2
    for corner in corners:
        j = model.joint(prefix + corner.joint)
        stiffness = float(model.jnt_stiffness[j.id])
        if stiffness > 0:
            # the joint's force -k (q - ref) is k ref at q = 0: the load along the
            # extension, so ref = sign * load / k (sign -1: it pushes the wheel down)
            load = corner.static_load(values) * scale
            model.qpos_spring[int(j.qposadr[0])] = corner.sign * load / stiffness


def static_weight(mass: str) -> Callable[[Mapping[str, float]], float]:
    """A static load function: the weight of one mass parameter (N)."""
    return lambda values: values[mass] * GRAVITY_MPS2


def _names(corner: Corner, prefix: str) -> dict[str, str]:
    """The MJCF element names a corner's components add (``prefix``: the copy's)."""
    base = prefix + corner.prefix
    return {
        "damper": base + "damper_",
        "bump_stop": base + "bump_stop",
        "rebound_stop": base + "rebound_stop",
        "bump_table": base + "bump_stop_",
        "rebound_table": base + "rebound_stop_",
        "spring_table": base + "spring_",
    }


def add_to_spec(spec: Any, corner: Corner, chosen: CornerSpec, values: Mapping[str, float]) -> None:
    """Adds a corner's components to an ``MjSpec`` (before compiling), with the values
    of ``values`` (the scenario's design)."""
    import mujoco  # only the simulator builds models; this module stays numpy-only

    names = _names(corner, "")
    fitted = Fitted(chosen, corner_values(corner, values))
    curve = fitted.damper()
    if curve is not None:
        for i, (b0, b2, lo, hi) in enumerate(corner.joint_curve(curve).terms()):
            act = spec.add_actuator(
                name=f"{names['damper']}{i}", target=corner.joint, trntype=mujoco.mjtTrn.mjTRN_JOINT
            )
            act.gaintype = mujoco.mjtGain.mjGAIN_FIXED
            act.gainprm[0] = 0.0
            act.biastype = mujoco.mjtBias.mjBIAS_AFFINE
            act.biasprm[:3] = [b0, 0.0, b2]
            act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
            act.forcerange = [lo, hi]
            act.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE
        spec.joint(corner.joint).damping[0] = 0.0
    for stop in ("bump", "rebound"):
        if not getattr(chosen, f"{stop}_stop"):
            continue
        if getattr(chosen, f"{stop}_table") is None:
            tendon = spec.add_tendon(name=names[f"{stop}_stop"])
            tendon.wrap_joint(corner.joint, corner.sign)  # its length: the extension
            tendon.springlength = [-BAND_M, BAND_M]  # placed per design (:func:`write`)
            continue
        ride = _ride(corner, fitted, values, None)
        for i, term in enumerate(fitted.stop_terms(stop, ride, corner.sign)):
            _position_actuator(mujoco, spec, f"{names[f'{stop}_table']}{i}", corner.joint, term)
    if chosen.spring == "table":
        ref = corner.sign * fitted.static_compression(corner.static_load(values))
        ref = ref if corner.preloaded else 0.0
        for i, (b0, b1, lo, hi) in enumerate(fitted.spring_terms(ref, corner.sign)):
            _position_actuator(mujoco, spec, f"{names['spring_table']}{i}", corner.joint,
                               (b0, b1, lo, hi))  # fmt: skip
        spec.joint(corner.joint).stiffness[0] = 0.0
    if chosen.lift_off:
        tyre = spec.actuator(corner.tyre)
        tyre.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        tyre.forcerange = [0.0, np.inf]


def _position_actuator(
    mujoco: Any, spec: Any, name: str, joint: str, term: tuple[float, ...]
) -> None:
    """A clamped affine actuator on a joint's position: clip(b0 + b1 q, lo, hi)."""
    b0, b1, lo, hi = term
    act = spec.add_actuator(name=name, target=joint, trntype=mujoco.mjtTrn.mjTRN_JOINT)
    act.gaintype = mujoco.mjtGain.mjGAIN_FIXED
    act.gainprm[0] = 0.0
    act.biastype = mujoco.mjtBias.mjBIAS_AFFINE
    act.biasprm[:3] = [b0, b1, 0.0]
    act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
    act.forcerange = [lo, hi]
    act.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE


def write(
    model: Any, corner: Corner, chosen: CornerSpec, values: Mapping[str, float], prefix: str = ""
) -> None:
    """Writes one design's component values into a compiled model (the copy named by
    ``prefix``), in place: damper segments, spring polynomial, stop bands around the
    static ride height and stop rates."""
    names = _names(corner, prefix)
    fitted = Fitted(chosen, corner_values(corner, values))
    joint = model.joint(prefix + corner.joint)
    curve = fitted.damper()
    if curve is not None:
        model.dof_damping[int(joint.dofadr[0])] = 0.0
        for i, (b0, b2, lo, hi) in enumerate(corner.joint_curve(curve).terms()):
            a = model.actuator(f"{names['damper']}{i}").id
            model.actuator_biasprm[a, :3] = [b0, 0.0, b2]
            model.actuator_forcerange[a] = [lo, hi]
    qadr = int(joint.qposadr[0])
    if chosen.spring == "progressive":
        # MuJoCo: force = -(k1 x + p0 x^2 + p1 x^3), x = q - ref = -sign * compression
        model.jnt_stiffnesspoly[joint.id] = [
            -corner.sign * fitted.values["spring_k2"],
            fitted.values["spring_k3"],
        ]
        if corner.preloaded:  # rest at q = 0 under the static load: ref = sign * d_s
            load = corner.static_load(values)
            model.qpos_spring[qadr] = corner.sign * fitted.static_compression(load)
    if chosen.spring == "table":  # the actuators are the spring: no joint stiffness
        model.jnt_stiffness[joint.id] = 0.0
        ref = 0.0
        if corner.preloaded:  # rest at q = 0: the free length at sign * d_s
            ref = corner.sign * fitted.static_compression(corner.static_load(values))
        model.qpos_spring[qadr] = ref
        for i, (b0, b1, lo, hi) in enumerate(fitted.spring_terms(ref, corner.sign)):
            a = model.actuator(f"{names['spring_table']}{i}").id
            model.actuator_biasprm[a, :3] = [b0, b1, 0.0]
            model.actuator_forcerange[a] = [lo, hi]
    if chosen.bump_stop or chosen.rebound_stop:
        ride = _ride(corner, fitted, values, float(model.qpos_spring[qadr]))
        v = fitted.values
        for stop in ("bump", "rebound"):
            if getattr(chosen, f"{stop}_stop") and getattr(chosen, f"{stop}_table") is not None:
                for i, (b0, b1, lo, hi) in enumerate(fitted.stop_terms(stop, ride, corner.sign)):
                    a = model.actuator(f"{names[f'{stop}_table']}{i}").id
                    model.actuator_biasprm[a, :3] = [b0, b1, 0.0]
                    model.actuator_forcerange[a] = [lo, hi]
        if chosen.bump_stop and chosen.bump_table is None:
            t = model.tendon(names["bump_stop"]).id
            model.tendon_lengthspring[t] = [ride - v["bump_stop_clearance"], BAND_M]
            model.tendon_stiffness[t] = v["bump_stop_stiffness"]
        if chosen.rebound_stop and chosen.rebound_table is None:
            t = model.tendon(names["rebound_stop"]).id
            model.tendon_lengthspring[t] = [-BAND_M, ride + v["rebound_stop_clearance"]]
            model.tendon_stiffness[t] = v["rebound_stop_stiffness"]


def _ride(corner: Corner, fitted: Fitted, values: Mapping[str, float], ref: float | None) -> float:
    """The extension coordinate (sign times the joint's) at ride height, for a spring
    reference ``ref`` (None: the model's default, 0)."""
    if corner.preloaded:
        return 0.0
    d_s = fitted.static_compression(corner.static_load(values))
    return corner.sign * (ref or 0.0) - d_s


def verify(model: Any, corner: Corner, chosen: CornerSpec, values: Mapping[str, float]) -> None:
    """Compares every component coefficient the compiler produced with the value
    written into the spec.

    Raises:
        ValueError: naming the element whose compiled value differs (the compiler
            rewrote it: e.g. a positive velocity bias read as a damping ratio).
    """
    curve = Fitted(chosen, corner_values(corner, values)).damper()
    if curve is None:
        return
    for i, (b0, b2, lo, hi) in enumerate(corner.joint_curve(curve).terms()):
        name = f"{_names(corner, '')['damper']}{i}"
        a = model.actuator(name).id
        got = [*model.actuator_biasprm[a, :3], *model.actuator_forcerange[a]]
        if not np.array_equal(got, [b0, 0.0, b2, lo, hi]):
            raise ValueError(
                f"the compiler rewrote damper actuator {name}: wrote bias {[b0, 0.0, b2]} and "
                f"range {[lo, hi]}, compiled {got[:3]} and {got[3:]}"
            )


AIRBORNE_RATIO = 1e-6  # a tyre force below this share of its static load is none
# metric (without the corner prefix) -> unit
METRICS: dict[str, str] = {
    "min_tire_load_ratio": "-",
    "airborne_time_s": "s",
    "longest_airborne_s": "s",
    "bump_stop_time_s": "s",
    "rebound_stop_time_s": "s",
    "max_bump_stop_force": "N",
    "max_rebound_stop_force": "N",
    "max_abs_damper_force": "N",
    "max_abs_damper_velocity": "m/s",
}


def longest_run(mask: np.ndarray) -> np.ndarray:
    """The longest run of consecutive True samples per row of ``mask`` (n, nstep), (n,)."""
    out = np.zeros(len(mask), dtype=int)
    for i, row in enumerate(mask):
        if row.any():
            edges = np.diff(np.concatenate(([0], row.astype(np.int8), [0])))
            out[i] = int(np.max(np.flatnonzero(edges == -1) - np.flatnonzero(edges == 1)))
    return out


def corner_metrics(
    corner: Corner,
    chosen: CornerSpec,
    responses: Any,
    params: Sequence[Mapping[str, float]],
) -> dict[str, np.ndarray]:
    """A corner's road-holding, stop and damper metrics, (n,) each (names prefixed
    with the corner's): the minimum total tyre force over the static load; the time
    with the tyre off the road (force below :data:`AIRBORNE_RATIO` of static) and its
    longest interval; each stop's engaged time and peak force; the damper's peak
    force and velocity. Times count samples times dt."""
    travel, velocity, tyre, static = corner.responses(responses)
    dt = responses.timestep_s
    off = tyre <= AIRBORNE_RATIO * static[:, None]
    out = {
        "min_tire_load_ratio": np.min(tyre, axis=1) / static,
        "airborne_time_s": off.sum(axis=1) * dt,
        "longest_airborne_s": longest_run(off) * dt,
    }
    bump, rebound, damper = [], [], []
    for i, p in enumerate(params):
        fitted = Fitted(chosen, corner_values(corner, p))
        b, r = fitted.stop_force(travel[i])
        bump.append((np.count_nonzero(b > 0) * dt, np.max(b)))
        rebound.append((np.count_nonzero(r > 0) * dt, np.max(r)))
        damper.append(np.max(np.abs(fitted.damper_force(velocity[i]))))
    out["bump_stop_time_s"], out["max_bump_stop_force"] = np.array(bump).T
    out["rebound_stop_time_s"], out["max_rebound_stop_force"] = np.array(rebound).T
    out["max_abs_damper_force"] = np.array(damper)
    out["max_abs_damper_velocity"] = np.max(np.abs(velocity), axis=1)
    return {corner.prefix + k: v for k, v in out.items()}


_COMPOSED: dict[tuple[str, tuple], Any] = {}


def compose(kind: Any, components: tuple[tuple[str, CornerSpec], ...]) -> Any:
    """The kind with a scenario's nonlinear components: their parameters (usable as
    genes), the sensors the builder adds, the component metrics beside the kind's own,
    their signals and plots (total tyre force; the damper's force against its velocity,
    the dyno view) and a replay that marks a wheel off the road and a stop engaged. No
    components: the kind itself. One object per choice (kept)."""
    chosen = {prefix: spec for prefix, spec in components if spec.nonlinear}
    if not chosen:
        return kind
    key = (kind.name, tuple(sorted(chosen.items())))
    if key not in _COMPOSED:
        _COMPOSED[key] = _compose(kind, chosen)
    return _COMPOSED[key]


def _compose(kind: Any, chosen: dict[str, CornerSpec]) -> Any:
    corners = [c for c in kind.corners if c.prefix in chosen]
    parameters = dict(kind.parameters)
    metrics = dict(kind.metrics)
    sensors = list(kind.sensors)
    signals, plots = list(kind.signals), list(kind.plots)
    for corner in corners:
        spec = chosen[corner.prefix]
        for name in parameter_names(spec):
            unit, description = COMPONENT_PARAMETERS[name]
            key = corner.prefix + name
            # a clearance or a progressive term may be 0 (the loader refuses < 0)
            signed = name.endswith("_clearance") or name.startswith("spring_k")
            parameters[key] = Parameter(key, key, unit, description, None, signed=signed)
        metrics.update({corner.prefix + k: u for k, u in METRICS.items()})
        sensors += [corner.velocity_sensor, corner.tyre_sensor]
        velocity, tyre, damper, spring, stop = corner.fields
        where = corner.prefix.rstrip("_").replace("_", " ")
        where = f"{where} " if where else ""
        signals += [
            Signal(corner.prefix + "susp_vel", velocity, "m/s", f"{where}suspension velocity"),
            Signal(corner.prefix + "tire_load", tyre, "N", f"{where}total tyre force"),
        ]
        plots.append(
            Plot(corner.prefix + "tire_load", _sentence(f"{where}total tyre force (N)"),
                 (corner.prefix + "tire_load",))
        )  # fmt: skip
        signals.append(Signal(corner.prefix + "spring_force", spring, "N", f"{where}spring force"))
        forces = [corner.prefix + "spring_force"]
        if spec.bump_stop or spec.rebound_stop:
            signals.append(
                Signal(corner.prefix + "stop_force", stop, "N", f"{where}stop force (+ = up)")
            )
            forces.append(corner.prefix + "stop_force")
        plots.append(
            Plot(
                corner.prefix + "spring_stop_force",
                _sentence(f"{where}spring and stop forces on the body (N)"),
                tuple(forces),
            )
        )
        if spec.damper != "linear":
            sensors.append(corner.damper_sensor)
            signals.append(
                Signal(corner.prefix + "damper_force", damper, "N", f"{where}damper force")
            )
            plots.append(
                Plot(
                    corner.prefix + "dyno",
                    _sentence(f"{where}damper force (N) against its velocity (m/s)"),
                    (corner.prefix + "damper_force",),
                    x=corner.prefix + "susp_vel",
                )
            )
    base_metrics, base_rig = kind.ride_metrics, kind.rig

    def ride_metrics(responses: Any, params: Sequence[Mapping[str, float]], **kw: Any) -> dict:
        out = base_metrics(responses, params, **kw)
        for corner in corners:
            out.update(corner_metrics(corner, chosen[corner.prefix], responses, params))
        return st.blank_failed(out, responses.failure)

    def rig(responses: Any, index: int, params: Mapping[str, float], x_m: np.ndarray) -> Any:
        drawn = base_rig(responses, index, params, x_m)
        springs, airborne = list(drawn.springs), dict(drawn.airborne)
        for corner in corners:
            travel, _, tyre, static = corner.responses(responses)
            fitted = Fitted(chosen[corner.prefix], corner_values(corner, params))
            bump, rebound = fitted.stop_force(travel[index])
            s = springs[corner.index]
            springs[corner.index] = replace(s, engaged=(bump > 0) | (rebound > 0))
            wheel = drawn.wheels[corner.index][0]
            airborne[wheel] = tyre[index] <= AIRBORNE_RATIO * static[index]
        return replace(drawn, springs=tuple(springs), airborne=airborne)

    def derive(responses: Any, params: Sequence[Mapping[str, float]]) -> Any:
        """Each corner's spring force (N, + = up on the body, the static load
        included) and its stops' (bump minus rebound), from its travel."""
        changes = {}
        for corner in corners:
            travel = corner.responses(responses)[0]
            springs, stops = [], []
            for i, p in enumerate(params):
                fitted = Fitted(chosen[corner.prefix], corner_values(corner, p))
                d_s = fitted.static_compression(corner.static_load(p))
                springs.append(fitted.spring_force(d_s - travel[i]))
                bump, rebound = fitted.stop_force(travel[i])
                stops.append(bump - rebound)
            changes[corner.fields[3]] = np.array(springs)
            changes[corner.fields[4]] = np.array(stops)
        return replace(responses, **changes)

    return replace(
        kind,
        parameters=parameters,
        metrics=metrics,
        sensors=tuple(sensors),
        ride_metrics=ride_metrics,
        derive=derive,
        signals=tuple(signals),
        plots=tuple(plots),
        rig=rig,
        components=tuple(sorted(chosen.items())),
    )


def _sentence(text: str) -> str:
    return text[:1].upper() + text[1:]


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
