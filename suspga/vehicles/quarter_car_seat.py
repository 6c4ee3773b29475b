"""The quarter car with a driver seat: the report's quarter car plus a seat-and-occupant
mass on a cushion spring and damper over the body, with ISO 2631 comfort at the seat.

MJCF: ``mjcf/quarter_car_seat/`` (the quarter car's names plus body ``seat`` on joint
``cushion``). Coordinates z1 (body), z2 (wheel), z3 (seat) from static equilibrium::

    ms z1''     = -ks (z1 - z2) - cs (z1' - z2') + kc (z3 - z1) + cc (z3' - z1')
    mus z2''    =  ks (z1 - z2) + cs (z1' - z2') - kt (z2 - zg) - ct (z2' - zg')
    m_seat z3'' = -kc (z3 - z1) - cc (z3' - z1')
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np

from suspga.ride import statistics as st
from suspga.vehicles import quarter_car as qc
from suspga.vehicles.base import (
    GRAVITY_MPS2,
    BatchRows,
    Box,
    Kind,
    Parameter,
    Plot,
    Readout,
    Rig,
    Signal,
    Spring,
    body_frequency_hz,
    body_mass,
    joint_damping,
    joint_stiffness,
    linear_run,
    registry,
    second_order_state_space,
)
from suspga.vehicles.components import sensor_fields

PARAMETERS = registry(
    *qc.PARAMETERS.values(),
    Parameter("m_seat", "seat_mass", "kg", "seat and occupant mass", body_mass("seat"),
              structural=True),
    Parameter("ks_seat", "seat_stiffness", "N/m", "seat cushion stiffness",
              joint_stiffness("cushion")),
    Parameter("cs_seat", "seat_damping", "N.s/m", "seat cushion damping",
              joint_damping("cushion")),
)  # fmt: skip

METRICS: dict[str, str] = {
    **qc.METRICS,
    "max_abs_seat_accel": "m/s^2",
    "rms_seat_accel": "m/s^2",
    "wk_rms_seat_accel": "m/s^2",
    "vdv_seat": "m/s^1.75",
    "max_abs_seat_travel": "m",
    "rms_seat_travel": "m",
    "seat_freq_hz": "Hz",
}


@dataclass(frozen=True)
class SeatCarResponses(BatchRows):
    """Responses of the quarter car with a seat, (n, nstep) each, from static equilibrium.

    Attributes:
        time_s: (nstep,) sample times, s.
        timestep_s: dt, s.
        body_disp_m, wheel_disp_m, seat_disp_m: z1, z2, z3, m.
        body_accel_mps2, seat_accel_mps2: z1'' and z3'', m/s^2.
        susp_travel_m: suspension deflection z1 - z2, m.
        seat_travel_m: cushion deflection z3 - z1, m.
        tire_force_n: tyre force change from the static load, N.
        static_tire_force_n: (n,) static tyre load, N.
        failure: per design, ``None`` or why its rollout is not usable.
        susp_velocity_mps, tire_load_n, damper_force_n, spring_force_n, stop_force_n:
            the corner's fields as the quarter car's (None unless recorded).
    """

    time_s: np.ndarray
    timestep_s: float
    body_disp_m: np.ndarray
    wheel_disp_m: np.ndarray
    seat_disp_m: np.ndarray
    body_accel_mps2: np.ndarray
    seat_accel_mps2: np.ndarray
    susp_travel_m: np.ndarray
    seat_travel_m: np.ndarray
    tire_force_n: np.ndarray
    static_tire_force_n: np.ndarray
    failure: tuple[str | None, ...]
    susp_velocity_mps: np.ndarray | None = None
    tire_load_n: np.ndarray | None = None
    damper_force_n: np.ndarray | None = None
    spring_force_n: np.ndarray | None = None
    stop_force_n: np.ndarray | None = None


def extract(r: Readout) -> SeatCarResponses:
    """Responses from the MJCF's sensors."""
    body_accel, seat_accel = r.rate("body_vel", 2), r.rate("seat_vel", 2)
    return SeatCarResponses(
        time_s=r.time_s,
        timestep_s=r.timestep_s,
        body_disp_m=r.change("body_pos", 2),
        wheel_disp_m=r.change("wheel_pos"),
        seat_disp_m=r.change("seat_pos", 2),
        body_accel_mps2=body_accel,
        seat_accel_mps2=seat_accel,
        susp_travel_m=r.change("susp_travel"),
        seat_travel_m=r.change("seat_travel"),
        tire_force_n=qc.dynamic_tire_force(r),
        static_tire_force_n=r.static_force_n[:, 0],
        failure=r.failure,
        **sensor_fields(r, CORNERS),
    )


# the suspension between body and wheel, the quarter car's (where a controller attaches;
# its spring carries the body and the seat)
CORNERS = (
    replace(
        qc.CORNERS[0],
        static_load=lambda values: (values["ms"] + values["m_seat"]) * GRAVITY_MPS2,
    ),
)


def ride_metrics(
    responses: SeatCarResponses,
    params: Sequence[Mapping[str, float]],
    *,
    body_freq: str = "spring",
) -> dict[str, np.ndarray]:
    """Every metric of :data:`METRICS`, (n,) each; NaN for failed designs. The body
    frequency counts the seat and occupant as part of the sprung mass."""
    r = responses
    out = qc.body_metrics(
        r.body_accel_mps2,
        r.body_disp_m,
        r.susp_travel_m,
        r.tire_force_n / r.static_tire_force_n[:, None],
        r.timestep_s,
    )
    ks, kt, ms, mus, m_seat, ks_seat = qc.columns(
        params, "ks", "kt", "ms", "mus", "m_seat", "ks_seat"
    )
    out["body_freq_hz"] = qc.body_frequencies_hz(ks, kt, ms + m_seat, mus, body_freq)
    wk_rms, vdv, _ = st.vertical_comfort(r.seat_accel_mps2, r.timestep_s)
    out |= {
        "max_abs_seat_accel": st.max_abs(r.seat_accel_mps2),
        "rms_seat_accel": st.rms(r.seat_accel_mps2),
        "wk_rms_seat_accel": wk_rms,
        "vdv_seat": vdv,
        "max_abs_seat_travel": st.max_abs(r.seat_travel_m),
        "rms_seat_travel": st.rms(r.seat_travel_m),
        "seat_freq_hz": body_frequency_hz(ks_seat, m_seat),
    }
    return st.blank_failed({name: out[name] for name in METRICS}, r.failure)


def matrices(p: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray]:
    """State space (A (6, 6), B (6, 2)): x = [z1, z2, z3, z1', z2', z3'], u = [zg, zg']."""
    m = np.diag([p["ms"], p["mus"], p["m_seat"]])
    suspension = np.array([1.0, -1.0, 0.0])  # z1 - z2
    cushion = np.array([-1.0, 0.0, 1.0])  # z3 - z1
    k = p["ks"] * np.outer(suspension, suspension) + p["ks_seat"] * np.outer(cushion, cushion)
    c = p["cs"] * np.outer(suspension, suspension) + p["cs_seat"] * np.outer(cushion, cushion)
    k[1, 1] += p["kt"]
    c[1, 1] += p["ct"]
    input_k = np.array([[0.0], [p["kt"]], [0.0]])
    input_c = np.array([[0.0], [p["ct"]], [0.0]])
    return second_order_state_space(m, c, k, input_k, input_c)


def exact(
    params: Sequence[Mapping[str, float]], road_behind: Callable[[float], object]
) -> SeatCarResponses:
    """Exact responses of the linear car with its seat, from static equilibrium.

    Args:
        params: per design, the quarter car's parameters and ``m_seat, ks_seat, cs_seat``.
        road_behind: distance behind the front wheel (m) -> road input (``RoadInput``).
    """
    road = road_behind(0.0)
    t = road.time_s
    u = np.column_stack([road.elevation_m, road.velocity_mps])
    rows = []
    for p in params:
        x, xdot = linear_run(*matrices(p), u, t)
        z1, z2, z3 = x[:, 0], x[:, 1], x[:, 2]
        tire = p["kt"] * (u[:, 0] - z2) + p["ct"] * (u[:, 1] - x[:, 4])
        rows.append((z1, z2, z3, xdot[:, 3], xdot[:, 5], z1 - z2, z3 - z1, tire))
    names = (
        "body_disp_m", "wheel_disp_m", "seat_disp_m", "body_accel_mps2", "seat_accel_mps2",
        "susp_travel_m", "seat_travel_m", "tire_force_n",
    )  # fmt: skip
    cols = (np.array(col) for col in zip(*rows, strict=True))
    return SeatCarResponses(
        time_s=t,
        timestep_s=road.timestep_s,
        **dict(zip(names, cols, strict=True)),
        static_tire_force_n=np.array(
            [(p["ms"] + p["mus"] + p["m_seat"]) * GRAVITY_MPS2 for p in params]
        ),
        failure=(None,) * len(params),
    )


SIGNALS = (
    *qc.SIGNALS,
    Signal("seat", "seat_disp_m", "m", "seat displacement z3"),
    Signal("seat_acc", "seat_accel_mps2", "m/s^2", "seat acceleration"),
    Signal("seat_travel", "seat_travel_m", "m", "cushion deflection z3 - z1"),
)
PLOTS = (
    Plot("fig8_10_displacement", "Body displacement z1 (m)", ("z1",), compared=True, road=True),
    Plot("seat_acceleration", "Seat and body acceleration (m/s^2)", ("seat_acc", "z1_acc")),
    Plot(
        "travel",
        "Suspension travel and cushion deflection (m)",
        ("travel", "seat_travel"),
        group="Wheel",
    ),
    Plot("tire_force", "Tyre force change (N)", ("tire_force",), group="Wheel"),
)

SEAT_HEIGHT_M = 0.45  # the seat above the body's centre, as drawn
SEAT_SIZE_M = (0.5, 0.5, 0.2)


def rig(
    responses: SeatCarResponses, index: int, params: Mapping[str, float], x_m: np.ndarray
) -> Rig:
    """The replay: the quarter car's, with the seat on its cushion above the body."""
    base = qc.rig(responses, index, params, x_m)
    body = base.boxes[0]
    seat_z = body.z + SEAT_HEIGHT_M + (responses.seat_disp_m[index] - responses.body_disp_m[index])
    bottom = -SEAT_SIZE_M[2] / 2
    seat = Box("seat", SEAT_SIZE_M, bottom, x_m, seat_z, body.pitch, rgb=(0.7, 0.35, 0.3))
    cushion = Spring(x_m, body.z + body.bottom + body.size[2], seat_z + bottom)
    return Rig(boxes=(body, seat), wheels=base.wheels, springs=(*base.springs, cushion))


KIND = Kind(
    name="quarter_car_seat",
    description="the quarter car with a seat and occupant on a cushion over the body",
    parameters=PARAMETERS,
    defaults={
        "ms": 1500.0,
        "mus": 50.0,
        "kt": 200000.0,
        "ct": 876.0,
        "m_seat": 80.0,
        "ks_seat": 60000.0,
        "cs_seat": 1500.0,
    },
    required=("ks", "cs"),
    tyres=qc.KIND.tyres,
    elements={
        **qc.KIND.elements,
        "joint": ("suspension", "wheel_hop", "cushion"),
        "body": ("sprung", "unsprung", "seat"),
    },
    sensors=(*qc.KIND.sensors, "seat_pos", "seat_vel", "seat_travel"),
    metrics=METRICS,
    extract=extract,
    ride_metrics=ride_metrics,
    body_freq_methods=qc.BODY_FREQ_METHODS,
    matrices=matrices,
    exact=exact,
    default_metric="wk_rms_seat_accel",
    signals=SIGNALS,
    plots=PLOTS,
    rig=rig,
    population_axes=qc.KIND.population_axes,
    comparison=qc.HARDER,
    corners=CORNERS,
)
