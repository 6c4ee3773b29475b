"""The MuJoCo vehicle model: locating the MJCF, writing parameters by name,
finding the static equilibrium.

Parameters are addressed by short names (``ks``, ``cs``, ...) that map to named
MJCF elements, never to bare indices. :data:`PARAMETERS` is the registry; a
scenario's ``vehicle:`` and ``design:`` sections use these names.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

_PACKAGE_DIR = Path(__file__).resolve().parent
# source checkout: <repo>/mjcf; installed wheel: suspga/mjcf
MJCF_DIRS = (_PACKAGE_DIR.parent / "mjcf", _PACKAGE_DIR / "mjcf")

# joint, actuator and body names every quarter-car MJCF must define
SUSPENSION_JOINT = "suspension"
WHEEL_JOINT = "wheel_hop"
TIRE_ACTUATOR = "tire"
SPRUNG_BODY = "sprung"
UNSPRUNG_BODY = "unsprung"
SENSORS = ("body_pos", "body_vel", "wheel_pos", "susp_travel", "car_vel")


@dataclass(frozen=True)
class Parameter:
    """A named model parameter.

    Attributes:
        name: short name used in scenarios (``ks``).
        key: the scenario ``vehicle:`` key that sets its base value, if any.
        unit: SI unit.
        description: what it is.
        field: reads/writes the value's cell in a compiled model, found by element name.
        sign: the cell holds ``sign * value`` (the tyre's bias parameters are negated).
        structural: changing it changes derived model constants (masses, inertias,
            positions): the model's constants are recomputed after writing it.
        signed: may be zero or negative (a position); other parameters must be positive.
    """

    name: str
    key: str
    unit: str
    description: str
    field: Callable[[mujoco.MjModel], tuple[np.ndarray, int]]
    sign: float = 1.0
    structural: bool = False
    signed: bool = False

    def read(self, model: mujoco.MjModel) -> float:
        array, index = self.field(model)
        return float(self.sign * array[index])

    def write(self, model: mujoco.MjModel, value: float) -> None:
        array, index = self.field(model)
        array[index] = self.sign * value


Field = Callable[[mujoco.MjModel], tuple[np.ndarray, int]]


def _joint_stiffness(joint: str) -> Field:
    def field(model: mujoco.MjModel) -> tuple[np.ndarray, int]:
        return model.jnt_stiffness, model.joint(joint).id

    return field


def _joint_damping(joint: str) -> Field:
    def field(model: mujoco.MjModel) -> tuple[np.ndarray, int]:
        return model.dof_damping, int(model.joint(joint).dofadr[0])

    return field


def _actuator_bias(actuator: str, column: int) -> Field:
    def field(model: mujoco.MjModel) -> tuple[np.ndarray, int]:
        return model.actuator_biasprm[model.actuator(actuator).id], column

    return field


def _body_mass(body: str) -> Field:
    def field(model: mujoco.MjModel) -> tuple[np.ndarray, int]:
        return model.body_mass, model.body(body).id

    return field


def _body_inertia(body: str, axis: int) -> Field:
    def field(model: mujoco.MjModel) -> tuple[np.ndarray, int]:
        return model.body_inertia[model.body(body).id], axis

    return field


def _body_pos(body: str, axis: int) -> Field:
    def field(model: mujoco.MjModel) -> tuple[np.ndarray, int]:
        return model.body_pos[model.body(body).id], axis

    return field


def _site_pos(site: str, axis: int) -> Field:
    def field(model: mujoco.MjModel) -> tuple[np.ndarray, int]:
        return model.site_pos[model.site(site).id], axis

    return field


def _registry(*parameters: Parameter) -> dict[str, Parameter]:
    return {p.name: p for p in parameters}


QUARTER_CAR_PARAMETERS = _registry(
    Parameter(
        "ks", "suspension_stiffness", "N/m", "suspension stiffness",
        _joint_stiffness(SUSPENSION_JOINT),
    ),
    Parameter(
        "cs", "suspension_damping", "N.s/m", "suspension damping",
        _joint_damping(SUSPENSION_JOINT),
    ),
    Parameter(
        "kt", "tire_stiffness", "N/m", "tyre stiffness", _actuator_bias(TIRE_ACTUATOR, 1), -1.0
    ),
    Parameter(
        "ct", "tire_damping", "N.s/m", "tyre damping", _actuator_bias(TIRE_ACTUATOR, 2), -1.0
    ),
    Parameter("ms", "sprung_mass", "kg", "sprung mass", _body_mass(SPRUNG_BODY), structural=True),
    Parameter(
        "mus", "unsprung_mass", "kg", "unsprung mass", _body_mass(UNSPRUNG_BODY), structural=True
    ),
)  # fmt: skip
PARAMETERS = QUARTER_CAR_PARAMETERS  # the quarter car's, the default kind


def _axle(axle: str) -> tuple[Parameter, ...]:
    """One axle of the half car: suspension, tyre and unsprung mass (names end _f / _r)."""
    s, joint, tire = axle[0], f"{axle}_suspension", f"tire_{axle}"
    return (
        Parameter(
            f"ks_{s}", f"{axle}_suspension_stiffness", "N/m", f"{axle} suspension stiffness",
            _joint_stiffness(joint),
        ),
        Parameter(
            f"cs_{s}", f"{axle}_suspension_damping", "N.s/m", f"{axle} suspension damping",
            _joint_damping(joint),
        ),
        Parameter(
            f"kt_{s}", f"{axle}_tire_stiffness", "N/m", f"{axle} tyre stiffness",
            _actuator_bias(tire, 1), -1.0,
        ),
        Parameter(
            f"ct_{s}", f"{axle}_tire_damping", "N.s/m", f"{axle} tyre damping",
            _actuator_bias(tire, 2), -1.0,
        ),
        Parameter(
            f"mus_{s}", f"{axle}_unsprung_mass", "kg", f"{axle} unsprung mass",
            _body_mass(f"{axle}_unsprung"), structural=True,
        ),
    )  # fmt: skip


HALF_CAR_PARAMETERS = _registry(
    Parameter(
        "ms", "sprung_mass", "kg", "sprung (body) mass", _body_mass("chassis"), structural=True
    ),
    Parameter(
        "iy", "pitch_inertia", "kg.m^2", "body pitch inertia about the CG",
        _body_inertia("chassis", 1), structural=True,
    ),
    Parameter(
        "a", "cg_to_front", "m", "CG to front axle", _body_pos("front_unsprung", 0),
        structural=True,
    ),
    Parameter(
        "b", "cg_to_rear", "m", "CG to rear axle", _body_pos("rear_unsprung", 0), -1.0,
        structural=True,
    ),
    Parameter(
        "xs", "seat_position", "m", "seat point ahead of the CG (behind: negative)",
        _site_pos("seat", 0), signed=True,
    ),
    *_axle("front"),
    *_axle("rear"),
)  # fmt: skip

# MJCF <custom><text name="suspga_kind" data="..."/> says which kind a model is
KIND_TEXT = "suspga_kind"
KIND_PARAMETERS = {"quarter_car": QUARTER_CAR_PARAMETERS, "half_car": HALF_CAR_PARAMETERS}


def kind_of(model: mujoco.MjModel) -> str:
    """The vehicle kind an MJCF declares (``quarter_car`` when it declares none)."""
    for i in range(model.ntext):
        if mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_TEXT, i) == KIND_TEXT:
            adr, size = int(model.text_adr[i]), int(model.text_size[i])
            return model.text_data[adr : adr + size].rstrip(b"\x00").decode()
    return "quarter_car"


def parameters_of(model: mujoco.MjModel) -> dict[str, Parameter]:
    """The parameter registry of a model's kind."""
    return KIND_PARAMETERS[kind_of(model)]


def resolve_model_path(model: str, *, base_dir: Path) -> Path:
    """Finds the MJCF file for a scenario's ``vehicle.model``.

    Args:
        model: a folder name under ``mjcf/`` (``quarter_car``), or a path to an MJCF
            file, relative to ``base_dir``.
        base_dir: the scenario file's folder.

    Returns:
        The MJCF path (``mjcf/<name>/<name>.xml`` for a folder name).
    """
    if model.endswith(".xml"):
        return (base_dir / model).resolve()
    for root in MJCF_DIRS:
        candidate = root / model / f"{model}.xml"
        if candidate.is_file():
            return candidate
    return MJCF_DIRS[0] / model / f"{model}.xml"


def write_parameters(model: mujoco.MjModel, values: Mapping[str, float]) -> None:
    """Writes named parameter values into a compiled model, in place.

    Args:
        model: the compiled model.
        values: parameter name -> value in SI units (see :data:`PARAMETERS`).
    """
    kind = kind_of(model)
    registry = KIND_PARAMETERS[kind]
    structure_changed = False
    for name, value in values.items():
        parameter = registry[name]
        if parameter.structural and parameter.read(model) != float(value):
            structure_changed = True
        parameter.write(model, float(value))
    if structure_changed:  # derived inertias depend on body masses and positions
        mujoco.mj_setConst(model, mujoco.MjData(model))
    if kind in KIND_REST:
        KIND_REST[kind](model)


def _level_ride_height(model: mujoco.MjModel) -> None:
    """Preloads a half car's suspension springs so that it rests at its design ride
    height: suspension joints at zero, wheels level with the CG, body level.

    Each spring carries its axle's share of the body's weight (front ms*g*b/(a+b),
    rear ms*g*a/(a+b)); its reference length (``qpos_spring``) is set so that it does
    at zero deflection. Without the preload a soft spring lets the body sink until the
    wheels stand well above the CG, and their weight then adds a pendulum stiffness
    and inertia to the pitch that the textbook pitch-plane model does not have.
    """
    g = -float(model.opt.gravity[2])
    ms = float(model.body_mass[model.body("chassis").id])
    a = float(model.body_pos[model.body("front_unsprung").id][0])
    b = -float(model.body_pos[model.body("rear_unsprung").id][0])
    for joint, share in (("front_suspension", b / (a + b)), ("rear_suspension", a / (a + b))):
        j = model.joint(joint)
        stiffness = float(model.jnt_stiffness[j.id])
        if stiffness > 0:
            # joint force on the wheel: -k (q - ref); at q = 0 it must push down the load
            model.qpos_spring[int(j.qposadr[0])] = -ms * g * share / stiffness


# after its parameters are written, how a kind sets its rest (preloads, ride height)
KIND_REST = {"half_car": _level_ride_height}


def read_parameters(model: mujoco.MjModel) -> dict[str, float]:
    """All of the model kind's parameters in a compiled model, name -> SI value."""
    return {name: p.read(model) for name, p in parameters_of(model).items()}


@dataclass(frozen=True)
class Equilibrium:
    """Static equilibrium of a model on a flat road at the datum.

    Attributes:
        qpos: (nq,) joint positions at rest.
        tire_forces_n: (ntyre,) static load of each tyre actuator, N.
        state: (nstate,) the full physics state at rest (``mjSTATE_FULLPHYSICS``).
    """

    qpos: np.ndarray
    tire_forces_n: np.ndarray
    state: np.ndarray

    @property
    def tire_force_n(self) -> float:
        """Total static tyre load, N (the quarter car's one tyre)."""
        return float(np.sum(self.tire_forces_n))


def static_equilibrium(
    model: mujoco.MjModel,
    data: mujoco.MjData | None = None,
    *,
    tol: float = 1e-12,
    max_iter: int = 20,
) -> Equilibrium:
    """Solves qacc(q) = 0 at zero velocity and zero control by Newton's method.

    The Jacobian d(qacc)/dq comes from central differences of ``mj_forward``; for a
    linear model one iteration is exact, and a nonlinear MJCF (bump stops,
    progressive springs) converges in a few.

    Args:
        model: the compiled model with its parameters written.
        data: scratch data of a model of the same sizes, reset and overwritten (a
            new ``MjData`` costs about a millisecond in Python, ten times the solve);
            ``None`` makes one.
        tol: stop when max |qacc| (m/s^2) falls below this.
        max_iter: Newton iterations at most.

    Returns:
        The equilibrium.
    """
    data = mujoco.MjData(model) if data is None else data
    mujoco.mj_resetData(model, data)
    data.ctrl[:] = 0.0
    q = model.qpos0.copy()
    eps = 1e-6

    def qacc(qpos: np.ndarray) -> np.ndarray:
        data.qpos[:] = qpos
        data.qvel[:] = 0.0
        mujoco.mj_forward(model, data)
        return data.qacc.copy()

    for _ in range(max_iter):
        a = qacc(q)
        if np.max(np.abs(a)) < tol:
            break
        jac = np.empty((model.nv, model.nq))
        for j in range(model.nq):
            dq = np.zeros(model.nq)
            dq[j] = eps
            jac[:, j] = (qacc(q + dq) - qacc(q - dq)) / (2 * eps)
        q = q - np.linalg.solve(jac, a)
    qacc(q)
    state = np.empty(mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_FULLPHYSICS))
    mujoco.mj_getState(model, data, state, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    # every actuator of a suspga vehicle is a tyre
    return Equilibrium(qpos=q.copy(), tire_forces_n=data.actuator_force.copy(), state=state)


def tire_control(
    kt: np.ndarray | float,
    ct: np.ndarray | float,
    elevation_m: np.ndarray,
    velocity_mps: np.ndarray,
) -> np.ndarray:
    """Tyre actuator control that replays the road: ctrl = kt*zg + ct*d(zg)/dt.

    Args:
        kt: tyre stiffness, N/m, scalar or (n,).
        ct: tyre damping, N.s/m, scalar or (n,).
        elevation_m: (nstep,) road elevation.
        velocity_mps: (nstep,) road vertical velocity.

    Returns:
        (n or 1, nstep, 1) control array, N.
    """
    kt = np.atleast_1d(np.asarray(kt, dtype=float))[:, None]
    ct = np.atleast_1d(np.asarray(ct, dtype=float))[:, None]
    return (kt * elevation_m[None, :] + ct * velocity_mps[None, :])[:, :, None]
