"""Vehicle kinds: what differs between a quarter car and a half car.

A :class:`Kind` names everything suspga needs from an MJCF of that kind (joints,
bodies, sites, actuators, sensors), its parameter registry, its tyres and where
each runs relative to the front wheel, how its sensors become responses, its
metrics and its exact linear model. An MJCF declares its kind with
``<custom><text name="suspga_kind" data="half_car"/></custom>`` (no declaration:
``quarter_car``); :data:`KINDS` is the registry a new kind is added to.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from suspga import linear, metrics, vehicle
from suspga.responses import HalfCarResponses, Responses


@dataclass(frozen=True)
class Tyre:
    """A road actuator.

    Attributes:
        actuator: its MJCF name.
        kt: name of its stiffness parameter (N/m).
        ct: name of its damping parameter (N.s/m).
        behind: design parameters -> how far it runs behind the front wheel, m.
    """

    actuator: str
    kt: str
    ct: str
    behind: Callable[[Mapping[str, float]], float] = lambda p: 0.0


Extract = Callable[
    [mujoco.MjModel, np.ndarray, np.ndarray, Mapping[str, slice], np.ndarray, tuple], object
]


@dataclass(frozen=True)
class Kind:
    """One vehicle kind.

    Attributes:
        name: its name (``quarter_car``).
        parameters: its parameter registry, name -> ``vehicle.Parameter``.
        defaults: parameter name -> value used when a scenario's ``vehicle:`` omits it.
        required: parameters a scenario must set, as a vehicle value or a gene.
        tyres: the road actuators, in actuator order.
        elements: MJCF object type -> names that must exist.
        sensors: sensor names the responses are read from.
        metrics: metric JSON name -> unit, in report order.
        extract: (model, time (nstep,), sensordata (n, nstep + 1, nsensordata): before
            each step and after the last, sensor slices, static tyre loads (n, ntyre),
            failures) -> the kind's responses.
        ride_metrics: (responses, params, body_freq=...) -> metric name -> (n,).
        matrices: params -> the exact linear model's (A, B).
        exact: (params, road_behind) -> the exact linear responses (for checks).
        default_metric: what an objective of ``kind: metric`` minimises by default.
    """

    name: str
    parameters: Mapping[str, vehicle.Parameter]
    defaults: Mapping[str, float]
    required: tuple[str, ...]
    tyres: tuple[Tyre, ...]
    elements: Mapping[str, tuple[str, ...]]
    sensors: tuple[str, ...]
    metrics: Mapping[str, str]
    extract: Extract
    ride_metrics: Callable[..., dict[str, np.ndarray]]
    matrices: Callable[[Mapping[str, float]], tuple[np.ndarray, np.ndarray]]
    exact: Callable[[list[Mapping[str, float]], Callable[[float], object]], object]
    default_metric: str

    def check(self, model: mujoco.MjModel) -> None:
        """Raises KeyError naming the first element the model lacks."""
        for objtype, names in self.elements.items():
            for name in names:
                getattr(model, objtype)(name)
        for name in self.sensors:
            model.sensor(name)


def _component(sensordata: np.ndarray, sl: slice, axis: int) -> np.ndarray:
    """One sensor component at the nstep sample times: (n, nstep)."""
    return sensordata[:, :-1, sl][:, :, axis]


def _rate(sensordata: np.ndarray, sl: slice, axis: int, dt: float) -> np.ndarray:
    """The time derivative of a velocity sensor over each step, (n, nstep): the
    acceleration the integrator applied in step k, (v_{k+1} - v_k)/dt.

    A symplectic integrator's velocities sit half a step off its positions, so this
    difference is centred on t_k; MuJoCo's acceleration sensors read the forward
    dynamics at (q_k, v_k) instead and are twice as far from the exact solution
    (docs/design.md). Under RK4 the velocities are on the grid and the difference is
    the step's mean acceleration, half a step later: a shift no metric depends on."""
    v = sensordata[:, :, sl][:, :, axis]
    return np.diff(v, axis=1) / dt


def _quarter_car(
    model: mujoco.MjModel,
    time_s: np.ndarray,
    sensordata: np.ndarray,
    s: Mapping[str, slice],
    static_force: np.ndarray,
    failure: tuple,
) -> Responses:
    dt = model.opt.timestep
    body_z = _component(sensordata, s["body_pos"], 2)
    wheel = _component(sensordata, s["wheel_pos"], 0)
    travel = _component(sensordata, s["susp_travel"], 0)
    static = static_force[:, 0]
    # Newton for the whole car: the one tyre carries its weight, static/g is its mass,
    # and the tyre's dynamic force accelerates the car's centre of mass
    mass = static / abs(model.opt.gravity[2])
    com_accel = _rate(sensordata, s["car_vel"], 2, dt)
    return Responses(
        time_s=time_s,
        body_disp_m=body_z - body_z[:, :1],
        wheel_disp_m=wheel - wheel[:, :1],
        body_accel_mps2=_rate(sensordata, s["body_vel"], 2, dt),
        susp_travel_m=travel - travel[:, :1],
        tire_force_n=mass[:, None] * com_accel,
        static_tire_force_n=static,
        failure=failure,
    )


def _half_car(
    model: mujoco.MjModel,
    time_s: np.ndarray,
    sensordata: np.ndarray,
    s: Mapping[str, slice],
    static_force: np.ndarray,
    failure: tuple,
) -> HalfCarResponses:
    def rel(x: np.ndarray) -> np.ndarray:
        return x - x[:, :1]

    dt = model.opt.timestep
    return HalfCarResponses(
        time_s=time_s,
        heave_m=rel(_component(sensordata, s["cg_pos"], 2)),
        pitch_rad=rel(_component(sensordata, s["pitch_angle"], 0)),
        heave_accel_mps2=_rate(sensordata, s["cg_vel"], 2, dt),
        pitch_accel_radps2=_rate(sensordata, s["pitch_rate"], 1, dt),
        seat_accel_mps2=_rate(sensordata, s["seat_vel"], 2, dt),
        front_wheel_disp_m=rel(_component(sensordata, s["front_wheel_pos"], 2)),
        rear_wheel_disp_m=rel(_component(sensordata, s["rear_wheel_pos"], 2)),
        # the joint coordinate is the wheel relative to the body: travel is minus it
        front_travel_m=-rel(_component(sensordata, s["front_travel"], 0)),
        rear_travel_m=-rel(_component(sensordata, s["rear_travel"], 0)),
        front_tire_force_n=_component(sensordata, s["tire_front_force"], 0) - static_force[:, :1],
        rear_tire_force_n=_component(sensordata, s["tire_rear_force"], 0) - static_force[:, 1:],
        static_tire_force_n=static_force,
        failure=failure,
    )


QUARTER_CAR = Kind(
    name="quarter_car",
    parameters=vehicle.QUARTER_CAR_PARAMETERS,
    defaults={"ms": 1500.0, "mus": 50.0, "kt": 200000.0, "ct": 876.0},
    required=("ks", "cs"),
    tyres=(Tyre(vehicle.TIRE_ACTUATOR, "kt", "ct"),),
    elements={
        "joint": (vehicle.SUSPENSION_JOINT, vehicle.WHEEL_JOINT),
        "actuator": (vehicle.TIRE_ACTUATOR,),
        "body": (vehicle.SPRUNG_BODY, vehicle.UNSPRUNG_BODY),
    },
    sensors=vehicle.SENSORS,
    metrics=metrics.METRICS,
    extract=_quarter_car,
    ride_metrics=metrics.ride_metrics,
    matrices=linear.quarter_car_matrices,
    exact=lambda params, road_behind: linear.linear_responses(params, road_behind(0.0)),
    default_metric="wk_rms_body_accel",
)

HALF_CAR = Kind(
    name="half_car",
    parameters=vehicle.HALF_CAR_PARAMETERS,
    # a mid-size passenger car in the pitch plane (both wheels of an axle lumped)
    defaults={
        "ms": 1200.0,
        "iy": 1800.0,
        "a": 1.2,
        "b": 1.5,
        "xs": 0.0,
        "mus_f": 80.0,
        "mus_r": 70.0,
        "kt_f": 400000.0,
        "kt_r": 400000.0,
        "ct_f": 200.0,
        "ct_r": 200.0,
    },
    required=("ks_f", "cs_f", "ks_r", "cs_r"),
    tyres=(
        Tyre("tire_front", "kt_f", "ct_f"),
        Tyre("tire_rear", "kt_r", "ct_r", lambda p: p["a"] + p["b"]),
    ),
    elements={
        "joint": ("heave", "pitch", "front_suspension", "rear_suspension"),
        "actuator": ("tire_front", "tire_rear"),
        "body": ("chassis", "front_unsprung", "rear_unsprung"),
        "site": ("cg", "seat", "front_contact", "rear_contact", "road"),
    },
    sensors=(
        "cg_pos",
        "cg_vel",
        "pitch_angle",
        "pitch_rate",
        "seat_vel",
        "front_travel",
        "rear_travel",
        "front_wheel_pos",
        "rear_wheel_pos",
        "tire_front_force",
        "tire_rear_force",
    ),
    metrics=metrics.HALF_CAR_METRICS,
    extract=_half_car,
    ride_metrics=metrics.half_car_metrics,
    matrices=linear.half_car_matrices,
    exact=linear.linear_half_car_responses,
    default_metric="wk_rms_seat_accel",
)

KINDS: dict[str, Kind] = {k.name: k for k in (QUARTER_CAR, HALF_CAR)}


def kind_of(model: mujoco.MjModel) -> Kind:
    """The kind a compiled model declares (KeyError for an unknown kind)."""
    return KINDS[vehicle.kind_of(model)]


def linear_responses(
    kind: Kind, params: Sequence[Mapping[str, float]], road_behind: Callable[[float], object]
) -> object:
    """Exact linear responses of designs of ``kind`` over a road (for checks).

    Args:
        kind: the vehicle kind.
        params: per design, the full parameter set.
        road_behind: distance behind the front wheel (m) -> road input
            (``Scenario.road_input``).
    """
    return kind.exact(list(params), road_behind)
