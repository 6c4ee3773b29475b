"""Where a population is evaluated: the local thread pool, or a Dask cluster.

An executor has ``evaluate(designs) -> Evaluation`` and ``close()``. Every
implementation returns exactly what the local :class:`~suspga.sim.evaluation.Evaluator`
returns for the same designs (each design's rollout and metrics are independent
of the others), so the seed alone decides the run.

- ``local``: the :class:`~suspga.sim.evaluation.Evaluator` itself (one process, all cores).
- ``dask-local:N``: a Dask ``LocalCluster`` of N single-threaded worker processes on
  127.0.0.1, started and stopped with the run.
- ``dask://HOST:PORT``: an existing Dask scheduler.

On Dask, each worker builds its own compiled model and rollout pool once (a worker
plugin) and keeps them between generations. A generation goes to one Dask actor per
worker (:class:`EvaluatorActor`, that worker's evaluator), each given a share of the
designs in proportion to its threads: an actor call goes from the client straight to
its worker, without the scheduler's task round trip, which is most of what a small
generation costs on a cluster (measured: docs/performance.md). A share lost with its
worker is re-run as scheduler tasks (chunks of at least MIN_CHUNK designs, up to
CHUNKS_PER_WORKER per worker, each retried), which the scheduler places on the workers
left. An executor's ``width`` (designs it simulates at once) is the GA's batch. A Ray
adapter would have the same shape: a per-actor evaluator and a map over shares.
"""

from __future__ import annotations

import contextlib
import hashlib
import itertools
import re
from collections.abc import Mapping, Sequence
from typing import Protocol

import numpy as np

from suspga.config.scenario import Scenario
from suspga.errors import InputError
from suspga.sim.evaluation import Evaluation, Evaluator

PLUGIN_NAME = "suspga-evaluator"
CHUNKS_PER_WORKER = 4
MIN_CHUNK = 16  # designs: each chunk costs a call on its worker (measured: docs/performance.md)
ACTOR_POLL_S = 0.5  # s between checks that a worker whose actor is being made is still there


def parse_executor(spec: str) -> str:
    """Checks an ``--executor`` value; returns it unchanged."""
    if spec == "local":
        return spec
    if spec.startswith("dask://"):
        host, sep, port = spec.removeprefix("dask://").rpartition(":")
        if not sep or not host or not re.fullmatch(r"[A-Za-z0-9._\-\[\]:]+", host):
            raise InputError(f"{spec!r} is not dask://HOST:PORT", file="--executor")
        if not port.isdigit() or not 1 <= int(port) <= 65535:
            raise InputError(f"{spec!r}: the port must be a number in 1..65535", file="--executor")
        return spec
    if spec.startswith("dask-local:"):
        count = spec.split(":", 1)[1]
        if not count.isdigit() or not 1 <= int(count) <= 64:
            raise InputError(f"dask-local:N needs N in 1..64, got {count!r}", file="--executor")
        return spec
    raise InputError(
        f"unknown executor {spec!r} (local, dask-local:N or dask://HOST:PORT)", file="--executor"
    )


class Executor(Protocol):
    """Where a population is evaluated (the local evaluator, a Dask cluster).

    ``width``: how many designs it simulates at once (threads, worker threads).
    """

    @property
    def width(self) -> int: ...

    def evaluate(self, designs: Sequence[Mapping[str, float]]) -> Evaluation: ...

    def close(self) -> None: ...


def make_executor(spec: str, scen: Scenario, local: Evaluator) -> Executor:
    """The executor for ``spec``; ``local`` is the run's own evaluator."""
    if spec == "local":
        return local
    return DaskExecutor(scen, spec)


def _worker_plugin_class():
    from distributed import WorkerPlugin

    class EvaluatorPlugin(WorkerPlugin):
        """Builds the scenario's evaluator once per worker and keeps it."""

        name = PLUGIN_NAME
        idempotent = True

        def __init__(self, scenario: Scenario):
            self.scenario = scenario
            self.evaluator: Evaluator | None = None

        def setup(self, worker) -> None:
            self.evaluator = Evaluator(self.scenario, threads=max(1, worker.state.nthreads))

        def teardown(self, worker) -> None:
            if self.evaluator is not None:
                self.evaluator.close()

    return EvaluatorPlugin


def plugin_name(scen: Scenario) -> str:
    """The worker plugin's name for one scenario: a cluster that outlives a run may
    hold the evaluators of several scenarios, and a task must use its own."""
    import cloudpickle

    return f"{PLUGIN_NAME}-{hashlib.sha256(cloudpickle.dumps(scen)).hexdigest()[:16]}"


def evaluate_chunk(designs: Sequence[Mapping[str, float]], plugin: str) -> tuple[dict, tuple]:
    """A Dask task: one chunk of designs on this worker's evaluator of the scenario."""
    from distributed import get_worker

    return _evaluate_on(get_worker().plugins[plugin].evaluator, designs)


def _evaluate_on(
    evaluator: Evaluator, designs: Sequence[Mapping[str, float]]
) -> tuple[dict, tuple]:
    """(metric name -> (n,) values, per design failure): what a worker sends back."""
    result = evaluator.evaluate(designs)
    return dict(result.metrics), result.failure


class EvaluatorActor:
    """A Dask actor on one worker: that worker's evaluator of the scenario (the worker
    plugin's), called by the client directly.

    Args:
        plugin: the worker plugin's name (:func:`plugin_name`).
    """

    def __init__(self, plugin: str):
        from distributed import get_worker

        self.evaluator = get_worker().plugins[plugin].evaluator

    def evaluate(self, designs: Sequence[Mapping[str, float]]) -> tuple[dict, tuple]:
        """One share of a generation, as :func:`evaluate_chunk`."""
        return _evaluate_on(self.evaluator, designs)


def _join(parts: Sequence[tuple[dict, tuple]]) -> tuple[dict, tuple]:
    """Consecutive shares' (metrics, failures) as one."""
    metrics = {name: np.concatenate([p[0][name] for p in parts]) for name in parts[0][0]}
    return metrics, tuple(f for p in parts for f in p[1])


def _start(actor, share: list[dict]):
    """The actor call's future for one share, or None when its worker is already known
    to be lost (the actor refuses the call with a RuntimeError)."""
    try:
        return actor.evaluate(share)
    except RuntimeError:  # "Worker holding Actor was lost"
        return None


class DaskExecutor:
    """Evaluates populations on a Dask cluster.

    Args:
        scen: the scenario (pickled to the workers; its MJCF text and road are inside
            it, so the workers need no files of their own).
        spec: ``dask-local:N`` or ``dask://HOST:PORT``.
        chunks_per_worker: chunks a generation is cut into, per worker, at most; a
            chunk holds at least ``min_chunk`` designs unless every worker would then
            sit idle (one chunk per worker at least, while there are designs).
        min_chunk: the fewest designs in a chunk.
    """

    def __init__(
        self,
        scen: Scenario,
        spec: str,
        *,
        chunks_per_worker: int = CHUNKS_PER_WORKER,
        min_chunk: int = MIN_CHUNK,
    ):
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            raise InputError(
                "Dask is not installed: pip install 'suspga[dask]'", file="--executor"
            ) from None
        self.cluster = None
        self.chunks_per_worker = chunks_per_worker
        self.min_chunk = min_chunk
        try:
            if spec.startswith("dask-local:"):
                self.cluster = LocalCluster(
                    n_workers=int(spec.split(":", 1)[1]),
                    threads_per_worker=1,
                    processes=True,
                    host="127.0.0.1",
                    dashboard_address=None,
                    silence_logs=50,
                )
                self.client = Client(self.cluster)
            else:
                self.client = Client("tcp://" + spec.removeprefix("dask://"), timeout=10)
        except (OSError, TimeoutError) as exc:
            self.close()
            raise InputError(
                f"cannot reach the Dask scheduler ({exc})", file="--executor"
            ) from None
        self.plugin = plugin_name(scen)
        self._actors: dict[str, tuple[object, object]] = {}  # address -> (future, actor)
        self.client.register_plugin(_worker_plugin_class()(scen), name=self.plugin)

    @property
    def workers(self) -> int:
        return len(self.client.scheduler_info().get("workers", {}))

    @property
    def width(self) -> int:
        """The cluster's worker threads now (at least 1)."""
        workers = self.client.scheduler_info().get("workers", {}).values()
        return max(1, sum(int(w.get("nthreads", 1)) for w in workers))

    def evaluate(self, designs: Sequence[Mapping[str, float]]) -> Evaluation:
        """Same contract as :meth:`Evaluator.evaluate`."""
        designs = [dict(d) for d in designs]
        actors = self._current_actors()
        if not actors:
            metrics, failure = self._as_tasks(designs)
            return Evaluation(designs=tuple(designs), metrics=metrics, failure=failure)
        threads = np.array([nthreads for _, nthreads in actors], float)
        bounds = np.concatenate([[0.0], np.cumsum(threads) / threads.sum() * len(designs)])
        bounds = bounds.round().astype(int)
        shares = [(designs[a:b], actor) for (actor, _), (a, b) in
                  zip(actors, itertools.pairwise(bounds), strict=True) if b > a]  # fmt: skip
        calls = [_start(actor, share) for share, actor in shares]
        parts: list[tuple[dict, tuple] | None] = []
        for call in calls:
            try:
                parts.append(call.result() if call is not None else None)
            except OSError:  # its worker is gone: its share is re-run as tasks below
                parts.append(None)
        if None in parts:
            self._actors.clear()  # made again, on the workers there are, next time
            parts = [part if part is not None else self._as_tasks(share)
                     for part, (share, _) in zip(parts, shares, strict=True)]  # fmt: skip
        metrics, failure = _join(parts)
        return Evaluation(designs=tuple(designs), metrics=metrics, failure=failure)

    def _current_actors(self) -> list[tuple[object, int]]:
        """(actor, its worker's threads) per worker now, in address order: actors are
        made on workers that joined and dropped with workers that left. A worker lost
        while its actor is being made gets none (its task would wait for it forever);
        with no actor at all, the generation goes as tasks."""
        from distributed import wait

        workers = self.client.scheduler_info().get("workers", {})
        for address, (future, _) in list(self._actors.items()):
            if address not in workers or future.status != "finished":  # its worker lost
                del self._actors[address]
        pending = {
            address: self.client.submit(
                EvaluatorActor, self.plugin, actor=True, workers=[address], pure=False
            )
            for address in sorted(set(workers) - set(self._actors))
        }
        while pending:
            with contextlib.suppress(TimeoutError):
                wait(list(pending.values()), timeout=ACTOR_POLL_S, return_when="FIRST_COMPLETED")
            alive = self.client.scheduler_info().get("workers", {})
            for address, future in list(pending.items()):
                if future.status == "finished":
                    # the future keeps the actor alive on its worker while it is held
                    self._actors[address] = (future, future.result())
                elif future.done() or address not in alive:
                    future.cancel()
                else:
                    continue
                del pending[address]
        return [
            (self._actors[a][1], max(1, int(workers[a].get("nthreads", 1))))
            for a in sorted(self._actors)
            if a in workers
        ]

    def _as_tasks(self, designs: list[dict]) -> tuple[dict, tuple]:
        """Evaluates ``designs`` as scheduler tasks, in chunks, each retried on another
        worker if its own is lost; returns them as one share's result."""
        workers = max(1, self.workers)
        nchunk = min(self.chunks_per_worker * workers, -(-len(designs) // self.min_chunk))
        nchunk = max(1, min(len(designs), max(nchunk, workers)))
        bounds = np.linspace(0, len(designs), nchunk + 1).round().astype(int)
        chunks = [designs[a:b] for a, b in itertools.pairwise(bounds) if b > a]
        futures = self.client.map(evaluate_chunk, chunks, plugin=self.plugin, pure=False, retries=2)
        return _join(self.client.gather(futures))

    def close(self) -> None:
        client = getattr(self, "client", None)
        if client is not None:
            getattr(self, "_actors", {}).clear()
            if self.cluster is None and getattr(self, "plugin", None):
                # a cluster that outlives the run: free this scenario's evaluators
                with contextlib.suppress(Exception):
                    client.unregister_worker_plugin(self.plugin)
            client.close()
        if self.cluster is not None:
            self.cluster.close()
