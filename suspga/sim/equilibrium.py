"""Static equilibrium: where a design rests on a flat road before the run starts.

Every run starts at rest at its own equilibrium, so that responses are measured
from it (the report's convention). Newton's method on qacc(q) = 0 works for any
MJCF of a kind, nonlinear elements included.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np


@dataclass(frozen=True)
class Equilibrium:
    """Static equilibrium of a model on a flat road at the datum.

    Attributes:
        qpos: (nq,) joint positions at rest.
        actuator_forces_n: (nu,) each actuator's force at rest, N: a tyre's is its
            static load (a damper segment's is 0).
        state: (nstate,) the full physics state at rest (``mjSTATE_FULLPHYSICS``).
    """

    qpos: np.ndarray
    actuator_forces_n: np.ndarray
    state: np.ndarray


def static_equilibrium(
    model: mujoco.MjModel,
    data: mujoco.MjData | None = None,
    *,
    tol: float = 1e-12,
    max_iter: int = 20,
    ctrl: np.ndarray | None = None,
) -> Equilibrium:
    """Solves qacc(q) = 0 at zero velocity and zero control (or ``ctrl``) by Newton's
    method.

    The Jacobian d(qacc)/dq comes from central differences of ``mj_forward`` (in
    velocity space: a ball joint's quaternion is turned, not added to); for a linear
    model one iteration is exact, and a nonlinear MJCF (bump stops, progressive
    springs, a linkage's soft loop closures) converges in a few.

    Args:
        model: the compiled model with its parameters written.
        data: scratch data of a model of the same sizes, reset and overwritten (a
            new ``MjData`` costs more than the solve: reuse one); ``None`` makes one.
        tol: stop when max |qacc| (m/s^2) falls below this.
        max_iter: Newton iterations at most.
        ctrl: (nu,) controls held, or None (zero: the flat road at the datum); a
            tyre's kt*h raises the road under it by h.

    Returns:
        The equilibrium.
    """
    data = mujoco.MjData(model) if data is None else data
    mujoco.mj_resetData(model, data)
    data.ctrl[:] = 0.0 if ctrl is None else ctrl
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
        jac = np.empty((model.nv, model.nv))
        for j in range(model.nv):
            dv = np.zeros(model.nv)
            dv[j] = eps
            jac[:, j] = (qacc(_moved(model, q, dv)) - qacc(_moved(model, q, -dv))) / (2 * eps)
        q = _moved(model, q, -np.linalg.solve(jac, a))
    qacc(q)
    state = np.empty(mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_FULLPHYSICS))
    mujoco.mj_getState(model, data, state, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    return Equilibrium(qpos=q.copy(), actuator_forces_n=data.actuator_force.copy(), state=state)


def _moved(model: mujoco.MjModel, q: np.ndarray, dv: np.ndarray) -> np.ndarray:
    """q moved by the velocity-space step dv (nv,): q + dv when every coordinate is a
    slide or hinge angle (nq = nv), else along each joint's own tangent (a ball joint's
    quaternion turned by its rotation vector, ``mj_integratePos``)."""
    if model.nq == model.nv:
        return q + dv
    out = q.copy()
    mujoco.mj_integratePos(model, out, dv, 1.0)
    return out
