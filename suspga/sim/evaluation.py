"""Population evaluation: designs -> batched rollouts -> metrics -> objective.

:class:`Evaluator` is what an optimiser calls. It owns the compiled base model,
the road input and the rollout thread pool for the life of a study, evaluates a
list of designs chunk by chunk (memory bounded by the simulator's budget) and
returns one flat table of metrics, with a failure reason per design.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from suspga.config.scenario import Scenario
from suspga.optim.termination import RunStopped, StopRequest
from suspga.ride.objectives import objective
from suspga.sim.controlled import ControlledSimulator
from suspga.sim.model import build_model, build_pack, pack_layout_holds
from suspga.sim.rollout import DEFAULT_MAX_BATCH_BYTES, BatchSimulator, default_threads
from suspga.vehicles.base import Responses


@dataclass(frozen=True)
class Evaluation:
    """Metrics of n designs.

    Attributes:
        designs: per design, gene name -> value.
        metrics: metric JSON name (and ``objective``) -> (n,) values, SI units.
        failure: per design, ``None`` or why it has no metrics.
    """

    designs: tuple[Mapping[str, float], ...]
    metrics: Mapping[str, np.ndarray]
    failure: tuple[str | None, ...]

    def row(self, i: int) -> dict[str, float]:
        """Design i's metrics as plain floats."""
        return {name: float(values[i]) for name, values in self.metrics.items()}


class Evaluator:
    """Evaluates designs of one scenario with batched MuJoCo rollouts.

    Args:
        scenario: the scenario.
        threads: rollout threads; ``None`` means all cores.
        max_batch_bytes: memory budget of one chunk of trajectories, bytes.
        pack_size: designs per packed model (1: one model per design); None chooses
            per batch. Results are the same whatever it is.
        stop: the run's stop request: once it is overdue (``StopRequest.overdue``) an
            evaluation raises :class:`~suspga.optim.termination.RunStopped` between
            its chunks rather than finish a generation too long to wait for.
    """

    def __init__(
        self,
        scenario: Scenario,
        *,
        threads: int | None = None,
        max_batch_bytes: int = DEFAULT_MAX_BATCH_BYTES,
        pack_size: int | None = None,
        stop: StopRequest | None = None,
    ):
        self.scenario = scenario
        self.stop = stop
        first, *others = scenario.speeds
        # a study at several speeds: one evaluator per further speed, combined here
        self._others = [
            Evaluator(
                scenario.at_speed(v),
                threads=threads,
                max_batch_bytes=max_batch_bytes,
                pack_size=pack_size,
                stop=stop,
            )
            for v in others
        ]
        scenario = scenario.at_speed(first)
        self.model = build_model(scenario)
        self.road = scenario.road_input()
        controlled = bool(scenario.kind.controls)
        packs = pack_layout_holds(self.model, build_pack(scenario, 2), 2)
        simulator = ControlledSimulator if controlled else BatchSimulator
        self.simulator = simulator(
            self.model,
            scenario.kind,
            self.road,
            road_behind=scenario.road_input,
            nthread=threads,
            max_batch_bytes=max_batch_bytes,
            # an MJCF whose copies do not lay out as blocks is simulated unpacked
            packer=(lambda size: build_pack(scenario, size)) if packs else None,
            pack_size=pack_size,
        )
        # the lowest-objective design of the last evaluate() call and its responses,
        # kept so that a log can record a new best without simulating it again
        self.last_best: tuple[dict[str, float], Responses] | None = None

    @property
    def width(self) -> int:
        """Designs it simulates at once: the cores this process may use. Not the
        ``threads`` asked for, so that the thread count never changes a run (the GA's
        batch follows the width)."""
        return default_threads()

    def __enter__(self) -> Evaluator:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        self.simulator.close()
        for other in self._others:
            other.close()

    def responses(self, designs: Sequence[Mapping[str, float]]) -> Responses:
        """Time histories of a few designs (one chunk), for logs and figures."""
        params = [self.scenario.parameters(d) for d in designs]
        return self._derived(self.simulator.simulate_chunk(params), params)

    def _derived(self, responses: Responses, params: Sequence[Mapping[str, float]]) -> Responses:
        derive = self.scenario.kind.derive
        return responses if derive is None else derive(responses, params)

    def evaluate(self, designs: Sequence[Mapping[str, float]]) -> Evaluation:
        """Simulates and scores designs, at every speed of the scenario.

        At several speeds a design's results combine by ``speed_combine``: ``max``
        takes its highest objective and each metric's worst value over the speeds
        (the lowest of a ``min_`` metric, the highest of any other), ``mean`` the
        means; a design failed at any speed is failed. ``last_best`` holds the
        first speed's responses.

        Args:
            designs: per design, gene name -> value (SI units).

        Returns:
            The designs' metrics and objective, in input order.
        """
        first = self._evaluate_here(designs)
        if not self._others:
            return first
        runs = [first, *(other.evaluate(designs) for other in self._others)]
        combined = {}
        for name in first.metrics:
            stack = np.stack([r.metrics[name] for r in runs])
            if self.scenario.speed_combine == "mean":
                combined[name] = np.mean(stack, axis=0)
            elif name.startswith("min_"):
                combined[name] = np.min(stack, axis=0)
            else:
                combined[name] = np.max(stack, axis=0)
        failure = tuple(
            next((f for f in reasons if f is not None), None)
            for reasons in zip(*(r.failure for r in runs), strict=True)
        )
        return Evaluation(designs=first.designs, metrics=combined, failure=failure)

    def _evaluate_here(self, designs: Sequence[Mapping[str, float]]) -> Evaluation:
        """The designs' metrics at this evaluator's own (first) speed."""
        params = [self.scenario.parameters(d) for d in designs]
        columns: dict[str, list[np.ndarray]] = {}
        failure: list[str | None] = []
        best_f = np.inf
        self.last_best = None
        for start, responses in self.simulator.simulate(params):
            if self.stop is not None and self.stop.overdue():
                raise RunStopped(self.stop.reason)
            chunk_params = params[start : start + len(responses)]
            metrics = self.scenario.kind.ride_metrics(
                responses, chunk_params, body_freq=self.scenario.body_freq
            )
            metrics["objective"] = objective(metrics, self.scenario.objective)
            i = int(np.argmin(metrics["objective"]))
            if metrics["objective"][i] < best_f:
                best_f = float(metrics["objective"][i])
                self.last_best = (
                    dict(designs[start + i]),
                    self._derived(responses.row(i), [chunk_params[i]]),
                )
            for name, values in metrics.items():
                columns.setdefault(name, []).append(values)
            failure.extend(responses.failure)
        return Evaluation(
            designs=tuple(dict(d) for d in designs),
            metrics={name: np.concatenate(parts) for name, parts in columns.items()},
            failure=tuple(failure),
        )
