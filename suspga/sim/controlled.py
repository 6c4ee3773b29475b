"""Rollouts with a controller in the loop: ``mujoco.batch.Batch`` steps the packs of a
chunk (GIL released; a group of packs per thread, each with its own loop), and between
steps one vectorised NumPy call of the control law sets the command of every car of
every pack of the group at each controller sample.

Everything else is the passive simulator's (:class:`~suspga.sim.rollout.BatchSimulator`):
the parameters written by name, each design from its static equilibrium, the cars
packed several to a model (each its own tree, its joints, actuators and sensors a
block of the pack's arrays), the road replayed through the tyres, the sensors read per
step, a pack in which any car fails simulated again one car per model.

The controller reads what a car's sensors give (``suspga.control.Sensed``): the body's
and the wheel's vertical velocities, the body's acceleration over the last step, the
travel, the tyre's deflection and the actuator's force; here from the simulated state
at the sample, exactly.
"""

from __future__ import annotations

import itertools
from collections import deque
from collections.abc import Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor

import mujoco
import mujoco.batch
import numpy as np

from suspga import control
from suspga.control.compose import actuator_name
from suspga.sim.rollout import FULLPHYSICS, BatchSimulator


class ControlledSimulator(BatchSimulator):
    """A :class:`BatchSimulator` whose kind has a controlled corner (``Kind.controls``).

    The recorded sensor data carry one more column per car: the command in force
    during each step (``<prefix>control_command``).
    """

    def __init__(self, *args, **kwargs):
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
        self._rel_q = int(model.jnt_qposadr[model.joint(corner.joint).id])
        self._wheel_q = int(model.jnt_qposadr[model.joint("wheel_hop").id])
        # the road under the wheel at each step, m (held over the extra step)
        elevation = self.road.elevation_m
        self._road_m = np.append(elevation, elevation[-1]) - elevation[0]
        self._command_column = model.nsensordata
        name = actuator_name(self._prefix) + "_command"
        self._slices[name] = slice(self._command_column, self._command_column + 1)

    def _step_unpacked(
        self,
        models: Sequence[mujoco.MjModel],
        x0: np.ndarray,
        ctrl: np.ndarray,
        designs: Sequence[Mapping[str, float]],
    ) -> tuple[np.ndarray, np.ndarray]:
        """One model per design: packs of one."""
        return self._step_packs(models, (), x0, ctrl, designs)

    def _unusable(self, designs: Sequence[Mapping[str, float]]) -> list[str | None]:
        """Designs whose controller cannot be built (no LQR gain)."""
        return control.law_values(self._spec.law, designs, self._prefix)[1]

    def _step_packs(
        self,
        packs: Sequence[mujoco.MjModel],
        datas: Sequence[mujoco.MjData],
        x0: np.ndarray,
        ctrl: np.ndarray,
        designs: Sequence[Mapping[str, float]],
    ) -> tuple[np.ndarray, np.ndarray]:
        """Steps the packs with the law in the loop: states (npack, nrecord, 1 + nq +
        nv: time, qpos, qvel of a pack after each step) for the failure check, and
        sensor data with each car's command after its sensors (npack, nrecord, size *
        (nsensordata + 1)). A design without a controller (no LQR gain) runs with its
        actuator at 0 and is reported failed.

        The packs split into one group per thread, each group a ``mujoco.batch.Batch``
        of one thread with its own loop: a batch of several threads meets at a barrier
        every step, which a loaded machine (another process on the cores) slows by a
        scheduler slice each time; groups never wait for each other, and each
        simulation's result is the same in any group."""
        npack = len(packs)
        size = len(designs) // npack
        groups = min(self.nthread, npack)
        bounds = [npack * g // groups for g in range(groups + 1)]

        def run(g: int) -> tuple[np.ndarray, np.ndarray]:
            lo, hi = bounds[g], bounds[g + 1]
            return self._step_group(
                packs[lo:hi],
                x0[lo:hi],
                ctrl if ctrl.shape[0] == 1 else ctrl[lo:hi],
                designs[lo * size : hi * size],
            )

        if groups == 1:
            return run(0)
        with ThreadPoolExecutor(groups) as pool:
            parts = list(pool.map(run, range(groups)))
        return tuple(np.concatenate(arrays) for arrays in zip(*parts, strict=True))

    def _step_group(
        self,
        packs: Sequence[mujoco.MjModel],
        x0: np.ndarray,
        ctrl: np.ndarray,
        designs: Sequence[Mapping[str, float]],
    ) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`_step_packs` for one group of packs, on the calling thread: one
        ``Batch.rollout`` per stretch between the instants the law acts (a sample, a
        command taking effect), the road's inputs and the held command given per
        step, every step recorded."""
        npack, single, packed = len(packs), self.model, packs[0]
        size = len(designs) // npack
        nsens, nq, nv, nu = single.nsensordata, single.nq, single.nv, single.nu
        batch = mujoco.batch.Batch(packed, npack, nthread=1)
        batch.set_models(list(packs))
        qpos, qvel, act = batch.bind("qpos"), batch.bind("qvel"), batch.bind("act")
        scratch = mujoco.MjData(packed)
        for p in range(npack):
            mujoco.mj_setState(packs[p], scratch, x0[p], FULLPHYSICS)
            qpos[p], qvel[p] = scratch.qpos, scratch.qvel
            if packed.na:
                act[p] = scratch.act
        # every car's entries picked by column, car-major within a pack (designs in order)
        cars = np.arange(size)

        def per_car(array: np.ndarray, columns: np.ndarray) -> np.ndarray:
            return array[..., columns].reshape(npack * size)

        rel_q, wheel_q = cars * nq + self._rel_q, cars * nq + self._wheel_q
        rel_v, wheel_v = cars * nv + self._rel_dof, cars * nv + self._wheel_dof
        command_u = cars * nu + self._actuator
        lag = int(single.actuator_actadr[self._actuator])  # its force's state, or -1
        force_act = cars * single.na + lag
        q0_rel, q0_wheel = per_car(qpos, rel_q), per_car(qpos, wheel_q)
        law = self._spec.law
        values, why = control.law_values(law, designs, self._prefix)
        off = np.array([w is not None for w in why])
        dt = single.opt.timestep
        nrecord = self.nrecord
        # the recorded run: states after each step, sensors before it (as mj_step)
        state = np.empty((npack, nrecord, mujoco.mj_stateSize(packed, FULLPHYSICS)))
        sensors = np.empty((npack, nrecord, packed.nsensordata))
        held = np.empty((npack * size, nrecord))
        # the road's inputs per step, the command columns set per stretch
        inputs = np.zeros((npack, nrecord, packed.nu))
        tyres = [i * nu + t for i in range(size) for t in self._tyre_ids]
        inputs[:, :, tyres] = ctrl[:, :, tyres]
        samples = range(0, nrecord, self._every)
        changes = {k + self._delay for k in samples if k + self._delay < nrecord}
        instants = sorted({*samples, *changes, nrecord})
        current = control.initial_command(law, values)
        pending: deque[tuple[int, np.ndarray]] = deque()
        for k, end in itertools.pairwise(instants):
            if k % self._every == 0:  # a sample: the state at t_k
                v_wheel = per_car(qvel, wheel_v)
                v_body = v_wheel + per_car(qvel, rel_v)
                if k == 0:
                    a_body = np.zeros_like(v_body)
                else:  # the mean over the last step: from the state at t_{k-1}
                    before = x0 if k == 1 else state[:, k - 2]
                    v_before = before[:, 1 + packed.nq : 1 + packed.nq + packed.nv]
                    v_body_before = per_car(v_before, wheel_v) + per_car(v_before, rel_v)
                    a_body = (v_body - v_body_before) / dt
                sensed = control.Sensed(
                    v_body=v_body,
                    v_wheel=v_wheel,
                    a_body=a_body,
                    travel=per_car(qpos, rel_q) - q0_rel,
                    tire_deflection=per_car(qpos, wheel_q) - q0_wheel - self._road_m[k],
                    actuator_force=per_car(act, force_act) if lag >= 0 else current,
                )
                wanted = np.where(off, 0.0, control.command(law, values, sensed))
                pending.append((k + self._delay, wanted))
            while pending and pending[0][0] <= k:
                current = pending.popleft()[1]
            inputs[:, k:end, command_u] = current.reshape(npack, 1, size)
            held[:, k:end] = current[:, None]
            run = batch.rollout(
                end - k,
                inputs[:, k:end],
                record=(FULLPHYSICS, "sensordata"),
            )
            state[:, k:end], sensors[:, k:end] = run[FULLPHYSICS], run["sensordata"]
        out = np.empty((npack, nrecord, size, nsens + 1))
        out[..., :nsens] = sensors.reshape(npack, nrecord, size, nsens)
        out[..., nsens] = held.reshape(npack, size, nrecord).transpose(0, 2, 1)
        return state, out.reshape(npack, nrecord, size * (nsens + 1))
