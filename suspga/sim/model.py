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

import mujoco

from suspga.config.scenario import Scenario
from suspga.errors import InputError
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
        model_spec = mujoco.MjSpec.from_string(scen.mjcf_xml)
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
    write_parameters(model, scen.kind, scen.parameters(design))
    return (model, model_spec) if spec else model


def check_model(scen: Scenario) -> None:
    """The scenario's MJCF compiles and has every element and sensor its kind addresses
    (the builder checks both).

    Raises:
        InputError: naming the scenario file, ``vehicle.model`` and the problem.
    """
    build_model(scen)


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
    structure_changed = False
    for name, value in values.items():
        parameter = kind.parameters[name]
        if parameter.structural and parameter.read(model) != float(value):
            structure_changed = True
        parameter.write(model, float(value))
    if structure_changed:  # derived inertias depend on body masses and positions
        mujoco.mj_setConst(model, scratch if scratch is not None else mujoco.MjData(model))
    if kind.rest is not None:
        kind.rest(model)


def read_parameters(model: mujoco.MjModel, kind: Kind) -> dict[str, float]:
    """All of the kind's parameters in a compiled model, name -> SI value."""
    return {name: p.read(model) for name, p in kind.parameters.items()}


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
