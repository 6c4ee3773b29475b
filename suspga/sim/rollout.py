"""Batched MuJoCo rollouts: one model per design, one road, many threads.

:class:`BatchSimulator` keeps a thread pool (``mujoco.rollout.Rollout``) and a set
of per-design models between calls. Each call writes the designs' parameters
into its models by name, starts every design at its own static equilibrium and
replays the road through the tyre actuator. Only the sensors the metrics need
are kept, and designs are simulated in chunks so that memory stays bounded
whatever the population size.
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
from suspga.sim.model import read_parameters, write_parameters
from suspga.vehicles.base import Kind, Readout, Responses

FULLPHYSICS = mujoco.mjtState.mjSTATE_FULLPHYSICS
DEFAULT_MAX_BATCH_BYTES = 384 * 1024 * 1024  # one chunk's recorded trajectories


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
        road_behind: distance behind the front wheel (m) -> that wheel's road input;
            needed by kinds whose rear wheels follow the front (the half car).
        nthread: rollout threads; ``None`` means all cores.
        max_batch_bytes: memory budget of one chunk's recorded trajectories, bytes.

    Use as a context manager, or call :meth:`close`, to stop the thread pool.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        kind: Kind,
        road: RoadInput,
        *,
        road_behind: Callable[[float], RoadInput] | None = None,
        nthread: int | None = None,
        max_batch_bytes: int = DEFAULT_MAX_BATCH_BYTES,
    ):
        if abs(road.timestep_s - model.opt.timestep) > 1e-15:
            raise ValueError("road time grid and model timestep differ")
        self.model = model
        self.road = road
        self.kind = kind
        self._road_behind = road_behind
        self._delayed: dict[float, RoadInput] = {0.0: road}
        self.nthread = nthread or default_threads()
        self.nstate = mujoco.mj_stateSize(model, FULLPHYSICS)
        # one step beyond the road: its sensors close the last step's velocity change
        self.nrecord = road.nstep + 1
        per_design = self.nrecord * (self.nstate + model.nsensordata + model.nu) * 8
        self.chunk = max(1, min(4096, max_batch_bytes // per_design))
        self._slices = {name: _sensor_slice(model, name) for name in self.kind.sensors}
        self._models: list[mujoco.MjModel] = []
        self._buffers: tuple[np.ndarray, np.ndarray] | None = None
        self._no_equilibrium: set[int] = set()
        self._datas = [mujoco.MjData(model) for _ in range(self.nthread)]
        self._pool = mj_rollout.Rollout(nthread=self.nthread)
        self._pool.__enter__()
        self._base = read_parameters(model, kind)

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
        state, sensordata, static_force = self.rollout(designs)
        return self._responses(state, sensordata, static_force)

    def rollout(
        self, designs: Sequence[Mapping[str, float]]
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The raw threaded rollout of up to :attr:`chunk` designs.

        Returns:
            state (n, nstep + 1, nstate) after each step, sensordata (n, nstep + 1,
            nsensordata) before each step, and the static tyre loads (n, ntyre) in N.
            The first two are views of buffers that the next call overwrites. The
            extra step repeats the last control; only its sensors (at the state after
            the road's last step) are used.
        """
        n = len(designs)
        if n > self.chunk:
            raise ValueError(f"{n} designs exceed the chunk size {self.chunk}")
        while len(self._models) < n:
            self._models.append(copy.copy(self.model))
        models = self._models[:n]
        x0 = np.empty((n, self.nstate))
        static_force = np.empty((n, self.model.nu))
        full = [{**self._base, **values} for values in designs]
        self._no_equilibrium = set()
        for i, (m, values) in enumerate(zip(models, full, strict=True)):
            write_parameters(m, self.kind, values, self._datas[0])
            try:
                eq = static_equilibrium(m, self._datas[0])
            except np.linalg.LinAlgError:  # a degenerate design: run it, report it failed
                self._no_equilibrium.add(i)
                mujoco.mj_getState(m, self._datas[0], x0[i], FULLPHYSICS)
                static_force[i] = np.nan
                continue
            x0[i] = eq.state
            static_force[i] = eq.tire_forces_n
        ctrl = self._controls(full)
        if self._buffers is None or self._buffers[0].shape[0] < n:
            # reused between calls: no page faults for fresh output arrays each generation
            self._buffers = (
                np.empty((n, self.nrecord, self.nstate)),
                np.empty((n, self.nrecord, self.model.nsensordata)),
            )
        state, sensordata = self._pool.rollout(
            models,
            self._datas,
            x0,
            ctrl,
            nstep=self.nrecord,
            state=self._buffers[0][:n],
            sensordata=self._buffers[1][:n],
        )
        return state, sensordata, static_force

    def _controls(self, full: Sequence[Mapping[str, float]]) -> np.ndarray:
        """Tyre controls (n or 1, nstep + 1, nu) that replay the road under every tyre,
        ctrl = kt*zg + ct*d(zg)/dt (N); the extra step beyond the road holds the last."""
        columns = []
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
                road = self._road_at(behind)
                column[i, :-1] = kt * road.elevation_m + ct * road.velocity_mps
            column[:, -1] = column[:, -2]
            columns.append(column)
        rows = max(len(c) for c in columns)
        return np.stack([np.broadcast_to(c, (rows, self.nrecord)) for c in columns], axis=-1)

    def _road_at(self, behind_m: float) -> RoadInput:
        if behind_m not in self._delayed:
            if self._road_behind is None:
                raise ValueError("this vehicle has a rear wheel: give the simulator road_behind")
            self._delayed[behind_m] = self._road_behind(behind_m)
        return self._delayed[behind_m]

    def _responses(
        self, state: np.ndarray, sensordata: np.ndarray, static_force: np.ndarray
    ) -> Responses:
        dt = self.model.opt.timestep
        expected_time = (np.arange(self.nrecord) + 1) * dt
        failure: list[str | None] = []
        for i in range(state.shape[0]):
            if i in self._no_equilibrium:
                failure.append("no static equilibrium (singular stiffness)")
            else:
                failure.append(_failure(state[i], sensordata[i], expected_time))
        return self.kind.extract(
            Readout(
                time_s=self.road.time_s,
                timestep_s=dt,
                sensordata=sensordata,
                slices=self._slices,
                static_force_n=static_force,
                gravity_mps2=abs(float(self.model.opt.gravity[2])),
                failure=tuple(failure),
            )
        )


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
    return f"diverged at t={first * expected_time[0]:.4f} s (simulation reset or non-finite state)"


def _sensor_slice(model: mujoco.MjModel, name: str) -> slice:
    sensor = model.sensor(name)
    adr = int(sensor.adr[0])
    return slice(adr, adr + int(sensor.dim[0]))
