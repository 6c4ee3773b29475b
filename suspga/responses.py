"""Time histories of a batch of designs, as the metrics consume them.

One dataclass per vehicle kind. Every array is (n, nstep) in SI units unless said
otherwise, sample k at t_k = k*dt (before step k: MuJoCo computes sensors before
integrating), displacements and forces measured from static equilibrium.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import TypeVar

import numpy as np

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


@dataclass(frozen=True)
class Responses:
    """Quarter-car responses.

    Attributes:
        time_s: (nstep,) sample times, s.
        body_disp_m: sprung-mass displacement z1, m.
        wheel_disp_m: unsprung-mass displacement z2, m.
        body_accel_mps2: sprung-mass acceleration z1'', m/s^2.
        susp_travel_m: suspension deflection z1 - z2, m.
        tire_force_n: tyre force change from the static load, N.
        static_tire_force_n: (n,) static tyre load, N.
        failure: per design, ``None`` or why its rollout is not usable.
    """

    time_s: np.ndarray
    body_disp_m: np.ndarray
    wheel_disp_m: np.ndarray
    body_accel_mps2: np.ndarray
    susp_travel_m: np.ndarray
    tire_force_n: np.ndarray
    static_tire_force_n: np.ndarray
    failure: tuple[str | None, ...]

    def __len__(self) -> int:
        return len(self.failure)

    def row(self, i: int) -> Responses:
        """Design i alone, as a batch of one (copies)."""
        return take_row(self, i)


@dataclass(frozen=True)
class HalfCarResponses:
    """Half-car (pitch-plane) responses. Pitch is positive nose down (rad); travel is
    the suspension's compression (body point minus wheel), m.

    Attributes:
        time_s: (nstep,) sample times, s.
        heave_m: CG displacement z, m.
        pitch_rad: pitch angle theta, rad.
        heave_accel_mps2: CG vertical acceleration, m/s^2.
        pitch_accel_radps2: pitch acceleration, rad/s^2.
        seat_accel_mps2: vertical acceleration at the seat point, m/s^2.
        front_wheel_disp_m, rear_wheel_disp_m: wheel (contact point) displacements, m.
        front_travel_m, rear_travel_m: suspension travel, m.
        front_tire_force_n, rear_tire_force_n: tyre force change from the static load, N.
        static_tire_force_n: (n, 2) static front and rear tyre loads, N.
        failure: per design, ``None`` or why its rollout is not usable.
    """

    time_s: np.ndarray
    heave_m: np.ndarray
    pitch_rad: np.ndarray
    heave_accel_mps2: np.ndarray
    pitch_accel_radps2: np.ndarray
    seat_accel_mps2: np.ndarray
    front_wheel_disp_m: np.ndarray
    rear_wheel_disp_m: np.ndarray
    front_travel_m: np.ndarray
    rear_travel_m: np.ndarray
    front_tire_force_n: np.ndarray
    rear_tire_force_n: np.ndarray
    static_tire_force_n: np.ndarray
    failure: tuple[str | None, ...]

    def __len__(self) -> int:
        return len(self.failure)

    def row(self, i: int) -> HalfCarResponses:
        """Design i alone, as a batch of one (copies)."""
        return take_row(self, i)
