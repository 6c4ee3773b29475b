"""Batched MuJoCo rollouts: many designs, one road, many threads.

:class:`BatchSimulator` keeps a thread pool (``mujoco.rollout.Rollout``) and its
models between calls. Each call writes the designs' parameters into its models by
name, starts every design at its own static equilibrium and replays the road through
the tyre actuators. Designs are packed several to a model (each a separate kinematic
tree, ``sim.model.build_pack``), which pays MuJoCo's fixed cost per step once per pack
instead of once per design; only the sensors the metrics need are kept, and designs
are simulated in chunks so that memory stays bounded whatever the population size.
"""

from __future__ import annotations

import copy
import os
from collections.abc import Callable, Iterator, Mapping, Sequence

import mujoco
import numpy as np
from mujoco import rollout as mj_rollout

from suspga.roads.profile import RoadInput
from suspga.sim.equilibrium import static_equilibrium
from suspga.sim.model import copy_prefix, read_parameters, write_copies, write_parameters
from suspga.vehicles.base import Kind, Readout, Responses

FULLPHYSICS = mujoco.mjtState.mjSTATE_FULLPHYSICS
DEFAULT_MAX_BATCH_BYTES = 384 * 1024 * 1024  # one chunk's recorded trajectories
MAX_PACK = 100  # designs per packed model at most (the sweep: docs/performance.md)
SINGULAR = "no static equilibrium (singular stiffness)"
# MuJoCo's warnings (an unstable step, a reset) belong to a design's failure reason, not
# to the terminal or a MUJOCO_LOG.TXT in the working folder: the last one is kept here
_WARNINGS: list[str] = []


def _keep_warning(message: str) -> None:
    _WARNINGS[:] = [message.strip()]


mujoco.set_mju_user_warning(_keep_warning)


def default_threads() -> int:
    """All cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not on Linux
        return os.cpu_count() or 1


class BatchSimulator:
    """Simulates many designs of one MJCF model over one road.

    Args:
        model: the compiled base model (``sim.model.build_model``).
        kind: its vehicle kind (the scenario's).
        road: the road input on the simulation's time grid; its timestep must be
            ``model.opt.timestep``.
        road_behind: (distance behind the front wheel (m), wheel path or None) -> that
            wheel's road input (``Scenario.road_input``); needed by kinds whose rear
            wheels follow the front (the half car) or whose wheels run on two paths.
        nthread: rollout threads; ``None`` means all cores.
        max_batch_bytes: memory budget of one chunk's recorded trajectories, bytes.
        packer: copies -> a packed model of that many copies of the vehicle as
            separate trees (``sim.model.build_pack``); None simulates one model per
            design.
        pack_size: designs per packed model; None chooses per batch
            (:meth:`pack_size_for`).
        max_pack: the largest pack the automatic choice makes; None: the kind's
            ``max_pack``, else :data:`MAX_PACK` (docs/performance.md).

    Packing is exact: each design's sensor data are bit-identical to its rollout alone
    (tested), and a pack in which any design fails is simulated again unpacked.

    Use as a context manager, or call :meth:`close`, to stop the thread pool.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        kind: Kind,
        road: RoadInput,
        *,
        road_behind: Callable[[float, str | None], RoadInput] | None = None,
        nthread: int | None = None,
        max_batch_bytes: int = DEFAULT_MAX_BATCH_BYTES,
        packer: Callable[[int], mujoco.MjModel] | None = None,
        pack_size: int | None = None,
        max_pack: int | None = None,
    ):
        if abs(road.timestep_s - model.opt.timestep) > 1e-15:
            raise ValueError("road time grid and model timestep differ")
        self.model = model
        self.road = road
        self.kind = kind
        self._road_behind = road_behind
        self._delayed: dict[tuple[float, str | None], RoadInput] = {(0.0, None): road}
        self.nthread = nthread or default_threads()
        self.nstate = mujoco.mj_stateSize(model, FULLPHYSICS)
        # one step beyond the road: its sensors close the last step's velocity change
        self.nrecord = road.nstep + 1
        # state, sensors and controls (the packed path's buffers are the same per design)
        per_design = self.nrecord * (self.nstate + model.nsensordata + model.nu) * 8
        self.chunk = max(1, min(4096, max_batch_bytes // per_design))
        self._slices = {name: _sensor_slice(model, name) for name in self.kind.sensors}
        self._clock = (np.arange(self.nrecord) + 1) * model.opt.timestep  # time after each step
        self._models: list[mujoco.MjModel] = []
        self._buffers: tuple[np.ndarray, np.ndarray] | None = None
        self._packer = packer
        self.pack_size = pack_size
        self.max_pack = max_pack or kind.max_pack or MAX_PACK
        self._packs: dict[int, tuple[list[mujoco.MjModel], list[mujoco.MjData]]] = {}
        self._packed_buffers: tuple[np.ndarray, np.ndarray] | None = None
        self._datas = [mujoco.MjData(model) for _ in range(self.nthread)]
        self._pool = mj_rollout.Rollout(nthread=self.nthread)
        self._pool.__enter__()
        self._base = read_parameters(model, kind)
        # the road actuators' columns; any other actuator (a damper segment) gets none
        self._tyre_ids = [model.actuator(t.actuator).id for t in kind.tyres]
        self._tyre_sensors = [_force_sensors(model, a) for a in self._tyre_ids]

    def __enter__(self) -> BatchSimulator:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Stops the thread pool."""
        if self._pool is not None:
            self._pool.__exit__(None, None, None)
            self._pool = None

    def simulate(self, designs: Sequence[Mapping[str, float]]) -> Iterator[tuple[int, Responses]]:
        """Simulates designs chunk by chunk.

        Args:
            designs: per design, parameter name -> value (see ``Kind.parameters``);
                names not given take the base model's values.

        Yields:
            (index of the chunk's first design, its responses: the kind's responses
            class), in order.
        """
        # equal chunks, so that the last one does not leave threads idle
        nchunk = -(-len(designs) // self.chunk)
        size = -(-len(designs) // nchunk) if designs else 0
        for start in range(0, len(designs), max(size, 1)):
            yield start, self.simulate_chunk(designs[start : start + size])

    def simulate_chunk(self, designs: Sequence[Mapping[str, float]]) -> Responses:
        """Simulates up to :attr:`chunk` designs in one threaded rollout."""
        full = self._completed(designs)
        sensordata, static_force, failure = self._record(full)
        return self.kind.extract(
            Readout(
                time_s=self.road.time_s,
                timestep_s=self.model.opt.timestep,
                sensordata=sensordata,
                slices=self._slices,
                static_force_n=static_force,
                parameters=full,
                failure=failure,
            )
        )

    def pack_size_for(self, n: int) -> int:
        """Designs per packed model for a batch of ``n``: enough packs to keep every
        thread busy, at most :attr:`max_pack` designs each; 1 without a packer."""
        if self._packer is None or n < 2:
            return 1
        if self.pack_size is not None:
            return max(1, min(self.pack_size, n))
        return max(1, min(self.max_pack, -(-n // self.nthread)))

    def record(
        self, designs: Sequence[Mapping[str, float]]
    ) -> tuple[np.ndarray, np.ndarray, tuple[str | None, ...]]:
        """The threaded rollout of up to :attr:`chunk` designs, packed or not.

        Returns:
            sensordata (n, nstep + 1, nsensordata) before each step, in one vehicle's
            layout (the extra step repeats the last control; only its sensors, at the
            state after the road's last step, are used), the static tyre loads (n,
            ntyre) in N, and per design ``None`` or why its rollout is unusable. The
            sensordata may be a view of a buffer that the next call overwrites.
        """
        packed, static_force, failure = self._record(self._completed(designs))
        npack, nrecord, size, nsensor = packed.shape
        per_design = packed.transpose(0, 2, 1, 3).reshape(npack * size, nrecord, nsensor)
        return per_design[: len(designs)], static_force, failure

    def _completed(self, designs: Sequence[Mapping[str, float]]) -> list[dict[str, float]]:
        """Each design's every parameter: the names it does not give at the base
        model's values."""
        if len(designs) > self.chunk:
            raise ValueError(f"{len(designs)} designs exceed the chunk size {self.chunk}")
        return [{**self._base, **values} for values in designs]

    def _record(
        self, full: Sequence[Mapping[str, float]]
    ) -> tuple[np.ndarray, np.ndarray, tuple[str | None, ...]]:
        """As :meth:`record`, for completed designs (:meth:`_completed`), with the
        sensordata as the rollout left it: (npack, nstep + 1, size, nsensordata),
        designs in packs of ``size`` (``Readout``)."""
        n = len(full)
        pack = self.pack_size_for(n)
        if pack == 1:
            sensordata, static_force, failure = self._record_unpacked(full)
            return sensordata[:, :, None, :], static_force, failure
        return self._record_packed(full, pack)

    def _equilibria(
        self, models: Sequence[mujoco.MjModel], full: Sequence[Mapping[str, float]]
    ) -> tuple[np.ndarray, np.ndarray, list[int]]:
        """Writes each design into its model (one model may serve several designs in
        turn) and finds its rest: states (n, nstate), static tyre loads (n, ntyre) and
        the designs without an equilibrium (run from the model's reset state)."""
        n = len(full)
        x0 = np.empty((n, self.nstate))
        static_force = np.empty((n, len(self._tyre_ids)))
        singular = []
        for i, values in enumerate(full):
            m = models[i % len(models)]
            write_parameters(m, self.kind, values, self._datas[0])
            try:
                eq = static_equilibrium(m, self._datas[0])
            except np.linalg.LinAlgError:  # a degenerate design: run it, report it failed
                singular.append(i)
                mujoco.mj_getState(m, self._datas[0], x0[i], FULLPHYSICS)
                static_force[i] = np.nan
                continue
            x0[i] = eq.state
            static_force[i] = eq.actuator_forces_n[self._tyre_ids]
        return x0, static_force, singular

    def _models_for(self, n: int) -> list[mujoco.MjModel]:
        """``n`` models of the base one (kept between calls), one per design."""
        while len(self._models) < n:
            self._models.append(copy.copy(self.model))
        return self._models[:n]

    def _record_unpacked(
        self, full: Sequence[Mapping[str, float]]
    ) -> tuple[np.ndarray, np.ndarray, tuple[str | None, ...]]:
        """One model per design, one rollout over them all."""
        n = len(full)
        models = self._models_for(n)
        x0, static_force, singular = self._equilibria(models, full)
        ctrl, offsets = self._controls(full)
        state, sensordata = self._step_unpacked(models, x0, ctrl, full)
        unusable = self._unusable(full)
        failure = [
            SINGULAR
            if i in singular
            else unusable[i] or _failure(state[i], sensordata[i], self._clock)
            for i in range(n)
        ]
        self._at_samples(sensordata[:, :, None, :], offsets, n)
        return sensordata, static_force, tuple(failure)

    def _step_unpacked(
        self,
        models: Sequence[mujoco.MjModel],
        x0: np.ndarray,
        ctrl: np.ndarray,
        designs: Sequence[Mapping[str, float]],
    ) -> tuple[np.ndarray, np.ndarray]:
        """Steps one model per design from ``x0`` (n, nstate) with the road's controls
        (n or 1, nrecord, nu): states (n, nrecord, nstate) and sensor data (n,
        nrecord, columns per design) after each step."""
        n = len(models)
        if self._buffers is None or self._buffers[0].shape[0] < n:
            # reused between calls: no page faults for fresh output arrays each generation
            self._buffers = (
                np.empty((n, self.nrecord, self.nstate)),
                np.empty((n, self.nrecord, self.model.nsensordata)),
            )
        return self._pool.rollout(
            models,
            self._datas,
            x0,
            ctrl,
            nstep=self.nrecord,
            state=self._buffers[0][:n],
            sensordata=self._buffers[1][:n],
        )

    def _unusable(self, designs: Sequence[Mapping[str, float]]) -> list[str | None]:
        """Per design None, or why it cannot be simulated as it is (reported failed,
        and simulated alone)."""
        return [None] * len(designs)

    def _record_packed(
        self, full: Sequence[Mapping[str, float]], size: int
    ) -> tuple[np.ndarray, np.ndarray, tuple[str | None, ...]]:
        """``size`` designs per packed model (the last pack filled up with copies of the
        last design), one rollout over the packs; a pack in which any design failed is
        simulated again one model per design, so that no design's result depends on the
        others in its pack (a diverging copy resets the whole pack's simulation)."""
        n = len(full)
        npack = -(-n // size)
        padded = [*full, *[full[-1]] * (npack * size - n)]
        if not self._models:
            self._models.append(copy.copy(self.model))
        x0, static_force, singular = self._equilibria(self._models[:1], full)
        x0 = np.concatenate([x0, np.repeat(x0[-1:], npack * size - n, axis=0)])
        packs, datas = self._packs_of(size, npack)
        single = self.model
        nq, nv, na = single.nq, single.nv, single.na
        scratch, packed_data = self._datas[0], datas[0]
        packed_x0 = np.empty((npack, mujoco.mj_stateSize(packs[0], FULLPHYSICS)))
        for p, model in enumerate(packs):
            rows = range(p * size, (p + 1) * size)
            write_copies(model, self.kind, {copy_prefix(i): padded[r] for i, r in enumerate(rows)})
            mujoco.mj_resetData(model, packed_data)
            for i, r in enumerate(rows):
                mujoco.mj_setState(single, scratch, x0[r], FULLPHYSICS)
                packed_data.qpos[i * nq : (i + 1) * nq] = scratch.qpos
                packed_data.qvel[i * nv : (i + 1) * nv] = scratch.qvel
                packed_data.act[i * na : (i + 1) * na] = scratch.act
            mujoco.mj_getState(model, packed_data, packed_x0[p], FULLPHYSICS)
        ctrl, offsets = self._controls(padded)  # (npack * size or 1, nrecord, nu)
        if ctrl.shape[0] == 1:
            ctrl = np.tile(ctrl[0], (1, size))[None]
        else:
            ctrl = (
                ctrl.reshape(npack, size, self.nrecord, single.nu)
                .transpose(0, 2, 1, 3)
                .reshape(npack, self.nrecord, size * single.nu)
            )
        state, sensordata = self._step_packs(packs, datas, packed_x0, ctrl, padded)
        # copy i's sensors are the i-th block of its pack's: a view, no copy
        layout = sensordata.reshape(npack, self.nrecord, size, -1)
        self._at_samples(layout, offsets, n)
        failure: list[str | None] = [None] * n
        unusable = self._unusable(full)
        again = []
        for p in range(npack):
            rows = [r for r in range(p * size, (p + 1) * size) if r < n]
            if (
                set(rows) & set(singular)
                or any(unusable[r] for r in rows)
                or _failure(state[p], sensordata[p], self._clock)
            ):
                again += rows
        if again:
            redo, redo_static, redo_failure = self._record_unpacked([full[r] for r in again])
            for r, data, static, reason in zip(again, redo, redo_static, redo_failure, strict=True):
                layout[r // size, :, r % size, :] = data
                static_force[r] = static
                failure[r] = reason
        return layout, static_force[:n], tuple(failure)

    def _step_packs(
        self,
        packs: Sequence[mujoco.MjModel],
        datas: Sequence[mujoco.MjData],
        x0: np.ndarray,
        ctrl: np.ndarray,
        designs: Sequence[Mapping[str, float]],
    ) -> tuple[np.ndarray, np.ndarray]:
        """Steps the packs from their states ``x0`` (npack, nstate) with the road's
        controls (npack or 1, nrecord, nu of a pack): states (npack, nrecord, nstate)
        and sensor data (npack, nrecord, size * columns per design) after each step.
        ``designs``: the packs' designs in order."""
        state, sensordata = self._pack_buffers(packs[0], len(packs))
        return self._pool.rollout(
            packs, datas, x0, ctrl, nstep=self.nrecord, state=state, sensordata=sensordata
        )

    def _pack_buffers(self, packed: mujoco.MjModel, npack: int) -> tuple[np.ndarray, np.ndarray]:
        """Output buffers (state, sensordata) of ``npack`` packs like ``packed``, reused
        between calls: fresh arrays of this size cost more in page faults than the
        rollout's writes into them."""
        nstate = mujoco.mj_stateSize(packed, FULLPHYSICS)
        shape = (self.nrecord, packed.nsensordata)
        held = self._packed_buffers
        if held is None or held[1].shape[0] < npack or held[1].shape[1:] != shape:
            held = (np.empty((npack, self.nrecord, nstate)), np.empty((npack, *shape)))
            self._packed_buffers = held  # one pack size's buffers at a time
        return held[0][:npack], held[1][:npack]

    def _packs_of(self, size: int, npack: int) -> tuple[list[mujoco.MjModel], list[mujoco.MjData]]:
        """``npack`` packed models of ``size`` designs (kept between calls) and one
        packed data per thread."""
        if size not in self._packs:
            base = self._packer(size)
            self._packs[size] = ([base], [mujoco.MjData(base) for _ in range(self.nthread)])
        models, datas = self._packs[size]
        while len(models) < npack:
            models.append(copy.copy(models[0]))
        return models[:npack], datas

    def _controls(
        self, full: Sequence[Mapping[str, float]]
    ) -> tuple[np.ndarray, list[np.ndarray] | None]:
        """Controls (n or 1, nstep + 1, nu) that replay the road under every tyre, and
        per tyre the difference (n or 1, nstep + 1) between its control and the road's
        sample at the step's start (None when the controls are the samples).

        A tyre's control is kt*zg + ct*d(zg)/dt (N), 0 for any other actuator (a damper
        segment's force does not depend on it); the extra step beyond the road holds
        the last. The Euler family applies the force at the step's start, which centres
        the step's velocity change on the sample (a symplectic step), so it gets the
        sample. RK4 holds one control through all four stages of the step, so it gets
        the mean of the sampled input over the step, (u_k + u_k+1)/2, the input that
        ``linear_run`` integrates exactly (the last step's with the input extrapolated
        linearly): with the sample the response lags half a step, an error first order
        in dt (docs/design.md, "The road between samples").
        """
        step_mean = self.model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4
        columns, offsets = [], []
        for tyre in self.kind.tyres:
            rows = {(d[tyre.kt], d[tyre.ct], tyre.behind(d)) for d in full}
            shared = len(rows) == 1  # one row for all: the rollout broadcasts it
            per_design = (
                [next(iter(rows))]
                if shared
                else [(d[tyre.kt], d[tyre.ct], tyre.behind(d)) for d in full]
            )
            column = np.empty((len(per_design), self.nrecord))
            for i, (kt, ct, behind) in enumerate(per_design):
                road = self._road_at(behind, tyre.track)
                column[i, :-1] = kt * road.elevation_m + ct * road.velocity_mps
            column[:, -1] = column[:, -2]
            if step_mean:
                offset = np.zeros_like(column)
                offset[:, :-2] = 0.5 * (column[:, 1:-1] - column[:, :-2])
                if self.nrecord > 2:  # the road's last step: its input extrapolated
                    offset[:, -2] = offset[:, -3]
                column = column + offset
                offsets.append(offset)
            columns.append(column)
        rows = max(len(c) for c in columns)
        if self.model.nu == len(columns):  # tyres only, in actuator order
            ctrl = np.stack([np.broadcast_to(c, (rows, self.nrecord)) for c in columns], axis=-1)
        else:
            ctrl = np.zeros((rows, self.nrecord, self.model.nu))
            for a, column in zip(self._tyre_ids, columns, strict=True):
                ctrl[:, :, a] = column
        return ctrl, offsets if step_mean else None

    def _at_samples(self, layout: np.ndarray, offsets: list[np.ndarray] | None, n: int) -> None:
        """Re-references the tyres' force sensors of ``layout`` (npack, nstep + 1, size,
        nsensordata), in place, from the control the step used to the road's sample:
        the sensors read the forces at the step's start, where a tyre's force is its
        force at the sample plus its gain times the control's offset. A force at a
        bound of its ``forcerange`` (a lifted tyre's 0) is kept as it is."""
        if offsets is None:
            return
        size = layout.shape[2]
        for (columns, gain, lo, hi), offset in zip(self._tyre_sensors, offsets, strict=True):
            for r in range(n):
                force = layout[r // size, :, r % size, columns]  # (nsensor, nstep + 1)
                inside = (force > lo) & (force < hi)
                shifted = np.clip(force - gain * offset[r % len(offset)], lo, hi)
                layout[r // size, :, r % size, columns] = np.where(inside, shifted, force)

    def _road_at(self, behind_m: float, track: str | None) -> RoadInput:
        key = (behind_m, track)
        if key not in self._delayed:
            if self._road_behind is None:
                raise ValueError(
                    "this vehicle has a rear wheel or two wheel paths: give the simulator "
                    "road_behind"
                )
            self._delayed[key] = self._road_behind(behind_m, track)
        return self._delayed[key]


def _failure(state: np.ndarray, sensordata: np.ndarray, expected_time: np.ndarray) -> str | None:
    """Why one rollout is unusable, or None. MuJoCo resets a diverging simulation
    silently (time jumps back); with auto-reset disabled it goes non-finite, and a
    non-finite state stays so (every later step computes from it), so a finite last
    sample clears the run and only a failed one is searched for its first bad step."""
    time = state[:, 0]
    bad_time = np.flatnonzero(np.abs(time - expected_time) > 0.5 * (expected_time[0]))
    if not bad_time.size and np.isfinite(state[-1]).all() and np.isfinite(sensordata[-1]).all():
        return None
    finite = np.isfinite(state).all(axis=1) & np.isfinite(sensordata).all(axis=1)
    bad = np.flatnonzero(~finite)
    first = min(bad_time[0] if bad_time.size else len(time), bad[0] if bad.size else len(time))
    if first == len(time):
        return None
    said = f"; MuJoCo: {_WARNINGS[0]}" if _WARNINGS else ""
    return (
        f"diverged at t={first * expected_time[0]:.4f} s "
        f"(simulation reset or non-finite state{said})"
    )


def _force_sensors(model: mujoco.MjModel, actuator: int) -> tuple[list[int], float, float, float]:
    """The columns of the ``actuatorfrc`` sensors of one actuator, its control gain and
    its force range (-inf, inf when not force-limited)."""
    columns = [
        int(model.sensor_adr[s])
        for s in range(model.nsensor)
        if model.sensor_type[s] == mujoco.mjtSensor.mjSENS_ACTUATORFRC
        and model.sensor_objid[s] == actuator
    ]
    limited = bool(model.actuator_forcelimited[actuator])  # compiled: 0 or 1
    lo, hi = model.actuator_forcerange[actuator] if limited else (-np.inf, np.inf)
    return columns, float(model.actuator_gainprm[actuator, 0]), float(lo), float(hi)


def _sensor_slice(model: mujoco.MjModel, name: str) -> slice:
    sensor = model.sensor(name)
    adr = int(sensor.adr[0])
    return slice(adr, adr + int(sensor.dim[0]))
