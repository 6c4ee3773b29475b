"""The run log: one MCAP file per run, written as the optimiser goes (an edge module).

Written with ``foxglove-sdk`` (CRCs on, zstd chunks). The writer is an optimiser
callback: after every generation it writes that generation's statistics and
individuals and *flushes the chunk*, so a run killed at any moment leaves a file
readable up to its last completed generation.

Contents (topics; JSON schemas are in :data:`SCHEMAS`):

- metadata ``suspga``: the vehicle kind and the log's schema version
  (:mod:`suspga.log.schema`), scenario name and resolved settings, seed, command
  line, versions of suspga, mujoco, numpy and Python, CPU count;
- attachments: ``model.xml`` (the simulated model's MJCF with the scenario's values,
  timestep and integrator, every number to the bit), ``scenario.yaml``, ``road.csv``
  (the road profile, full precision), and at the end ``best.xml`` (the best design's
  model);
- ``/suspga/generation``: best, mean, std, evaluations, simulations, elapsed per generation;
- ``/suspga/individual``: every evaluated individual (genes, objective, metrics, cached,
  failure);
- ``/suspga/response/improvement``: the best design's response whenever the best
  changes (fields: the kind's signal table);
- ``/suspga/response/best``, ``/harder``, ``/softer``: the final best and two comparison
  designs (the report's Figs. 8-11);
- ``/tf`` (``foxglove.FrameTransforms``) and ``/scene`` (``foxglove.SceneUpdate``): a 3D
  replay of the final best driving the road.

Timestamps: the log's time axis is simulation time from the run's start, so that a
viewer's time-axis plots and 3D replay cover just the road. Responses and the replay
sit at start + simulation time; the optimisation topics (generations, individuals,
GA state, fronts) at the start, in the order written, their wall-clock time in their
``elapsed_s`` field (their plots use the generation as the x axis).
"""

from __future__ import annotations

import dataclasses
import functools
import json
import os
import platform
import re
import tempfile
import time
from collections.abc import Mapping, Sequence
from datetime import UTC, datetime
from pathlib import Path

import foxglove
import mujoco
import numpy as np
from foxglove import channels
from foxglove.mcap import MCAPWriteOptions

from suspga import __version__
from suspga.config.scenario import Scenario
from suspga.errors import InputError
from suspga.log import scene
from suspga.log.reader import RunRecord
from suspga.log.schema import METADATA, SCHEMA_VERSION, SCHEMAS, TOPICS, response_schema
from suspga.optim.ga import GAState
from suspga.optim.pareto import FrontStats, ParetoResult
from suspga.optim.problem import Record
from suspga.optim.termination import GenerationStats
from suspga.roads.profile import RoadInput, as_profile
from suspga.sim.model import model_xml
from suspga.vehicles import components
from suspga.vehicles.base import Responses

RESPONSE_RATE_HZ = 200.0  # response samples in the log; the metrics use every step
IMPROVEMENT_RATE_HZ = 20.0  # the responses logged at every new best: lighter


def default_log_path(scen: Scenario, seed: int, folder: Path = Path("logs")) -> Path:
    """``logs/<scenario>-<UTC time>-seed<N>.mcap``, the name made a safe file name (letters,
    digits, ``.``, ``_`` and ``-``; anything else becomes ``-``)."""
    stamp = datetime.now(UTC).strftime("%Y%m%dT%H%M%SZ")
    stem = re.sub(r"[^A-Za-z0-9._-]", "-", scen.name).lstrip(".-") or "scenario"
    return folder / f"{stem}-{stamp}-seed{seed}.mcap"


def check_writable(path: Path, flag: str = "--log") -> None:
    """Refuses a log path before any simulation: missing or unwritable folder, no space."""
    folder = path.resolve().parent
    if not folder.is_dir():
        raise InputError(f"log folder {folder} does not exist", file=flag)
    if path.exists() and path.is_dir():
        raise InputError(f"{path} is a folder", file=flag)
    try:
        with tempfile.TemporaryFile(dir=folder) as probe:
            probe.write(b"\0" * 65536)
            probe.flush()
            os.fsync(probe.fileno())
    except OSError as exc:
        raise InputError(f"cannot write in {folder} ({exc.strerror or exc})", file=flag) from None
    free = os.statvfs(folder)
    if free.f_bavail * free.f_frsize < 16 * 1024 * 1024:
        raise InputError(f"less than 16 MB free in {folder}", file=flag)


def check_new(path: Path, flag: str = "--log") -> Path:
    """A log path that does not exist yet (a log is never overwritten) and
    :func:`check_writable`; the path."""
    if path.exists():
        raise InputError(f"{path} exists; choose another log", file=flag)
    check_writable(path, flag)
    return path


class LogWriteError(InputError):
    """The log could not be written (a full disk, a lost device)."""


def _guarded(method):
    """A RunLog method whose write failure is one clear error: what happened, and that
    the file is readable to its last complete generation and resumes from there."""

    @functools.wraps(method)
    def wrapper(self: RunLog, *args, **kwargs):
        try:
            return method(self, *args, **kwargs)
        except (RuntimeError, OSError) as exc:
            self.failed = True
            done = self._generation - 1
            raise LogWriteError(
                f"writing the log failed ({str(exc)[:100]}); it is readable to generation "
                f"{done} and continues with: suspga optimize --resume {self.path}",
                file=str(self.path),
            ) from None

    return wrapper


def road_csv(scen: Scenario) -> bytes:
    """The road the run drove as the log attaches it (``road.csv``): the profile's
    samples up to the farthest point a tyre reached (the fastest speed's run, its
    contact length and one sample more), every float written with ``repr`` so that
    it reads back to the bit; a run over 2 s of a long measured road attaches 2 s of it."""
    profile = as_profile(scen.road)
    dt = scen.simulation.timestep_s
    reach = max(v * (scen.at_speed(v).nstep - 1) * dt for v in scen.speeds)
    reach += scen.road_envelope_m
    end = int(np.searchsorted(profile.distance_m, profile.distance_m[0] + reach, "right")) + 1
    rows = "\n".join(
        f"{float(d)!r},{float(z)!r}"
        for d, z in zip(profile.distance_m[:end], profile.elevation_m[:end], strict=True)
    )
    return f"distance_m,elevation_m\n{rows}\n".encode()


class RunLog:
    """Writes one run's MCAP log; use as a context manager.

    Args:
        path: the file to create (must not exist).
        scen: the scenario.
        seed: the run's seed.
        argv: the command line.
        settings: extra resolved settings for the metadata (GA parameters...).
    """

    def __init__(
        self,
        path: Path,
        scen: Scenario,
        *,
        seed: int,
        argv: Sequence[str],
        settings: Mapping[str, object] | None = None,
    ):
        self.path = Path(path)
        self.scenario = scen
        self.start_ns = time.time_ns()
        self._context = foxglove.Context()
        self._writer = foxglove.open_mcap(
            self.path,
            context=self._context,
            writer_options=MCAPWriteOptions(
                chunk_size=4 * 1024 * 1024,
                calculate_chunk_crcs=True,
                calculate_data_section_crc=True,
                calculate_summary_section_crc=True,
                calculate_attachment_crcs=True,
            ),
        )
        schemas = {**SCHEMAS, "suspga.Response": response_schema(scen.kind)}
        self._channels = {
            topic: foxglove.Channel(
                topic,
                schema=foxglove.Schema(
                    name=name,
                    encoding="jsonschema",
                    data=json.dumps(schemas[name]).encode(),
                ),
                message_encoding="json",
                context=self._context,
            )
            for topic, name in TOPICS.items()
        }
        self._replay = {
            scene.TF: channels.FrameTransformsChannel(scene.TF, context=self._context),
            scene.MOVING: channels.SceneUpdateChannel(scene.MOVING, context=self._context),
            scene.STATIC: channels.SceneUpdateChannel(scene.STATIC, context=self._context),
        }
        self._generation = 0
        self._index = 0
        self.failed = False
        self._best: float = float("inf")
        self.closed = False
        self._write_header(seed, argv, settings or {})

    # --- lifecycle -------------------------------------------------------------------
    def __enter__(self) -> RunLog:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Finishes the file (summary, indexes, CRCs). A log whose writing failed (a
        full disk) is left as it is: readable to its last complete generation."""
        if not self.closed:
            self.closed = True
            try:
                self._writer.close()
            except (RuntimeError, OSError):
                if not self.failed:
                    raise

    # --- contents --------------------------------------------------------------------
    def _write_header(self, seed: int, argv: Sequence[str], settings: Mapping[str, object]):
        scen = self.scenario
        meta = {
            "schema_version": str(SCHEMA_VERSION),
            "kind": scen.kind.name,
            "components": components.to_json(scen.components),
            **(
                {"controls": json.dumps([[k, dataclasses.asdict(c)] for k, c in scen.controls])}
                if scen.controls
                else {}
            ),
            "scenario": scen.name,
            "scenario_file": scen.source,
            "scenario_resolved": json.dumps(_jsonable(scen.raw)),
            "scenario_dir": str(scen.base_dir),
            "genes": json.dumps({g.name: [g.low, g.high] for g in scen.design}),
            "parameters": json.dumps(scen.parameters()),
            "seed": str(seed),
            "command": json.dumps(list(argv)),
            "settings": json.dumps(_jsonable(settings)),
            "suspga": __version__,
            "mujoco": mujoco.__version__,
            "numpy": np.__version__,
            "python": platform.python_version(),
            "cpu_count": str(os.cpu_count()),
            "platform": platform.platform(),
            "start_utc": datetime.now(UTC).isoformat(),
        }
        self._writer.write_metadata(METADATA, meta)
        attachments = [("model.xml", "application/xml", model_xml(scen))]
        if Path(scen.source).is_file():
            attachments.append(
                ("scenario.yaml", "application/yaml", Path(scen.source).read_bytes())
            )
        attachments.append(("road.csv", "text/csv", road_csv(scen)))
        for name, media, data in attachments:
            self._attach(name, media, data, self.start_ns)
        self._writer.flush()

    @_guarded
    def individuals(self, records: Sequence[Record]) -> None:
        """Listener for :class:`~suspga.optim.problem.CachedObjective`: logs each record."""
        names = self.scenario_genes
        for r in records:
            self._channels["/suspga/individual"].log(
                _present(
                    {
                        "generation": self._generation,
                        "index": self._index,
                        "genes": dict(zip(names, map(float, r.genes), strict=True)),
                        "objective": _finite(r.objective),
                        "metrics": {k: _finite(v) for k, v in r.metrics.items()},
                        "cached": r.cached,
                        "failure": r.failure,
                    }
                ),
                log_time=self.start_ns,
            )
            self._index += 1

    @property
    def scenario_genes(self) -> tuple[str, ...]:
        return tuple(g.name for g in self.scenario.genes)

    @_guarded
    def state(self, snapshot: GAState, elapsed_s: float) -> None:
        """Logs the GA state after a generation (flushed with the generation)."""
        self._channels["/suspga/state"].log(
            _state_message(
                snapshot.generation,
                snapshot.population.tolist(),
                [_finite(v) for v in snapshot.objective],
                json.dumps(snapshot.rng_state),
            ),
            log_time=self.start_ns,
        )

    @_guarded
    def carry_over(self, record: RunRecord, upto: int) -> None:
        """Copies a previous log's generations 0..upto into this one (for resume), in
        this version's message shapes (the reader reads every version alike)."""
        states = [
            _state_message(x["generation"], x["population"], x["objective"], x["rng_state"])
            for x in record.states
            if x["generation"] <= upto
        ]
        for topic, items in (
            (
                "/suspga/individual",
                [_present(i) for i in record.individuals if i["generation"] <= upto],
            ),
            ("/suspga/state", states),
            ("/suspga/pareto/front", [f for f in record.fronts if f["generation"] <= upto]),
            ("/suspga/generation", [g for g in record.generations if g["generation"] <= upto]),
        ):
            for item in items:
                self._channels[topic].log(item, log_time=self.start_ns)
        self._index = sum(1 for i in record.individuals if i["generation"] <= upto)
        self._generation = upto + 1
        finite = [
            g["best"]
            for g in record.generations
            if g["generation"] <= upto and g["best"] is not None
        ]
        self._best = min(finite, default=float("inf"))
        self._writer.flush()

    @_guarded
    def generation(self, stats: GenerationStats, best_genes: np.ndarray) -> bool:
        """Logs a finished generation and flushes; returns True if the best improved."""
        names = self.scenario_genes
        self._channels["/suspga/generation"].log(
            {
                "generation": stats.generation,
                "best": _finite(stats.best),
                "mean": _finite(stats.mean),
                "std": _finite(stats.std),
                "evaluations": stats.evaluations,
                "simulations": stats.simulations,
                "elapsed_s": stats.elapsed_s,
                "rounds": stats.rounds,
                "polish": stats.polish,
                "best_genes": {
                    n: _finite(float(v)) for n, v in zip(names, best_genes, strict=True)
                },
            },
            log_time=self.start_ns,
        )
        improved = stats.best < self._best
        self._best = min(self._best, stats.best)
        self._generation = stats.generation + 1
        self._writer.flush()
        return improved

    @_guarded
    def front(self, entry: FrontStats, objectives: Sequence[str]) -> None:
        """Logs an NSGA-II generation: its statistics and its front; flushes."""
        self._channels["/suspga/pareto/front"].log(
            self._front_message(entry, objectives),
            log_time=self.start_ns,
        )
        first = entry.genes[0] if len(entry.genes) else np.full(len(self.scenario_genes), np.nan)
        self.generation(entry.stats, first)

    @_guarded
    def final_front(
        self, result: ParetoResult, objectives: Sequence[str], weighted: Mapping | None
    ) -> None:
        """Logs the final front, its reference point and the weighted-sum optimum."""
        last = result.history[-1]
        message = self._front_message(
            FrontStats(
                last.stats, result.genes, result.objectives, result.hypervolume, result.reference
            ),
            objectives,
        )
        message["reference"] = [float(v) for v in result.reference]
        if weighted:
            message["weighted_optimum"] = _jsonable(weighted)
        message["constraints"] = [
            _present({"metric": c.metric, "min": c.low, "max": c.high})
            for c in (self.scenario.pareto.constraints if self.scenario.pareto else ())
        ]
        self._channels["/suspga/pareto/final"].log(message, log_time=self.start_ns)
        self._writer.flush()

    def _front_message(self, entry: FrontStats, objectives: Sequence[str]) -> dict:
        names = self.scenario_genes
        return {
            "generation": entry.stats.generation,
            "objectives": list(objectives),
            "hypervolume": entry.hypervolume,
            **_present({"hypervolume_percent": hypervolume_percent(entry)}),
            "evaluations": entry.stats.evaluations,
            "simulations": entry.stats.simulations,
            "elapsed_s": entry.stats.elapsed_s,
            "points": [
                {
                    "genes": dict(zip(names, map(float, x), strict=True)),
                    "objectives": dict(zip(objectives, map(float, f), strict=True)),
                }
                for x, f in zip(entry.genes, entry.objectives, strict=True)
            ],
        }

    @_guarded
    def response(
        self,
        topic: str,
        responses: Responses,
        index: int,
        genes: Mapping[str, float],
        *,
        generation: int,
        label: str,
        road: RoadInput,
    ) -> None:
        """Logs one design's response at ``RESPONSE_RATE_HZ`` (``IMPROVEMENT_RATE_HZ`` on
        the improvement topic), at simulation time."""
        channel = self._channels[topic]
        rate = IMPROVEMENT_RATE_HZ if topic.endswith("/improvement") else RESPONSE_RATE_HZ
        step = max(1, round(1.0 / (rate * responses.timestep_s)))
        genes = dict(genes)
        signals = {s.name: getattr(responses, s.field)[index] for s in self.scenario.kind.signals}
        for k in range(0, len(responses.time_s), step):
            t = float(responses.time_s[k])
            channel.log(
                {
                    "label": label,
                    "generation": generation,
                    "genes": genes,
                    "t": t,
                    **{name: float(values[k]) for name, values in signals.items()},
                    "road": float(road.elevation_m[k]),
                },
                log_time=self.start_ns + round(t * scene.NS),
            )

    @_guarded
    def replay(
        self,
        responses: Responses,
        index: int,
        road: RoadInput,
        params: Mapping[str, float],
    ) -> None:
        """The 3D replay of one design (``suspga.log.scene``): the road surface, the
        wheels, the bodies and the springs as the kind's rig draws them.

        Args:
            responses: the design's responses (``index`` selects it).
            index: which row of ``responses``.
            road: the front wheel's road input.
            params: the design's full parameters.
        """
        rig = self.scenario.kind.rig(responses, index, params, road.distance_m)
        tracks = {name: self.scenario.road_input(track=name) for name in rig.tracks}
        for topic, log_time, message in scene.frames(rig, road, self.start_ns, tracks):
            self._replay[topic].log(message, log_time=log_time)
        self._writer.flush()

    @_guarded
    def attach_best(self, design: Mapping[str, float]) -> None:
        """Attaches ``best.xml``: the model of the best design, as simulated."""
        self._attach(
            "best.xml", "application/xml", model_xml(self.scenario, design), time.time_ns()
        )
        self._writer.flush()

    def _attach(self, name: str, media: str, data: bytes, log_time: int) -> None:
        self._writer.attach(
            log_time=log_time, create_time=log_time, name=name, media_type=media, data=data
        )


def hypervolume_percent(entry: FrontStats) -> float | None:
    """The front's hypervolume as a percentage of the box from the origin to the
    reference point (objectives are non-negative metrics): a number the viewer's axes
    read, where the raw product of units is often below 0.001. None without a
    reference."""
    if entry.reference is None or not (np.asarray(entry.reference) > 0).all():
        return None
    return 100.0 * entry.hypervolume / float(np.prod(entry.reference))


def _present(message: Mapping) -> dict:
    """The message without its null fields: the viewer's schemas have one type per field."""
    return {k: v for k, v in message.items() if v is not None}


def _state_message(
    generation: int, population: list, objective: Sequence[float | None], rng_state: str
) -> dict:
    """The GA state as an array of objects (the viewer reads no arrays of arrays)."""
    return {
        "generation": generation,
        "population": [
            _present({"genes": list(x), "objective": f})
            for x, f in zip(population, objective, strict=True)
        ],
        "rng_state": rng_state,
    }


def _finite(value: float) -> float | None:
    return float(value) if np.isfinite(value) else None


def _jsonable(value: object) -> object:
    """YAML-loaded values and dataclass-ish settings as plain JSON types."""
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    if isinstance(value, float | int | str | bool) or value is None:
        return value
    if hasattr(value, "__dataclass_fields__"):
        return {k: _jsonable(getattr(value, k)) for k in value.__dataclass_fields__}
    return str(value)
