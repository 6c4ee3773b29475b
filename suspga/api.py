"""The Python front door: load a scenario, simulate designs, optimise, resume, read a log.

These five functions are what the command line, the examples and the benchmarks call;
the CLI adds only argument parsing, signals and printing. The shape follows pymoo's
``minimize``: one call that returns a :class:`Result`::

    import suspga

    scenario = suspga.load("scenarios/paper_pa42.yaml")
    result = suspga.optimize(scenario, seed=3, generations=20)
    print(result.best, result.objective, result.stop_reason)

Every function checks its input first and raises :class:`~suspga.errors.InputError`
(one line naming the file, the key and the problem) before anything is simulated or
written. The GA or NSGA-II is chosen by the scenario (``algorithm``), its settings are
read from the scenario and overridden by the keyword arguments.
"""

from __future__ import annotations

import io
import json
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from suspga import config
from suspga.config.scenario import Scenario
from suspga.errors import InputError
from suspga.log.reader import RunRecord
from suspga.log.reader import read_log as _read_log
from suspga.optim.driver import GAResult, StopRules
from suspga.optim.ga import GAParams
from suspga.optim.pareto import ParetoResult
from suspga.optim.pareto_spec import ParetoSpec
from suspga.optim.termination import GenerationStats, StopRequest
from suspga.sim.evaluation import Evaluator
from suspga.sim.executors import parse_executor
from suspga.sim.model import check_model, model_xml
from suspga.study import (
    ParetoStudyResult,
    StudyResult,
    last_completed,
    run_pareto_study,
    run_study,
)

__all__ = [
    "Result",
    "Simulation",
    "edit",
    "load",
    "optimize",
    "read_log",
    "resume",
    "simulate",
]

Callback = Callable[[GenerationStats], object]


def load(source: str | Path | Mapping[str, Any], *, base_dir: str | Path | None = None) -> Scenario:
    """A checked scenario, from a YAML file or from a mapping with the same keys.

    Everything is checked here, the MJCF compiled by the simulator's own builder
    included, so that a scenario this returns simulates.

    Args:
        source: a scenario file's path, or a mapping (a scenario built in code).
        base_dir: for a mapping, the folder its relative paths (road files, an MJCF)
            are resolved against; default: the working directory. Not for a file
            (its own folder is used).

    Returns:
        The frozen scenario. Change a field with :func:`edit`.

    Raises:
        InputError: anything wrong with the scenario, a file it names or its MJCF.
    """
    if isinstance(source, Mapping):
        folder = Path.cwd() if base_dir is None else Path(base_dir)
        scen = config.from_mapping(dict(source), base_dir=folder.resolve())
    else:
        if base_dir is not None:
            raise InputError("base_dir is only for a scenario given as a mapping", file=str(source))
        scen = config.load(source)
    check_model(scen)
    return scen


def edit(scenario: Scenario, changes: Mapping[str, Any]) -> Scenario:
    """The scenario with some keys changed, checked again as a whole.

    Args:
        scenario: a scenario from :func:`load`.
        changes: dotted keys of the scenario format and their new values, e.g.
            ``{"speed": 25, "vehicle.ms": 300, "ga.population": 30}``; a value of
            ``None`` removes the key.

    Returns:
        A new scenario (the argument is unchanged).
    """
    data = json.loads(json.dumps(scenario.raw))  # a deep copy of plain YAML values
    for dotted, value in changes.items():
        *parents, last = dotted.split(".")
        node = data
        for key in parents:
            child = node.get(key)
            if not isinstance(child, dict):
                child = node[key] = {}
            node = child
        if value is None:
            node.pop(last, None)
        else:
            node[last] = value
    data.setdefault("name", scenario.name)
    # no longer the file's contents: a log attaches no file for it
    source = (
        scenario.source if scenario.source.endswith(" (edited)") else f"{scenario.source} (edited)"
    )
    scen = config.from_mapping(data, file=source, base_dir=scenario.base_dir)
    check_model(scen)
    return scen


@dataclass(frozen=True)
class Simulation:
    """One design's simulation.

    Attributes:
        design: gene name -> value (SI units), the genes not given at their midpoints.
        metrics: metric name -> value (SI units, NaN where the rollout failed), and
            ``objective``.
        objective: the scenario's objective (+inf for a failed design).
        failure: None, or why the rollout failed (diverged, a wheel off the road...).
    """

    design: dict[str, float]
    metrics: dict[str, float]
    objective: float
    failure: str | None


def simulate(
    scenario: Scenario, designs: Sequence[Mapping[str, float]], *, threads: int | None = None
) -> list[Simulation]:
    """Simulates designs over the scenario's road (every speed) and scores them.

    Args:
        scenario: a scenario from :func:`load`.
        designs: per design, gene name -> value (SI units); a gene left out takes its
            bounds' midpoint. Values must lie within the genes' bounds.
        threads: rollout threads (None: all cores); results do not depend on it.

    Returns:
        One :class:`Simulation` per design, in order.
    """
    checked = [config.check_design(scenario, d, source="designs") for d in designs]
    if not checked:
        return []
    with Evaluator(scenario, threads=threads) as evaluator:
        result = evaluator.evaluate(checked)
    out = []
    for i, design in enumerate(checked):
        metrics = result.row(i)
        out.append(Simulation(design, metrics, metrics["objective"], result.failure[i]))
    return out


@dataclass(frozen=True)
class Result:
    """An optimisation's outcome (the CLI's ``--json`` keys, as attributes).

    Attributes:
        algorithm: ``ga`` or ``nsga2``.
        best: gene name -> value (SI units): the GA's best design; for NSGA-II the
            weighted-sum optimum under the front's constraints (a feasible design), or,
            when the run stopped before it was polished, the front point with the
            lowest single objective.
        objective: the scenario's single objective at ``best``.
        metrics: every metric of ``best`` (and ``objective``).
        failure: None, or why ``best``'s rollout failed.
        generations: the last generation made (the initial population is 0).
        evaluations: designs requested, repeats and cache hits included.
        simulations: rollouts run.
        rounds: sequential evaluation rounds (calls that simulated anything).
        stop_reason: ``max_generations``, ``stalled``, ``converged``, ``callback``,
            ``interrupted``...
        seed: the run's seed.
        log: the MCAP log written, or None.
        wall_s: wall time, s.
        history: per generation, its statistics (generation 0 first).
        front: NSGA-II only: per front point, ``{"design", "objectives"}``.
        hypervolume: NSGA-II only: the final front's hypervolume.
        hypervolume_trace: NSGA-II only: per generation, its front's hypervolume.
        reference: NSGA-II only: the hypervolume reference point, one per objective.
        weighted_optimum: NSGA-II only: ``{"design", "objectives", "objective",
            "simulations"}`` of the polished weighted optimum, or None.
        scenario: the scenario run (for :func:`resume`: rebuilt from the log).
        settings: the optimiser's resolved settings (``GAParams`` or ``ParetoSpec``).
        raw: the optimiser's own result (``GAResult`` or ``ParetoResult``).
    """

    algorithm: str
    best: dict[str, float]
    objective: float
    metrics: dict[str, float]
    failure: str | None
    generations: int
    evaluations: int
    simulations: int
    rounds: int
    stop_reason: str
    seed: int
    log: Path | None
    wall_s: float
    history: tuple[GenerationStats, ...] = field(repr=False)
    front: list[dict] | None = None
    hypervolume: float | None = None
    hypervolume_trace: tuple[float, ...] | None = field(default=None, repr=False)
    reference: tuple[float, ...] | None = None
    weighted_optimum: dict | None = None
    scenario: Scenario | None = field(default=None, repr=False, compare=False)
    settings: GAParams | ParetoSpec | None = field(default=None, repr=False)
    raw: GAResult | ParetoResult | None = field(default=None, repr=False, compare=False)


def optimize(
    scenario: Scenario,
    *,
    seed: int | None = None,
    population: int | None = None,
    generations: int | None = None,
    batch: int | None = None,
    executor: str = "local",
    threads: int | None = None,
    log: str | Path | None = None,
    callback: Callback | None = None,
    stop: StopRequest | None = None,
    argv: Sequence[str] = (),
) -> Result:
    """Optimises the scenario's design: the GA, or NSGA-II for ``algorithm: nsga2``.

    Args:
        scenario: a scenario from :func:`load`.
        seed: the run's seed (default: the scenario's ``ga.seed`` / ``nsga2.seed``).
        population: individuals per generation (default: the scenario's).
        generations: generation limit (default: the scenario's).
        batch: GA only: designs proposed per round (default: ``ga.batch``, else the
            executor's width). Fix it to get the same run on any machine.
        executor: ``local``, ``dask-local:N`` or ``dask://HOST:PORT``.
        threads: rollout threads (None: all cores); results do not depend on it.
        log: the MCAP file to write (must not exist), or None for no log.
        callback: called after every generation with its statistics; returning
            ``False`` stops the run there (``stop_reason`` ``callback``; the log is
            finished as after Ctrl-C).
        stop: a stop request that another thread or a signal handler may set; the run
            stops after the current generation with its reason, or raises
            ``RunStopped`` if that generation is still running STOP_GRACE_S later.
        argv: the command line, recorded in the log's metadata.

    Returns:
        The :class:`Result`; same scenario and seed give the same result, whatever the
        thread count or executor.
    """
    executor = parse_executor(executor)
    log_path = _new_log(log)
    if scenario.algorithm == "nsga2":
        if batch is not None:
            raise InputError(
                "is a GA setting; NSGA-II evaluates each generation at once", file="batch"
            )
        spec = _pareto_settings(scenario, seed, population, generations)
        return _pareto(scenario, spec, executor, threads, log_path, callback, stop, argv)
    params = _ga_settings(scenario, population, generations, batch)
    seed = scenario.ga.seed if seed is None else _seed(seed)
    return _ga(
        scenario, params, seed, scenario.ga.stop, executor, threads, log_path, callback, stop,
        argv, None,
    )  # fmt: skip


def resume(
    log_path: str | Path,
    *,
    log: str | Path | None = None,
    executor: str = "local",
    threads: int | None = None,
    callback: Callback | None = None,
    stop: StopRequest | None = None,
    argv: Sequence[str] = (),
) -> Result:
    """Continues a killed or stopped run from its log's last completed generation.

    The log holds the scenario, the settings and the seed; the run goes on as if it
    had never stopped and ends with the uninterrupted run's result, bit for bit (GA
    and NSGA-II alike). The scenario file on disk must still be the one the run read.

    Args:
        log_path: the log of the run to continue.
        log: the new log, which holds the old run's generations too (must not
            exist); None for no log.
        executor, threads, callback, stop, argv: as for :func:`optimize`.

    Returns:
        The run's :class:`Result`.
    """
    executor = parse_executor(executor)
    source = str(log_path)
    record = _read_log(Path(log_path))
    last_completed(record)  # refused before anything is written
    scen = _scenario_of(record)
    new = _new_log(log)
    try:
        settings = json.loads(record.metadata["settings"])
        seed = int(record.metadata["seed"])
        if "nsga2" in settings:
            spec = _pareto_spec_of(scen, settings["nsga2"])
            return _pareto(scen, spec, executor, threads, new, callback, stop, argv, record)
        # a log written before the final polish (or wide batches) ran without it
        params = GAParams(**{"polish": False, "batch": 1, **settings["ga"]})
        rules = StopRules(**{"model_rtol": 0.0, **settings["stop"]})
    except (KeyError, TypeError, ValueError) as exc:
        raise InputError(f"the log's settings are unreadable ({exc})", file=source) from None
    return _ga(scen, params, seed, rules, executor, threads, new, callback, stop, argv, record)


def read_log(path: str | Path) -> RunRecord:
    """Reads a run log (CRC-checked; a log cut short is read to its last generation).

    Returns:
        A :class:`~suspga.log.reader.RunRecord`: ``metadata``, ``generations``,
        ``individuals``, ``best`` (the best feasible design), ``fronts`` and
        ``final_front`` (NSGA-II), ``responses``, ``attachments``.
    """
    return _read_log(Path(path))


# --- the pieces ----------------------------------------------------------------------


def _seed(seed: int) -> int:
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2**63:
        raise InputError(f"must be a whole number in [0, 2^63), got {seed!r}", file="seed")
    return seed


def _new_log(log: str | Path | None) -> Path | None:
    """The log to write, checked new and writable before any work."""
    if log is None:
        return None
    from suspga.log import writer

    return writer.check_new(Path(log))


def _ga_settings(
    scenario: Scenario, population: int | None, generations: int | None, batch: int | None
) -> GAParams:
    """The scenario's GA settings with the caller's overrides."""
    spec = scenario.ga
    overrides = {
        key: _whole(key, value, 2 if key == "population" else 1)
        for key, value in (("population", population), ("generations", generations),
                           ("batch", batch))
        if value is not None
    }  # fmt: skip
    if "population" in overrides and spec.params.elite >= overrides["population"]:
        raise InputError(f"must exceed ga.elite ({spec.params.elite})", file="--population")
    config.free_genes(scenario)
    return replace(spec.params, **overrides)


def _pareto_settings(
    scenario: Scenario, seed: int | None, population: int | None, generations: int | None
) -> ParetoSpec:
    config.free_genes(scenario)
    overrides = {
        key: value
        for key, value in (
            ("population", None if population is None else _whole("population", population, 4)),
            ("generations", None if generations is None else _whole("generations", generations, 1)),
            ("seed", None if seed is None else _seed(seed)),
        )
        if value is not None
    }
    if overrides.get("population", 4) < 4:
        raise InputError("NSGA-II needs a population of at least 4", file="--population")
    return replace(scenario.pareto, **overrides)


def _whole(key: str, value: int, minimum: int) -> int:
    flag = f"--{key}"
    if isinstance(value, bool) or not isinstance(value, int):
        raise InputError(f"must be a whole number, got {value!r}", file=flag)
    if not minimum <= value <= config.MAX_POPULATION:
        raise InputError(f"must be in [{minimum}, {config.MAX_POPULATION}], got {value}", file=flag)
    return value


def _stopper(callback: Callback | None, stop: StopRequest | None):
    """The stop request a run polls, and the per-generation callback that feeds it."""
    request = stop if stop is not None else StopRequest()
    if callback is None:
        return request, []

    def on_stats(stats: GenerationStats) -> None:
        if callback(stats) is False:
            request.request("callback")

    return request, [on_stats]


def _ga(
    scen: Scenario,
    params: GAParams,
    seed: int,
    rules: StopRules,
    executor: str,
    threads: int | None,
    log_path: Path | None,
    callback: Callback | None,
    stop: StopRequest | None,
    argv: Sequence[str],
    record: RunRecord | None,
) -> Result:
    request, on_stats = _stopper(callback, stop)
    study: StudyResult = run_study(
        scen,
        params,
        seed,
        stop=rules,
        threads=threads,
        log_path=log_path,
        argv=argv,
        on_generation=[lambda stats, _ga, f=f: f(stats) for f in on_stats],
        extra_rules=[request],
        resume_from=record,
        executor=executor,
        stop_request=request,
    )
    res = study.result
    return Result(
        algorithm="ga",
        best=study.design,
        objective=res.objective,
        metrics=study.metrics,
        failure=study.failure,
        generations=res.history[-1].generation,
        **_counters(res),
        seed=seed,
        log=log_path,
        history=res.history,
        scenario=scen,
        settings=params,
    )


def _counters(res: GAResult | ParetoResult) -> dict:
    """The Result fields any optimiser's own result gives alike."""
    return {
        "evaluations": res.evaluations,
        "simulations": res.simulations,
        "rounds": res.rounds,
        "stop_reason": res.stop_reason,
        "wall_s": res.wall_s,
        "raw": res,
    }


def _pareto(
    scen: Scenario,
    spec: ParetoSpec,
    executor: str,
    threads: int | None,
    log_path: Path | None,
    callback: Callback | None,
    stop: StopRequest | None,
    argv: Sequence[str],
    record: RunRecord | None = None,
) -> Result:
    request, on_stats = _stopper(callback, stop)
    study: ParetoStudyResult = run_pareto_study(
        scen,
        spec,
        threads=threads,
        log_path=log_path,
        argv=argv,
        on_generation=[lambda entry, f=f: f(entry.stats) for f in on_stats],
        stop_requested=lambda: request.reason,
        executor=executor,
        resume_from=record,
        stop_request=request,
    )
    res = study.result
    return Result(
        algorithm="nsga2",
        best=study.best["design"],
        objective=study.best["objective"],
        metrics=study.best["metrics"],
        failure=study.best["failure"],
        generations=res.history[-1].stats.generation,
        **_counters(res),
        seed=spec.seed,
        log=log_path,
        history=tuple(entry.stats for entry in res.history),
        front=study.front,
        hypervolume=res.hypervolume,
        hypervolume_trace=tuple(entry.hypervolume for entry in res.history),
        reference=tuple(float(v) for v in res.reference),
        weighted_optimum=study.weighted,
        scenario=scen,
        settings=spec,
    )


def _scenario_of(record: RunRecord) -> Scenario:
    """The scenario a log ran, rebuilt from the copy the log carries (checked as any
    scenario is), refused if what it reads has changed since the run: the scenario file
    on disk (against the log's ``scenario.yaml``), the model as simulated (``model.xml``)
    and the road (``road.csv``)."""
    source = str(record.path)
    meta = record.metadata
    try:
        scen_file = meta["scenario_file"]
        raw = json.loads(meta["scenario_resolved"]) if "scenario_resolved" in meta else None
    except (KeyError, ValueError) as exc:
        raise InputError(f"the log's scenario is unreadable ({exc})", file=source) from None
    scen_path = Path(scen_file)
    kept = record.attachments.get("scenario.yaml")
    if kept is not None and scen_path.is_file() and kept != scen_path.read_bytes():
        raise InputError(
            f"{scen_path} has changed since the run; resume needs the scenario it ran",
            file=source,
        )
    if raw is None or (kept is not None and scen_path.is_file()):
        if not scen_path.is_file():
            raise InputError(f"the scenario file {scen_path} is gone", file=source)
        scen = load(scen_path)  # an older log: its file, unchanged
    else:
        folder = Path(meta.get("scenario_dir") or scen_path.parent)
        scen = config.from_mapping(raw, file=scen_file, base_dir=folder)
        check_model(scen)
    # the model as simulated: an older log's MJCF text may differ in form only
    model = record.attachments.get("model.xml") if record.schema_version >= 3 else None
    if scen.name != record.scenario_name or (model is not None and model != model_xml(scen)):
        raise InputError(
            f"the model of {scen_path} has changed since the run (its MJCF or a value)",
            file=source,
        )
    road = record.attachments.get("road.csv")
    if road is not None and not _same_road(road, scen, exact=record.schema_version >= 3):
        raise InputError(f"the road of {scen_path} has changed since the run", file=source)
    return scen


def _same_road(attached: bytes, scen: Scenario, *, exact: bool) -> bool:
    """The log's ``road.csv`` is the road the scenario drives: to the bit (the current
    log writes every float in full), or, for an older log (the whole road, printed to
    1e-6 m), over the stretch the run drives."""
    from suspga.log.writer import road_csv

    now = road_csv(scen)
    if exact:
        return attached == now
    try:
        rows = np.loadtxt(io.BytesIO(attached), delimiter=",", skiprows=1, ndmin=2)
        driven = np.loadtxt(io.BytesIO(now), delimiter=",", skiprows=1, ndmin=2)
    except ValueError:
        return False
    return len(rows) >= len(driven) and bool(
        np.allclose(rows[: len(driven)], driven, rtol=0.0, atol=1e-6)
    )


def _pareto_spec_of(scen: Scenario, saved: Mapping[str, Any]) -> ParetoSpec:
    """The NSGA-II settings a log recorded (its overrides of the scenario's)."""
    reference = saved.get("reference")
    return replace(
        scen.pareto,
        population=int(saved["population"]),
        generations=int(saved["generations"]),
        seed=int(saved["seed"]),
        eta_crossover=float(saved["eta_crossover"]),
        eta_mutation=float(saved["eta_mutation"]),
        reference=None if reference is None else tuple(float(v) for v in reference),
    )
