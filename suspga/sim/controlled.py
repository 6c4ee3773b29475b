"""Rollouts with controllers in the loop: ``mujoco.batch.Batch`` runs the packs of a
chunk (a group of packs per thread, each with its own loop; GIL released), one
``Batch.rollout`` per stretch between the instants a law acts, and at each controller
sample one vectorised NumPy call of each corner's law sets the command of every car of
the group.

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
from dataclasses import dataclass

import mujoco
import mujoco.batch
import numpy as np

from suspga import control
from suspga.control.compose import actuator_name
from suspga.sim.rollout import FULLPHYSICS, BatchSimulator
from suspga.vehicles.components.corner import Corner


@dataclass(frozen=True)
class _Corner:
    """A controlled corner as the simulator drives it: the kind's corner, its
    controller, the actuator's index, the suspension joint's dof and qpos addresses and
    its sign (+1: the coordinate is the extension), the bodies either side of it (the
    body's, the wheel's), and its controller's period and delay in steps."""

    corner: Corner
    spec: control.ControlSpec
    actuator: int
    dof: int
    qpos: int
    sign: float
    body: int
    wheel: int
    joint: int
    every: int
    delay: int

    @property
    def prefix(self) -> str:
        return self.corner.prefix


class ControlledSimulator(BatchSimulator):
    """A :class:`BatchSimulator` whose kind has controlled corners (``Kind.controls``).

    The recorded sensor data carry one more column per car and controlled corner: the
    command in force during each step (``<prefix>control_command``).

    What a corner's controller reads: the body's vertical velocity at the corner (the
    body-side body's point at the suspension joint's anchor) and the wheel's (the
    wheel-side body's, at the same point), each the z row of its Jacobian at the
    design's rest times the velocities (exact for the slide-joint quarter cars, the
    small-angle value for a pitching or rolling body, as the linear models define
    it); their difference is the joint's extension rate.
    """

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        model = self.model
        dt = model.opt.timestep
        corners = {c.prefix: c for c in self.kind.corners}
        self._corners = []
        for j, (prefix, spec) in enumerate(self.kind.controls):
            corner = corners[prefix]
            joint = model.joint(corner.joint).id
            child = int(model.jnt_bodyid[joint])
            parent = int(model.body_parentid[child])
            body, wheel = (child, parent) if corner.sign > 0 else (parent, child)
            self._corners.append(
                _Corner(
                    corner, spec, model.actuator(actuator_name(prefix)).id,
                    int(model.jnt_dofadr[joint]), int(model.jnt_qposadr[joint]),
                    corner.sign, body, wheel, joint,
                    max(1, round(1.0 / (spec.rate_hz * dt))), round(spec.delay_s / dt),
                )
            )  # fmt: skip
            name = actuator_name(prefix) + "_command"
            self._slices[name] = slice(model.nsensordata + j, model.nsensordata + j + 1)
        self._tyre_of = {t.actuator: t for t in self.kind.tyres}

    def _road_under(
        self, c: _Corner, designs: Sequence[Mapping[str, float]]
    ) -> tuple[np.ndarray, np.ndarray]:
        """The roads under a controlled corner's tyre at each step, m (held over the
        extra step), from their height at the start: on a rear axle the delayed road
        (its delay a design's wheelbase), on a two-track road the corner's path. Each
        distinct road once: (roads (r, nstep + 1), each design's row (n,))."""
        tyre = self._tyre_of[c.corner.tyre]
        keys = [(tyre.behind(d), tyre.track) for d in designs]
        distinct = list(dict.fromkeys(keys))
        rows = []
        for behind, track in distinct:
            road = self.road if behind == 0 and track is None else self._road_at(behind, track)
            rows.append(np.append(road.elevation_m, road.elevation_m[-1]) - road.elevation_m[0])
        return np.array(rows), np.array([distinct.index(k) for k in keys])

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
        why: list[str | None] = [None] * len(designs)
        for c in self._corners:
            for i, w in enumerate(control.law_values(c.spec.law, designs, c.prefix,
                                                     c.corner.quarter_car)[1]):  # fmt: skip
                why[i] = why[i] or w
        return why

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
        ``Batch.rollout`` per stretch between the instants a law acts (a sample, a
        command taking effect), the road's inputs and the held commands given per
        step, every step recorded."""
        npack, single, packed = len(packs), self.model, packs[0]
        size = len(designs) // npack
        ncar = npack * size
        nsens, nq, nv, nu = single.nsensordata, single.nq, single.nv, single.nu
        batch = mujoco.batch.Batch(packed, npack, nthread=1)
        batch.set_models(list(packs))
        qpos, qvel, act = batch.bind("qpos"), batch.bind("qvel"), batch.bind("act")
        scratch = mujoco.MjData(packed)
        ncorner = len(self._corners)
        # per car and corner, the z rows of the body's and the wheel's Jacobians (nv,)
        rows = np.zeros((2, ncorner, ncar, nv))
        jac = np.zeros((3, packed.nv))
        for p in range(npack):
            mujoco.mj_setState(packs[p], scratch, x0[p], FULLPHYSICS)
            qpos[p], qvel[p] = scratch.qpos, scratch.qvel
            if packed.na:
                act[p] = scratch.act
            mujoco.mj_forward(packs[p], scratch)
            for j, c in enumerate(self._corners):
                for i in range(size):
                    anchor = scratch.xanchor[i * single.njnt + c.joint]
                    for side, body in enumerate((c.body, c.wheel)):
                        # a pack's bodies: the world, then each car's but the world
                        body_id = body and 1 + i * (single.nbody - 1) + body - 1
                        mujoco.mj_jac(packs[p], scratch, jac, None, anchor, body_id)
                        rows[side, j, p * size + i] = jac[2, i * nv : (i + 1) * nv]
        # every car's entries picked by column, car-major within a pack (designs in order)
        cars = np.arange(size)

        def per_car(array: np.ndarray, columns: np.ndarray) -> np.ndarray:
            return array[..., columns].reshape(ncar)

        def car_blocks(array: np.ndarray, width: int) -> np.ndarray:
            return array[:, : size * width].reshape(ncar, width)

        q0 = car_blocks(np.asarray(qpos), nq).copy()
        laws = []
        for c in self._corners:
            values, why = control.law_values(c.spec.law, designs, c.prefix, c.corner.quarter_car)
            lag = int(single.actuator_actadr[c.actuator])  # its force's state, or -1
            laws.append((values, np.array([w is not None for w in why]), lag))
        roads = [self._road_under(c, designs) for c in self._corners]
        dt = single.opt.timestep
        nrecord = self.nrecord
        # the recorded run: states after each step, sensors before it (as mj_step)
        state = np.empty((npack, nrecord, mujoco.mj_stateSize(packed, FULLPHYSICS)))
        sensors = np.empty((npack, nrecord, packed.nsensordata))
        held = np.empty((ncorner, ncar, nrecord))
        # the road's inputs per step, the command columns set per stretch
        inputs = np.zeros((npack, nrecord, packed.nu))
        tyres = [i * nu + t for i in range(size) for t in self._tyre_ids]
        inputs[:, :, tyres] = ctrl[:, :, tyres]
        instants = {nrecord}
        for c in self._corners:
            samples = range(0, nrecord, c.every)
            instants |= {*samples, *(k + c.delay for k in samples if k + c.delay < nrecord)}
        current = [control.initial_command(c.spec.law, v) for c, (v, _, _) in zip(
            self._corners, laws, strict=True)]  # fmt: skip
        pending: list[deque[tuple[int, np.ndarray]]] = [deque() for _ in self._corners]
        for k, end in itertools.pairwise(sorted(instants)):
            velocities = car_blocks(np.asarray(qvel), nv)
            for j, (c, (values, off, lag)) in enumerate(zip(self._corners, laws, strict=True)):
                if k % c.every == 0:  # a sample: the state at t_k
                    v_body = np.einsum("ij,ij->i", rows[0, j], velocities)
                    v_wheel = np.einsum("ij,ij->i", rows[1, j], velocities)
                    if k == 0:
                        a_body = np.zeros(ncar)
                    else:  # the mean over the last step: from the state at t_{k-1}
                        before = x0 if k == 1 else state[:, k - 2]
                        v_before = car_blocks(before[:, 1 + packed.nq :], nv)
                        a_body = (v_body - np.einsum("ij,ij->i", rows[0, j], v_before)) / dt
                    moved = car_blocks(np.asarray(qpos), nq) - q0
                    sensed = control.Sensed(
                        v_body=v_body,
                        v_wheel=v_wheel,
                        a_body=a_body,
                        travel=c.sign * moved[:, c.qpos],
                        tire_deflection=np.einsum("ij,ij->i", rows[1, j], moved)
                        - roads[j][0][roads[j][1], k],
                        actuator_force=per_car(act, cars * single.na + lag)
                        if lag >= 0
                        else current[j],
                    )
                    wanted = np.where(off, 0.0, control.command(c.spec.law, values, sensed))
                    pending[j].append((k + c.delay, wanted))
                while pending[j] and pending[j][0][0] <= k:
                    current[j] = pending[j].popleft()[1]
                inputs[:, k:end, cars * nu + c.actuator] = current[j].reshape(npack, 1, size)
                held[j, :, k:end] = current[j][:, None]
            run = batch.rollout(end - k, inputs[:, k:end], record=(FULLPHYSICS, "sensordata"))
            state[:, k:end], sensors[:, k:end] = run[FULLPHYSICS], run["sensordata"]
        out = np.empty((npack, nrecord, size, nsens + ncorner))
        out[..., :nsens] = sensors.reshape(npack, nrecord, size, nsens)
        out[..., nsens:] = held.reshape(ncorner, npack, size, nrecord).transpose(1, 3, 2, 0)
        return state, out.reshape(npack, nrecord, size * (nsens + ncorner))
