"""A corner's components in MuJoCo: the elements added to the MjSpec before compiling
(damper actuators, stop tendons, sensors, a one-sided tyre), the per-design values
written by name after compiling, and the check that the compiler kept them."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from suspga.vehicles.base import GRAVITY_MPS2
from suspga.vehicles.components.corner import Corner, CornerSpec, corner_values
from suspga.vehicles.components.curves import BAND_M
from suspga.vehicles.components.laws import Fitted


def sensor_fields(readout: Any, corners: Sequence[Corner]) -> dict[str, np.ndarray | None]:
    """The responses fields a kind's corners fill from the sensors the builder adds,
    (n, nstep) each, None where a corner has none (a linear one): the extension rate
    is ``sign`` times the joint's velocity, the damper force (+ = resisting
    extension) minus ``sign`` times the force on the damper's own tendon, the tyre's
    total force its actuator's."""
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
        # the segments act through a tendon of their own (the joint, coefficient 1: the
        # same force and velocity), so that a sensor reads the damper's force alone; on
        # the joint it would add the stops' and spring's actuators and, where the wheel
        # hangs from the body, the tyre's force carried through the suspension
        tendon = spec.add_tendon(name=corner.damper_tendon)
        if corner.line:  # along the spring's line, as long as it
            for site in corner.line:
                tendon.wrap_site(site)
        else:
            tendon.wrap_joint(corner.joint, 1.0)
        for i, (b0, b2, lo, hi) in enumerate(corner.joint_curve(curve).terms()):
            act = spec.add_actuator(
                name=f"{names['damper']}{i}",
                target=corner.damper_tendon,
                trntype=mujoco.mjtTrn.mjTRN_TENDON,
            )
            act.gaintype = mujoco.mjtGain.mjGAIN_FIXED
            act.gainprm[0] = 0.0
            act.biastype = mujoco.mjtBias.mjBIAS_AFFINE
            act.biasprm[:3] = [b0, 0.0, b2]
            act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
            act.forcerange = [lo, hi]
            act.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE
        if corner.line:
            spec.tendon(corner.joint).damping[0] = 0.0
        else:
            spec.joint(corner.joint).damping[0] = 0.0
    for stop in ("bump", "rebound"):
        if not getattr(chosen, f"{stop}_stop"):
            continue
        if getattr(chosen, f"{stop}_table") is None:
            tendon = spec.add_tendon(name=names[f"{stop}_stop"])
            if corner.line:  # its length: the spring line's
                for site in corner.line:
                    tendon.wrap_site(site)
            else:
                tendon.wrap_joint(corner.joint, corner.sign)  # its length: the extension
            tendon.springlength = [-BAND_M, BAND_M]  # placed per design (:func:`write`)
            continue
        ride = _ride(corner, fitted, values, None) if not corner.line else 0.0
        for i, term in enumerate(fitted.stop_terms(stop, ride, corner.sign)):
            # a line's: on the spring's tendon, its terms placed per design (:func:`write`)
            _position_actuator(mujoco, spec, f"{names[f'{stop}_table']}{i}", corner.joint, term,
                               tendon=bool(corner.line))  # fmt: skip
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
    mujoco: Any, spec: Any, name: str, joint: str, term: tuple[float, ...], *, tendon: bool = False
) -> None:
    """A clamped affine actuator on a joint's position (``tendon``: a tendon's length):
    clip(b0 + b1 q, lo, hi)."""
    b0, b1, lo, hi = term
    trn = mujoco.mjtTrn.mjTRN_TENDON if tendon else mujoco.mjtTrn.mjTRN_JOINT
    act = spec.add_actuator(name=name, target=joint, trntype=trn)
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
    curve = fitted.damper()
    if curve is not None:
        for i, (b0, b2, lo, hi) in enumerate(corner.joint_curve(curve).terms()):
            a = model.actuator(f"{names['damper']}{i}").id
            model.actuator_biasprm[a, :3] = [b0, 0.0, b2]
            model.actuator_forcerange[a] = [lo, hi]
    if corner.line:  # a damper, linear stops and the tyre (``config.components``)
        if curve is not None:
            model.tendon_damping[model.tendon(prefix + corner.joint).id] = 0.0
        if chosen.bump_stop or chosen.rebound_stop:
            _line_stops(model, corner, fitted, prefix)
        return
    joint = model.joint(prefix + corner.joint)
    if curve is not None:
        model.dof_damping[int(joint.dofadr[0])] = 0.0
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
        _place_stops(model, names, fitted, ride, corner.sign)


def _line_stops(model: Any, corner: Corner, fitted: Fitted, prefix: str) -> None:
    """A linkage corner's stops along the spring's line (:func:`_place_stops`, the
    line's length its coordinate), engaged the clearance (m along the line) from its
    length at the design position (the corner's rest, ``linkage.ride.rest``)."""
    import mujoco

    data = mujoco.MjData(model)
    mujoco.mj_fwdPosition(model, data)  # at qpos0, the design position
    ride = float(data.ten_length[model.tendon(prefix + corner.joint).id])
    _place_stops(model, _names(corner, prefix), fitted, ride, 1.0)


def _place_stops(
    model: Any, names: Mapping[str, str], fitted: Fitted, ride: float, sign: float
) -> None:
    """Places a corner's stops around ``ride``, the extension coordinate at ride height
    (its joint's or line's, ``sign`` times it): a tabulated stop's clamped affine
    actuators, a linear stop's spring on a tendon with a dead band."""
    chosen, v = fitted.spec, fitted.values
    for stop in ("bump", "rebound"):
        if getattr(chosen, f"{stop}_stop") and getattr(chosen, f"{stop}_table") is not None:
            for i, (b0, b1, lo, hi) in enumerate(fitted.stop_terms(stop, ride, sign)):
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
