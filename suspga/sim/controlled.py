"""Rollouts with a controller in the loop: ``mujoco.batch.Batch`` steps every design of
a chunk on the thread pool (GIL released, bit-identical to a serial loop at any thread
count), and between steps one vectorised NumPy call of the control law sets every
design's command at each controller sample.

Everything else is the passive simulator's (:class:`~suspga.sim.rollout.BatchSimulator`):
the parameters written by name, each design from its static equilibrium, the road
replayed through the tyres, the sensors read per step. Designs run one model each (no
packing): the law reads each car's own state.

The controller reads what a car's sensors give: the body's and the wheel's vertical
velocities (an accelerometer integrated, a wheel-hub sensor), here the state at the
sample, exactly.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Mapping, Sequence

import mujoco
import mujoco.batch
import numpy as np

from suspga import control
from suspga.control.compose import actuator_name
from suspga.sim.rollout import FULLPHYSICS, SINGULAR, BatchSimulator, _failure


class ControlledSimulator(BatchSimulator):
    """A :class:`BatchSimulator` whose kind has controlled corners (``Kind.controls``).

    The recorded sensor data carry one more column per controlled corner: the command
    in force during each step (``<prefix>control_command``).
    """

    def __init__(self, *args, **kwargs):
        kwargs["packer"] = None
        super().__init__(*args, **kwargs)
        model = self.model
        dt = model.opt.timestep
        (self._prefix, self._spec), *_ = self.kind.controls
        self._every = max(1, round(1.0 / (self._spec.rate_hz * dt)))
        self._delay = round(self._spec.delay_s / dt)
        self._actuator = model.actuator(actuator_name(self._prefix)).id
        corner = next(c for c in self.kind.corners if c.prefix == self._prefix)
        self._rel_dof = int(model.jnt_dofadr[model.joint(corner.joint).id])
        self._wheel_dof = int(model.jnt_dofadr[model.joint("wheel_hop").id])
        self._command_column = model.nsensordata
        name = actuator_name(self._prefix) + "_command"
        self._slices[name] = slice(self._command_column, self._command_column + 1)

    def pack_size_for(self, n: int) -> int:
        return 1

    def _record(
        self, full: Sequence[Mapping[str, float]]
    ) -> tuple[np.ndarray, np.ndarray, tuple[str | None, ...]]:
        n = len(full)
        models = self._models_for(n)
        x0, static_force, singular = self._equilibria(models, full)
        road_ctrl, offsets = self._controls(full)  # (n or 1, nrecord, nu)
        sensordata, state = self._run(models, full, x0, road_ctrl)
        failure = [
            SINGULAR if i in singular else _failure(state[i], sensordata[i], self._clock)
            for i in range(n)
        ]
        layout = sensordata[:, :, None, :]
        self._at_samples(layout, offsets, n)
        return layout, static_force, tuple(failure)

    def _run(
        self,
        models: Sequence[mujoco.MjModel],
        full: Sequence[Mapping[str, float]],
        x0: np.ndarray,
        road_ctrl: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray]:
        """Steps the designs with the law in the loop: sensor data with the command
        column (n, nstep + 1, nsensordata + 1) and a state record (n, nstep + 1,
        1 + nq + nv: time, qpos, qvel after each step) for the failure check."""
        n, model = len(full), self.model
        batch = mujoco.batch.Batch(model, n, nthread=self.nthread)
        batch.set_models(list(models))
        scratch = mujoco.MjData(model)
        qpos, qvel, act = batch.bind("qpos"), batch.bind("qvel"), batch.bind("act")
        for i in range(n):
            mujoco.mj_setState(models[i], scratch, x0[i], FULLPHYSICS)
            qpos[i], qvel[i] = scratch.qpos, scratch.qvel
            if model.na:
                act[i] = scratch.act
        ctrl, sensors, clock = batch.bind("ctrl"), batch.bind("sensordata"), batch.bind("time")
        law = self._spec.law
        values = {
            name: np.array([d[self._prefix + name] for d in full])
            for name in control.parameter_names(law)
        }
        nsens = model.nsensordata
        out = np.empty((n, self.nrecord, nsens + 1))
        state = np.empty((n, self.nrecord, 1 + model.nq + model.nv))
        current = control.initial_command(law, values)
        pending: deque[tuple[int, np.ndarray]] = deque()
        tyres = self._tyre_ids
        a = self._actuator
        for k in range(self.nrecord):
            if k % self._every == 0:  # a sample: the state at t_k
                v_wheel = qvel[:, self._wheel_dof].copy()
                v_body = v_wheel + qvel[:, self._rel_dof]
                pending.append((k + self._delay, control.command(law, values, v_body, v_wheel)))
            while pending and pending[0][0] <= k:
                current = pending.popleft()[1]
            ctrl[:, tyres] = road_ctrl[:, k, tyres]
            ctrl[:, a] = current
            batch.step()
            out[:, k, :nsens] = sensors
            out[:, k, nsens] = current
            state[:, k, 0] = clock
            state[:, k, 1 : 1 + model.nq] = qpos
            state[:, k, 1 + model.nq :] = qvel
        return out, state
