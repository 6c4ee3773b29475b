"""The one model builder: a scenario's MJCF compiled with its simulation options and
parameter values, and the named parameter writes that turn it into each design.

Everything that compiles MuJoCo goes through here: the evaluator's base model, the
scenario loader's MJCF check and the model attached to a run log (whose XML
reproduces the run: timestep, integrator and every written value, to the bit).
"""

from __future__ import annotations

import threading
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from pathlib import Path

import mujoco
import numpy as np

from suspga.config.scenario import Scenario
from suspga.control import compose as control
from suspga.errors import InputError
from suspga.linkage import ride
from suspga.vehicles import components
from suspga.vehicles.base import Kind

INTEGRATORS = {
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
    "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
    "euler": mujoco.mjtIntegrator.mjINT_EULER,
    "rk4": mujoco.mjtIntegrator.mjINT_RK4,
}


def build_model(
    scen: Scenario, design: Mapping[str, float] | None = None, *, spec: bool = False
) -> mujoco.MjModel | tuple[mujoco.MjModel, mujoco.MjSpec]:
    """Compiles the scenario's MJCF with its timestep, integrator and parameter values.

    Args:
        scen: the scenario (its MJCF text travels inside it).
        design: gene values written over the scenario's (``Scenario.parameters``).
        spec: also return the ``MjSpec`` the model was compiled from.

    Returns:
        The compiled model (and its spec).

    Raises:
        InputError: the MJCF does not compile (``vehicle.model``).
    """
    try:
        model_spec = vehicle_spec(scen)
        model = model_spec.compile()
    except ValueError as exc:
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else "does not compile"
        raise InputError(
            f"MJCF {scen.model_path.name}: {first}"[:300], file=scen.source, key="vehicle.model"
        ) from None
    model.opt.timestep = scen.simulation.timestep_s
    model.opt.integrator = INTEGRATORS[scen.simulation.integrator]
    try:
        scen.kind.check(model)
    except KeyError as exc:
        raise InputError(
            f"MJCF {scen.model_path.name} lacks the named element {exc}",
            file=scen.source,
            key="vehicle.model",
        ) from None
    for corner, chosen in scen.kind.fitted():
        try:
            components.verify(model, corner, chosen, scen.parameters())
        except ValueError as exc:
            raise InputError(str(exc), file=scen.source, key="vehicle.damper") from None
    write_parameters(model, scen.kind, scen.parameters(design))
    return (model, model_spec) if spec else model


def vehicle_spec(scen: Scenario) -> mujoco.MjSpec:
    """The scenario's MJCF as a spec, with its linkage corner built from its hardpoints
    (``linkage.ride.attach``), its nonlinear components added
    (``vehicles.components``: damper actuators, stop tendons, the tyre's force
    range) and, on each such corner, sensors of its suspension's velocity and its
    tyre's force; a scenario without components gets its MJCF as written. Its assets
    (meshes, textures) resolve against the MJCF's own folder, as MuJoCo's own loader
    does for a file."""
    model_spec = mujoco.MjSpec.from_string(scen.mjcf_xml)
    model_spec.modelfiledir = str(Path(scen.model_path).parent)
    if scen.hardpoints is not None:
        for prefix in scen.kind.corner_mounts:  # the right corners the file's mirror
            h = scen.hardpoints.mirrored() if prefix in scen.kind.mirrored else scen.hardpoints
            ride.attach(model_spec, h, prefix)
    for corner, chosen in scen.kind.fitted():
        components.add_to_spec(model_spec, corner, chosen, scen.parameters())
        along = corner.line  # a linkage corner's spring line, a tendon
        model_spec.add_sensor(
            name=corner.velocity_sensor,
            type=mujoco.mjtSensor.mjSENS_TENDONVEL if along else mujoco.mjtSensor.mjSENS_JOINTVEL,
            objtype=mujoco.mjtObj.mjOBJ_TENDON if along else mujoco.mjtObj.mjOBJ_JOINT,
            objname=corner.joint,
        )
        if chosen.damper != "linear":
            model_spec.add_sensor(  # the damper's own tendon: its segments only
                name=corner.damper_sensor,
                type=mujoco.mjtSensor.mjSENS_TENDONACTFRC,
                objtype=mujoco.mjtObj.mjOBJ_TENDON,
                objname=corner.damper_tendon,
            )
        model_spec.add_sensor(
            name=corner.tyre_sensor,
            type=mujoco.mjtSensor.mjSENS_ACTUATORFRC,
            objtype=mujoco.mjtObj.mjOBJ_ACTUATOR,
            objname=corner.tyre,
        )
    for prefix, chosen in scen.kind.controls:
        corner = next(c for c in scen.kind.corners if c.prefix == prefix)
        control.add_to_spec(model_spec, corner, prefix, chosen, scen.parameters())
    return model_spec


def check_model(scen: Scenario) -> None:
    """The scenario's MJCF compiles and has every element and sensor its kind addresses
    (the builder checks both), and with the scenario's values every body's inertia is a
    rigid body's (MuJoCo's writer refuses the model of the run's log otherwise).

    Raises:
        InputError: naming the scenario file, ``vehicle.model`` (or the inertia's key)
            and the problem.
    """
    _check_inertias(scen, build_model(scen))


INERTIA_KEYS = {0: "roll_inertia", 1: "pitch_inertia"}  # a body's diagonal: x, y (z: yaw)


def _check_inertias(scen: Scenario, model: mujoco.MjModel) -> None:
    """Each body's principal inertias (kg.m^2) at most the sum of the other two."""
    keys = {p.key for p in scen.kind.parameters.values()}
    for b in range(1, model.nbody):
        d = model.body_inertia[b]
        for i in range(3):
            if d[i] > (d[(i + 1) % 3] + d[(i + 2) % 3]) * (1 + 1e-9):
                key = INERTIA_KEYS.get(i, "")
                key = key if key in keys else "model"
                raise InputError(
                    f"body {model.body(b).name}'s inertia (roll, pitch, yaw) "
                    f"{d[0]:g}, {d[1]:g}, {d[2]:g} kg.m^2 is not a rigid body's: each "
                    "must be at most the sum of the other two",
                    file=scen.source, key=f"vehicle.{key}",
                )  # fmt: skip


def write_parameters(
    model: mujoco.MjModel,
    kind: Kind,
    values: Mapping[str, float],
    scratch: mujoco.MjData | None = None,
) -> None:
    """Writes named parameter values into a compiled model of ``kind``, in place.

    Args:
        model: the compiled model.
        kind: its vehicle kind (the scenario's).
        values: parameter name -> value in SI units (``kind.parameters``).
        scratch: data of the same model to recompute derived constants with, when a
            structural parameter (a mass, a position) changed; None makes one.
    """
    write_copies(model, kind, {"": values}, scratch)


def write_copies(
    model: mujoco.MjModel,
    kind: Kind,
    values: Mapping[str, Mapping[str, float]],
    scratch: mujoco.MjData | None = None,
) -> None:
    """Writes each copy's parameter values into a model, the copies named by prefix
    (``""``: a model of one vehicle; ``c3_``: copy 3 of a packed model), in place;
    derived constants are recomputed once, after every copy is written.

    Args:
        model: the compiled model.
        kind: its vehicle kind.
        values: name prefix -> parameter name -> value in SI units.
        scratch: data of the same model for the derived constants; None makes one.
    """
    structure_changed = False
    for prefix, copy_values in values.items():
        for name, value in copy_values.items():
            parameter = kind.parameters[name]
            if parameter.structural and parameter.read(model, prefix) != float(value):
                structure_changed = True
            parameter.write(model, float(value), prefix)
    if structure_changed:  # derived inertias depend on body masses and positions
        mujoco.mj_setConst(model, scratch if scratch is not None else mujoco.MjData(model))
    if kind.rest is not None:
        for prefix in values:
            kind.rest(model, prefix)
    for corner, chosen in kind.fitted():  # after the rest: a preloaded corner's spring
        for prefix, copy_values in values.items():
            components.write(model, corner, chosen, copy_values, prefix)


def read_parameters(model: mujoco.MjModel, kind: Kind, prefix: str = "") -> dict[str, float]:
    """The kind's parameters that one model cell holds (all but the component
    parameters), read from a compiled model (of the copy named by ``prefix`` in a
    packed one), name -> SI value."""
    return {
        name: p.read(model, prefix) for name, p in kind.parameters.items() if p.field is not None
    }


def copy_prefix(i: int) -> str:
    """The name prefix of copy ``i`` in a packed model."""
    return f"c{i}_"


# the options a pack takes from its vehicle (the solver's: a linkage's loop closures)
OPTIONS_PACKED = (
    "timestep", "integrator", "gravity", "disableflags", "enableflags", "tolerance",
    "iterations", "jacobian", "solver", "cone", "ls_iterations", "ls_tolerance",
)  # fmt: skip


def build_pack(scen: Scenario, copies: int) -> mujoco.MjModel:
    """``copies`` copies of the scenario's vehicle as separate kinematic trees of one
    model (MjSpec ``attach``, each copy's names prefixed ``c<i>_``), with the
    scenario's options and values in every copy.

    The copies share nothing (no coupling element joins two trees), so each one's
    trajectory is the one it has alone, to the bit (tested), while MuJoCo's fixed cost
    per step is paid once for all of them. Each copy's joints, actuators and sensors
    form a block of the packed model's arrays in the single model's order (copy i's
    ``qpos`` at ``i*nq``...); :func:`pack_layout_holds` checks that this holds. The
    copies leave out the geoms when nothing depends on them (:func:`geoms_are_visual`):
    a pack only simulates (the viewer's scene is the single model's), and placing the
    geoms' frames is the largest cost in its kinematics after the bodies'.

    Raises:
        InputError: the MJCF does not compile (``vehicle.model``).
    """
    single = build_model(scen)
    visual = geoms_are_visual(scen)
    try:
        parent = mujoco.MjSpec()
        first = vehicle_spec(scen)
        for field in OPTIONS_PACKED:
            setattr(parent.option, field, getattr(first.option, field))
        for i in range(copies):
            child = vehicle_spec(scen)
            if visual:
                _delete_geoms(child)
            parent.attach(child, prefix=copy_prefix(i), frame=parent.worldbody.add_frame())
        packed = parent.compile()
    except ValueError as exc:
        raise InputError(
            f"MJCF {scen.model_path.name} does not pack ({str(exc).strip()[:200]})",
            file=scen.source,
            key="vehicle.model",
        ) from None
    packed.opt.timestep = single.opt.timestep
    packed.opt.integrator = single.opt.integrator
    write_copies(packed, scen.kind, {copy_prefix(i): scen.parameters() for i in range(copies)})
    return packed


def geoms_are_visual(scen: Scenario) -> bool:
    """Whether the vehicle's geoms only draw it: with contacts disabled, no element
    referring to a geom, and every body's mass and inertia the same without them
    (explicit ``inertial`` elements), leaving them out changes no trajectory."""
    whole, spec = vehicle_spec(scen).compile(), vehicle_spec(scen)
    if not whole.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT:
        return False
    _delete_geoms(spec)
    try:
        bare = spec.compile()
    except ValueError:  # a sensor or another element names a geom
        return False
    same = ("body_mass", "body_inertia", "body_ipos", "body_iquat", "sensor_adr", "qpos0")
    return all(np.array_equal(getattr(bare, f), getattr(whole, f)) for f in same)


def _delete_geoms(spec: mujoco.MjSpec) -> None:
    for geom in list(spec.geoms):
        spec.delete(geom)


def pack_layout_holds(single: mujoco.MjModel, packed: mujoco.MjModel, copies: int) -> bool:
    """Whether copy i of ``packed`` holds the single model's joints, dofs, actuators and
    sensors as the i-th block of each array, names and addresses alike."""
    if (packed.nq, packed.nv, packed.nu, packed.na, packed.nsensordata) != tuple(
        copies * n for n in (single.nq, single.nv, single.nu, single.na, single.nsensordata)
    ):
        return False
    for i in range(copies):
        prefix = copy_prefix(i)
        for j in range(single.njnt):
            name = single.joint(j).name
            if name and (
                packed.joint(prefix + name).qposadr[0] != single.jnt_qposadr[j] + i * single.nq
                or packed.joint(prefix + name).dofadr[0] != single.jnt_dofadr[j] + i * single.nv
            ):
                return False
        for a in range(single.nu):
            name = single.actuator(a).name
            if name and packed.actuator(prefix + name).id != a + i * single.nu:
                return False
        for k in range(single.nsensor):
            name = single.sensor(k).name
            if name and packed.sensor(prefix + name).adr[0] != (
                single.sensor_adr[k] + i * single.nsensordata
            ):
                return False
    return True


_SAVE_LOCK = threading.Lock()


def model_xml(scen: Scenario, design: Mapping[str, float] | None = None) -> bytes:
    """The MJCF of the model a run simulates for ``design`` (default: the scenario's
    values), with its timestep and integrator, every value to the bit.

    MuJoCo's XML writer keeps six significant digits; the numbers a design writes
    (joint stiffness, damping and spring reference, masses, inertias, positions,
    actuator parameters, the timestep) are rewritten from the spec at full precision,
    so that the file compiles to the simulated model.
    """
    model, model_spec = build_model(scen, design, spec=True)
    with _SAVE_LOCK:
        model_spec.copy_back(model)
        root = ET.fromstring(model_spec.to_xml())
    _exact_numbers(root, model_spec)
    ET.indent(root, space="  ")
    return ET.tostring(root, encoding="unicode").encode() + b"\n"


def _numbers(values: object) -> str:
    return " ".join(repr(float(v)) for v in values)


def _rewrite(element: ET.Element, attribute: str, values: object) -> None:
    """Rewrites an attribute the writer emitted with as many values as it had."""
    text = element.get(attribute)
    if text is not None:
        element.set(attribute, _numbers(list(values)[: len(text.split())]))


def _exact_numbers(root: ET.Element, spec: mujoco.MjSpec) -> None:
    option = root.find("option")
    if option is not None:
        option.set("timestep", repr(float(spec.option.timestep)))
    for element in root.iter("joint"):
        j = spec.joint(element.get("name")) if element.get("name") else None
        if j is not None:
            _rewrite(element, "stiffness", j.stiffness)
            _rewrite(element, "damping", j.damping)
            _rewrite(element, "springref", [j.springref])
            _rewrite(element, "armature", [j.armature])
    for element in root.iter("body"):
        b = spec.body(element.get("name")) if element.get("name") else None
        if b is None:
            continue
        _rewrite(element, "pos", b.pos)
        inertial = element.find("inertial")
        if inertial is not None:
            _rewrite(inertial, "mass", [b.mass])
            _rewrite(inertial, "diaginertia", b.inertia)
            _rewrite(inertial, "pos", b.ipos)
    for element in root.iter("site"):
        s = spec.site(element.get("name")) if element.get("name") else None
        if s is not None:
            _rewrite(element, "pos", s.pos)
    actuators = root.find("actuator")
    for element in [] if actuators is None else list(actuators):
        a = spec.actuator(element.get("name")) if element.get("name") else None
        if a is not None:
            _rewrite(element, "gainprm", a.gainprm)
            _rewrite(element, "biasprm", a.biasprm)
            _rewrite(element, "forcerange", a.forcerange)
    for element in (*root.iter("fixed"), *root.iter("spatial")):
        t = spec.tendon(element.get("name")) if element.get("name") else None
        if t is not None:
            _rewrite(element, "stiffness", t.stiffness)
            _rewrite(element, "damping", t.damping)
            _rewrite(element, "springlength", t.springlength)
