"""The ``lqr`` law's gain: full state feedback for a quarter car, solved per design from
its own linear model with ``scipy.linalg.solve_continuous_are``.

The plant is the design's corner with its passive spring and no passive damper (the
actuator replaces it): the quarter car itself, or on the seat, half and full cars the
corner's own quarter car (``Corner.quarter_car``: its spring, tyre and unsprung mass
and the sprung mass its spring carries at rest), so that each corner's controller is
decentralised, reading its own corner's state as the quarter car's does. The state
x = [travel, v_body, tire_deflection, v_wheel, F] from static equilibrium (m, m/s, N;
travel = x_s - x_w, tire_deflection = x_w - zg, F the actuator's force along the
extension), the input the actuator's command u (N) and the
road's velocity zg' the disturbance::

    x' = A x + B u + E zg'
    a_body = (-ks travel + F) / ms
    F' = (u - F) / tau             (tau = 1 / (2 pi bandwidth_hz); F = u without a lag)

The cost J = integral of q_a a_body^2 + q_t travel^2 + q_l (kt tire_deflection)^2 + r u^2
(the tyre's load through its stiffness; its damping term rides on the road's velocity,
which no feedback can weigh). With the actuator's lag in the model the gain knows how
late its force comes, and reads the force (the actuator's load cell); without a lag F =
u, the state is the first four and a_body couples x and u, so the Riccati equation is
solved with that cross term (``s``). K = R^-1 (B^T P + N^T), u = -K x. The gain is the
continuous-time optimum: the sampling, the delay and the force limit are left out of
it, and what they cost shows in the run.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

import numpy as np
from scipy.linalg import solve_continuous_are

PLANT = ("ks", "kt", "ct", "ms", "mus")  # the design's numbers the gain needs
NSTATE = 5  # travel, v_body, tire_deflection, v_wheel, actuator force


def plant(params: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray]:
    """The quarter car's state matrix A (4, 4) and force input B (4,) without a
    passive damper (the force applied as it is commanded)."""
    ks, kt, ct, ms, mus = (float(params[k]) for k in PLANT)
    a = np.array(
        [
            [0.0, 1.0, 0.0, -1.0],
            [-ks / ms, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
            [ks / mus, 0.0, -kt / mus, -ct / mus],
        ]
    )
    b = np.array([0.0, 1.0 / ms, 0.0, -1.0 / mus])
    return a, b


def lagged_plant(params: Mapping[str, float], tau: float) -> tuple[np.ndarray, np.ndarray]:
    """The plant with the actuator's first-order lag of time constant ``tau`` (s): A
    (5, 5) and the command's input B (5,)."""
    a4, b4 = plant(params)
    a = np.zeros((NSTATE, NSTATE))
    a[:4, :4], a[:4, 4], a[4, 4] = a4, b4, -1.0 / tau
    b = np.zeros(NSTATE)
    b[4] = 1.0 / tau
    return a, b


def gain(
    params: Mapping[str, float],
    prefix: str = "",
    plant_of: Callable[[Mapping[str, float]], Mapping[str, float]] | None = None,
) -> np.ndarray:
    """The state feedback gain K (5,) of one design (u = -K x, N per unit of state;
    its last entry, on the actuator's force, 0 without a lag).

    Args:
        params: the design's numbers: the law's weights (``<prefix>weight_body_accel``
            ...) and its ``<prefix>bandwidth_hz``, and :data:`PLANT` (or what
            ``plant_of`` reads).
        prefix: the corner's parameter prefix.
        plant_of: the design's parameters -> the corner's :data:`PLANT` numbers
            (``Corner.quarter_car``); None: ``params`` holds them.

    Raises:
        ValueError: the weights give no stabilising solution (a force weight and a
            body-acceleration weight both 0, or a Riccati equation scipy cannot solve).
    """
    q_a, q_t, q_l, r = (
        float(params[prefix + k])
        for k in ("weight_body_accel", "weight_travel", "weight_tire_load", "weight_force")
    )
    bandwidth = float(params.get(prefix + "bandwidth_hz", 0.0))
    corner = params if plant_of is None else plant_of(params)
    ks, kt, ms = float(corner["ks"]), float(corner["kt"]), float(corner["ms"])
    # a_body = c_acc x (+ d_acc u without a lag)
    c_acc = np.array([-ks / ms, 0.0, 0.0, 0.0, 1.0 / ms])
    weights = np.diag([q_t, 0.0, q_l * kt**2, 0.0, 0.0])
    if bandwidth > 0:
        a, b = lagged_plant(corner, 1.0 / (2 * np.pi * bandwidth))
        q, rr, n = q_a * np.outer(c_acc, c_acc) + weights, r, np.zeros(NSTATE)
        if not rr > 0:
            raise ValueError("the force weight is 0: an actuator with a lag needs one")
    else:
        a, b = plant(corner)
        c4, d_acc = c_acc[:4], c_acc[4]
        q = q_a * np.outer(c4, c4) + weights[:4, :4]
        rr, n = q_a * d_acc**2 + r, q_a * d_acc * c4
        if not rr > 0:
            raise ValueError("the force and body-acceleration weights are both 0: no gain")
    try:
        p = solve_continuous_are(a, b[:, None], q, np.array([[rr]]), s=n[:, None])
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise ValueError(f"the Riccati equation has no stabilising solution ({exc})") from None
    k = (b @ p + n) / rr
    closed = np.linalg.eigvals(a - np.outer(b, k))
    if not (np.all(np.isfinite(k)) and np.all(closed.real < 0)):
        raise ValueError("the Riccati solution does not stabilise the corner")
    return np.pad(k, (0, NSTATE - len(k)))


def gains(
    designs: Sequence[Mapping[str, float]],
    prefix: str = "",
    plant_of: Callable[[Mapping[str, float]], Mapping[str, float]] | None = None,
) -> tuple[np.ndarray, list[str | None]]:
    """Every design's gain, (n, 5), and per design None or why it has none (its gain
    is then 0: the design is reported failed); ``plant_of`` as :func:`gain`."""
    out = np.zeros((len(designs), NSTATE))
    why: list[str | None] = [None] * len(designs)
    for i, d in enumerate(designs):
        try:
            out[i] = gain(d, prefix, plant_of)
        except ValueError as exc:
            why[i] = f"no LQR gain: {exc}"
    return out, why
