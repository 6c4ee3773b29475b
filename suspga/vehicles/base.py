"""What every vehicle kind is made of: the shared vocabulary of ``suspga.vehicles``.

A :class:`Kind` is everything suspga needs to know about one kind of vehicle, held in
one module per kind (dm_control suite style): its named parameters and where each
lives in the MJCF, its tyres and how far each runs behind the front wheel, the
elements and sensors the MJCF must have, how sensor data become its responses, its
metrics, its exact linear reference, the signals its logs carry, the plots its
layout and report draw, and how its 3D replay is drawn.

Nothing here imports MuJoCo: parameters address a compiled model by element name
(``model.joint(name)``) and the simulator (``suspga.sim``) does the compiling and
stepping. Arrays are (n, nstep) for n designs unless said otherwise, SI units.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Protocol, TypeVar

import numpy as np
from scipy import signal

GRAVITY_MPS2 = 9.81  # the MJCFs' gravity; the exact references use it for static loads

Model = Any  # a compiled ``mujoco.MjModel`` (addressed by element names only)
# (model, name prefix) -> the array holding a value and its index; the prefix names one
# copy of the vehicle in a packed model (``c3_suspension``), "" the vehicle alone
Field = Callable[[Model, str], tuple[np.ndarray, int]]


@dataclass(frozen=True)
class Parameter:
    """A named model parameter.

    Attributes:
        name: short name used in scenarios (``ks``) and as a gene.
        key: the scenario ``vehicle:`` key that sets its base value.
        unit: SI unit.
        description: what it is.
        field: finds the value's cell in a compiled model by element name; None for
            a component parameter (``vehicles.components``), which its corner's
            writer turns into several cells.
        sign: the cell holds ``sign * value`` (a tyre's bias parameters are negated,
            a full car's wheel sits at half the track width).
        also: further cells the value is written to, (field, their ``sign``) each: a
            per-axle parameter sets its left and right wheels alike.
        structural: changing it changes derived model constants (masses, inertias,
            positions): the simulator recomputes them after writing it.
        signed: may be zero or negative (a position); other parameters must be positive.
        may_be_zero: may be zero (an anti-roll bar not fitted), never negative.
    """

    name: str
    key: str
    unit: str
    description: str
    field: Field | None
    sign: float = 1.0
    structural: bool = False
    signed: bool = False
    may_be_zero: bool = False
    also: tuple[tuple[Field, float], ...] = ()

    def read(self, model: Model, prefix: str = "") -> float:
        """Its value in a compiled model (from its first cell)."""
        if self.field is None:
            raise ValueError(f"{self.name} is a component parameter: no one model cell holds it")
        array, index = self.field(model, prefix)
        return float(array[index] / self.sign)

    def write(self, model: Model, value: float, prefix: str = "") -> None:
        if self.field is None:
            return  # written by its corner (``components.write``)
        for field, sign in ((self.field, self.sign), *self.also):
            array, index = field(model, prefix)
            array[index] = sign * value


def joint_stiffness(joint: str) -> Field:
    return lambda model, prefix: (model.jnt_stiffness, model.joint(prefix + joint).id)


def joint_damping(joint: str) -> Field:
    return lambda model, prefix: (model.dof_damping, int(model.joint(prefix + joint).dofadr[0]))


def actuator_bias(actuator: str, column: int) -> Field:
    return lambda model, prefix: (
        model.actuator_biasprm[model.actuator(prefix + actuator).id],
        column,
    )


def tendon_stiffness(tendon: str) -> Field:
    return lambda model, prefix: (model.tendon_stiffness, model.tendon(prefix + tendon).id)


def tendon_damping(tendon: str) -> Field:
    return lambda model, prefix: (model.tendon_damping, model.tendon(prefix + tendon).id)


def body_mass(body: str) -> Field:
    return lambda model, prefix: (model.body_mass, model.body(prefix + body).id)


def body_inertia(body: str, axis: int) -> Field:
    return lambda model, prefix: (model.body_inertia[model.body(prefix + body).id], axis)


def body_pos(body: str, axis: int) -> Field:
    return lambda model, prefix: (model.body_pos[model.body(prefix + body).id], axis)


def site_pos(site: str, axis: int) -> Field:
    return lambda model, prefix: (model.site_pos[model.site(prefix + site).id], axis)


def registry(*parameters: Parameter) -> dict[str, Parameter]:
    """Parameters by name, in the given order."""
    return {p.name: p for p in parameters}


@dataclass(frozen=True)
class Tyre:
    """A road actuator.

    Attributes:
        actuator: its MJCF name.
        kt: name of its stiffness parameter (N/m).
        ct: name of its damping parameter (N.s/m).
        behind: design parameters -> how far it runs behind the front wheel, m.
        track: the wheel path it runs on (``left``, ``right``) of a two-track road;
            None: the centreline.
    """

    actuator: str
    kt: str
    ct: str
    behind: Callable[[Mapping[str, float]], float] = lambda p: 0.0
    track: str | None = None


@dataclass(frozen=True)
class Readout:
    """One chunk's recorded sensors, as a kind's ``extract`` reads them.

    Attributes:
        time_s: (nstep,) sample times k*dt, s.
        timestep_s: dt, s.
        sensordata: (npack, nstep + 1, size, nsensordata): before each step and after
            the last, for designs in packs of ``size`` (``sim.model.build_pack``; size
            1: one model per design): design i is copy i % size of pack i // size. A
            pack's padding copies beyond the n designs are ignored.
        slices: sensor name -> its columns in one vehicle's ``nsensordata``.
        static_force_n: (n, ntyre) static tyre loads, N.
        parameters: per design, its every parameter (``Kind.parameters``), n designs.
        failure: per design, ``None`` or why its rollout is not usable; n designs.
    """

    time_s: np.ndarray
    timestep_s: float
    sensordata: np.ndarray
    slices: Mapping[str, slice]
    static_force_n: np.ndarray
    parameters: Sequence[Mapping[str, float]]
    failure: tuple[str | None, ...]

    def _per_design(self, x: np.ndarray) -> np.ndarray:
        """(npack, samples, size) -> (n, samples), design-major; a contiguous copy when
        packed (so that later arithmetic and reductions see the same memory layout,
        and round alike, as one model per design), a view otherwise."""
        npack, samples, size = x.shape
        designs = np.moveaxis(x, 2, 1).reshape(npack * size, samples)[: len(self.failure)]
        return np.ascontiguousarray(designs) if size > 1 else designs

    def value(self, sensor: str, axis: int = 0) -> np.ndarray:
        """One sensor component at the nstep sample times, (n, nstep)."""
        return self._per_design(self.sensordata[:, :-1, :, self.slices[sensor]][..., axis])

    def column(self, parameter: str) -> np.ndarray:
        """One parameter of every design as a column, (n, 1)."""
        return np.array([[p[parameter]] for p in self.parameters])

    def change(self, sensor: str, axis: int = 0) -> np.ndarray:
        """A component measured from its value at t = 0 (static equilibrium), (n, nstep)."""
        x = self.value(sensor, axis)
        return x - x[:, :1]

    def rate(self, sensor: str, axis: int = 0) -> np.ndarray:
        """The time derivative of a velocity sensor over each step, (n, nstep): the
        acceleration the integrator applied in step k, (v_{k+1} - v_k)/dt.

        A symplectic integrator's velocities sit half a step off its positions, so
        this difference is centred on t_k; MuJoCo's acceleration sensors read the
        forward dynamics at (q_k, v_k) instead and are twice as far from the exact
        solution (docs/design.md). Under RK4 the velocities are on the grid and the
        difference is the step's mean acceleration, half a step later: a shift no
        metric depends on."""
        v = self._per_design(self.sensordata[:, :, :, self.slices[sensor]][..., axis])
        return np.diff(v, axis=1) / self.timestep_s


class Responses(Protocol):
    """What every kind's responses dataclass has (besides its own (n, nstep) arrays)."""

    time_s: np.ndarray
    timestep_s: float
    failure: tuple[str | None, ...]

    def __len__(self) -> int: ...

    def row(self, i: int) -> Responses: ...


T = TypeVar("T")


def take_row(batch: T, i: int) -> T:
    """Design i of a batch of responses alone, as a batch of one (arrays copied)."""
    n = len(batch.failure)
    changes: dict[str, object] = {"failure": (batch.failure[i],)}
    for f in dataclasses.fields(batch):
        value = getattr(batch, f.name)
        if f.name != "time_s" and isinstance(value, np.ndarray) and value.shape[:1] == (n,):
            changes[f.name] = value[i : i + 1].copy()
    return dataclasses.replace(batch, **changes)


class BatchRows:
    """Mixin for a responses dataclass with a ``failure`` tuple: length and rows."""

    def __len__(self) -> int:
        return len(self.failure)

    def row(self, i: int):
        """Design i alone, as a batch of one (copies)."""
        return take_row(self, i)


@dataclass(frozen=True)
class Signal:
    """A time history the log carries for a design.

    Attributes:
        name: its field name in the log's response messages (``z1``).
        field: the responses attribute it comes from (``body_disp_m``).
        unit: SI unit.
        label: what it is, for axes and legends.
    """

    name: str
    field: str
    unit: str
    label: str


@dataclass(frozen=True)
class Plot:
    """One plot of responses: a Foxglove panel and a report figure.

    Attributes:
        key: short id (``displacement``), the panel id and the figure's file stem.
        title: what it shows (one unit per plot).
        signals: names of the :class:`Signal` s drawn.
        compared: also draw the comparison designs (harder, softer) when the log has them.
        road: also draw the road elevation (a displacement plot).
        x: the signal on the horizontal axis (a damper's velocity, for its dyno
            curve); None: time.
        group: the tab of the layout it is shown in (``Ride``, a corner's name).
    """

    key: str
    title: str
    signals: tuple[str, ...]
    compared: bool = False
    road: bool = False
    x: str | None = None
    group: str = "Ride"


@dataclass(frozen=True)
class Box:
    """A body drawn as a box in the 3D replay.

    Attributes:
        frame: its frame's name (the camera follows ``body``).
        size: (length, width, height), m.
        bottom: its underside above its frame's origin, m.
        x: (nstep,) its frame's position along the road, m.
        z: (nstep,) its frame's height above the road datum, m.
        pitch: (nstep,) rotation about y, rad (positive: nose down).
        rgb: colour.
        roll: (nstep,) rotation about x after the pitch, rad (positive: left side
            up), or None (none).
        y: its frame's lateral position, m (left: positive).
    """

    frame: str
    size: tuple[float, float, float]
    bottom: float
    x: np.ndarray
    z: np.ndarray
    pitch: np.ndarray
    rgb: tuple[float, float, float] = (0.55, 0.6, 0.7)
    roll: np.ndarray | None = None
    y: float = 0.0


@dataclass(frozen=True)
class Spring:
    """A spring drawn between two heights at one position along the road.

    Attributes:
        x: (nstep,) position along the road, m.
        low: (nstep,) lower end's height, m.
        high: (nstep,) upper end's height, m.
        engaged: (nstep,) whether a stop beside it is engaged (drawn red), or None.
        y: its lateral position, m (left: positive).
        setting: (nstep,) a controlled damper's or actuator's setting beside it, from
            0 (c_min; no force) to 1 (c_max; the force limit), or None: no controlled
            element drawn.
    """

    x: np.ndarray
    low: np.ndarray
    high: np.ndarray
    engaged: np.ndarray | None = None
    y: float = 0.0
    setting: np.ndarray | None = None


@dataclass(frozen=True)
class Link:
    """A linkage's part drawn as a line through its points (an arm's pivots and ball
    joint, the tie rod's two ends), in the world frame.

    Attributes:
        name: what it is (``lower_arm``), its entity's id.
        points: (nstep, k, 3) its k points' positions (x along the road, y left, z
            up), m.
        rgb: colour.
        width: line width, m.
    """

    name: str
    points: np.ndarray
    rgb: tuple[float, float, float]
    width: float = 0.03


@dataclass(frozen=True)
class Rig:
    """How one design's replay is drawn: boxes, wheels (frame, x (nstep,), centre
    height (nstep,)) and springs, all in the world frame; ``airborne``: wheel frame ->
    (nstep,) whether its tyre is off the road (the gap is drawn red); ``wheel_y``:
    wheel frame -> its lateral position (m, left positive; absent: 0); ``tracks``:
    wheel path (``left``, ``right``) -> the lateral position of its road line (m;
    empty: one road line, the centreline, at 0); ``links``: a linkage corner's arms,
    upright, tie rod (or strut) and spring, drawn as lines that move with the car."""

    boxes: tuple[Box, ...]
    wheels: tuple[tuple[str, np.ndarray, np.ndarray], ...]
    springs: tuple[Spring, ...]
    airborne: Mapping[str, np.ndarray] = dataclasses.field(default_factory=dict)
    wheel_y: Mapping[str, float] = dataclasses.field(default_factory=dict)
    tracks: Mapping[str, float] = dataclasses.field(default_factory=dict)
    links: tuple[Link, ...] = ()


WHEEL_RADIUS_M = 0.3  # as in the shipped MJCFs and as drawn


@dataclass(frozen=True)
class Kind:
    """One vehicle kind.

    Attributes:
        name: its name, which is also its folder under ``mjcf/`` (``quarter_car``).
        description: one line for people.
        parameters: its parameter registry, name -> :class:`Parameter`.
        defaults: parameter name -> value used when a scenario's ``vehicle:`` omits it.
        required: parameters a scenario must set, as a vehicle value or a gene.
        tyres: the road actuators, in actuator order.
        elements: MJCF object type (``joint``, ``body``...) -> names that must exist.
        sensors: sensor names the responses are read from.
        metrics: metric JSON name -> unit, in report order.
        extract: a chunk's :class:`Readout` -> the kind's responses.
        ride_metrics: (responses, params per design, body_freq=method) -> metric name
            -> (n,) values, NaN for failed designs.
        body_freq_methods: the methods ``metrics.body_freq`` may name.
        matrices: params -> the exact linear model's (A, B), for the stability limit.
        exact: (params per design, road_behind) -> exact linear responses (the
            independent reference the tests hold MuJoCo to).
        default_metric: what an objective of ``kind: metric`` minimises by default.
        signals: what the log records of a design's responses.
        plots: the response plots of its layout and report.
        rig: (responses, index, params, road distance (nstep,)) -> the replay's :class:`Rig`.
        rest: (model, name prefix) after its parameters are written, sets the kind's
            rest state in the compiled model (preloads, ride height), or None.
        population_axes: two metrics for the report's Fig. 5 scatter, or None.
        comparison: gene -> value of the report's "harder" design, drawn beside the
            optimum (its "softer" one mirrors it), or None.
        corners: where nonlinear components can attach
            (:class:`~suspga.vehicles.components.Corner`, one per suspension).
        components: the scenario's nonlinear choices, (corner prefix, ``CornerSpec``)
            pairs; empty for the linear kind (``components.compose`` fills it).
        derive: (responses, params per design) -> the responses completed with what
            only the designs' parameters give (a nonlinear corner's spring and stop
            forces), for logs and figures; None: nothing to add.
        max_pack: the most designs per packed model that pays for this kind (its
            pack-size sweep, docs/performance.md); None: the simulator's default.
        controls: the scenario's controlled corners, (corner prefix,
            ``control.ControlSpec``); empty: passive (``control.compose`` fills it).
        max_timestep_s: the largest simulation step the kind's MJCF holds together
            at (a linkage's loop closures), s, and a scenario's default; None: any.
        linkage: its corners are linkages built from the scenario's
            ``vehicle.hardpoints`` file (``suspga.linkage``).
        corner_mounts: a linkage kind's corners' name prefixes (``linkage.ride.attach``:
            ``""`` under the MJCF's ``body``, ``front_`` under its ``front_mount``).
        mirrored: the corner mounts that take the file's corner mirrored in y (the
            right side's).
        geometry: a linkage kind's (kind, hardpoints) -> the kind completed with the
            corner's geometry (its exact reference, its frequencies), as a scenario's
            ``kind`` composes it; None: not a linkage kind.
    """

    name: str
    description: str
    parameters: Mapping[str, Parameter]
    defaults: Mapping[str, float]
    required: tuple[str, ...]
    tyres: tuple[Tyre, ...]
    elements: Mapping[str, tuple[str, ...]]
    sensors: tuple[str, ...]
    metrics: Mapping[str, str]
    extract: Callable[[Readout], Responses]
    ride_metrics: Callable[..., dict[str, np.ndarray]]
    body_freq_methods: tuple[str, ...]
    matrices: Callable[[Mapping[str, float]], tuple[np.ndarray, np.ndarray]]
    exact: Callable[[Sequence[Mapping[str, float]], Callable[[float], Any]], Responses]
    default_metric: str
    signals: tuple[Signal, ...]
    plots: tuple[Plot, ...]
    rig: Callable[[Responses, int, Mapping[str, float], np.ndarray], Rig]
    rest: Callable[[Model, str], None] | None = None
    population_axes: tuple[str, str] | None = None
    comparison: Mapping[str, float] | None = None
    corners: tuple[Any, ...] = ()
    components: tuple[tuple[str, Any], ...] = ()
    derive: Callable[[Any, Sequence[Mapping[str, float]]], Any] | None = None
    max_pack: int | None = None
    controls: tuple[tuple[str, Any], ...] = ()
    max_timestep_s: float | None = None
    linkage: bool = False
    corner_mounts: tuple[str, ...] = ("",)
    mirrored: tuple[str, ...] = ()
    geometry: Callable[[Kind, Any], Kind] | None = None

    def fitted(self) -> tuple[tuple[Any, Any], ...]:
        """The corners that carry nonlinear components, with their choice: ((
        :class:`~suspga.vehicles.components.Corner`, its ``CornerSpec``), ...)."""
        chosen = dict(self.components)
        return tuple((c, chosen[c.prefix]) for c in self.corners if c.prefix in chosen)

    def check(self, model: Model) -> None:
        """Raises KeyError naming the first element or sensor the model lacks."""
        for objtype, names in self.elements.items():
            for name in names:
                getattr(model, objtype)(name)
        for name in self.sensors:
            model.sensor(name)

    def signal(self, name: str) -> Signal:
        return next(s for s in self.signals if s.name == name)

    def comparison_designs(
        self, best: Mapping[str, float], low: Mapping[str, float], high: Mapping[str, float]
    ) -> dict[str, dict[str, float]]:
        """The harder and softer designs shown beside the optimum (the report's Figs.
        8-11): the kind's ``comparison`` genes for the harder one (within the bounds),
        and for the softer
        the harder mirrored about the optimum gene by gene on a log scale,
        best^2/harder, within the bounds. Empty when the kind has none or the run's
        genes include none of them."""
        if not self.comparison or not set(self.comparison) & set(best):
            return {}
        harder = {
            **best,
            **{k: min(max(v, low[k]), high[k]) for k, v in self.comparison.items() if k in best},
        }
        softer = {
            k: (min(max(best[k] ** 2 / harder[k], low[k]), high[k]) if k in self.comparison else v)
            for k, v in best.items()
        }
        return {"harder": harder, "softer": softer}


def second_order_state_space(
    m: np.ndarray, c: np.ndarray, k: np.ndarray, input_k: np.ndarray, input_c: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """State space of M q'' + C q' + K q = Gk zg + Gc zg' with x = [q, q'].

    Args:
        m, c, k: (d, d) mass, damping and stiffness matrices.
        input_k, input_c: (d, r) how each road input and its rate push each coordinate.

    Returns:
        A (2d, 2d), B (2d, 2r) with u = [zg_1, zg_1', ..., zg_r, zg_r'] interleaved.
    """
    d, r = input_k.shape
    m_inv = np.linalg.inv(m)
    g = np.zeros((d, 2 * r))
    g[:, 0::2], g[:, 1::2] = input_k, input_c
    a = np.block([[np.zeros((d, d)), np.eye(d)], [-m_inv @ k, -m_inv @ c]])
    b = np.vstack([np.zeros((d, 2 * r)), m_inv @ g])
    return a, b


def linear_run(
    a: np.ndarray, b: np.ndarray, u: np.ndarray, t: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Exact response of x' = A x + B u from x = 0 (``scipy.signal.lsim``: the matrix
    exponential with the input linear between samples, exact for such an input).

    Args:
        a, b: the state space.
        u: (nstep, nin) input samples.
        t: (nstep,) sample times, s.

    Returns:
        (x (nstep, nx), x' (nstep, nx)).
    """
    nx = a.shape[0]
    _, _, x = signal.lsim((a, b, np.eye(nx), np.zeros((nx, b.shape[1]))), u, t)
    x = x.reshape(len(t), nx)
    return x, x @ a.T + u @ b.T


def body_frequency_hz(stiffness: np.ndarray, mass: np.ndarray) -> np.ndarray:
    """sqrt(k/m)/2pi, Hz (any shape)."""
    return np.sqrt(stiffness / mass) / (2 * np.pi)
