"""The run log: one MCAP file per run, written as the optimiser goes (an edge module).

Written with ``foxglove-sdk`` (CRCs on, zstd chunks). The writer is an optimiser
callback: after every generation it writes that generation's statistics and
individuals and *flushes the chunk*, so a run killed at any moment leaves a file
readable up to its last completed generation.

Contents (topics; JSON schemas are in :data:`SCHEMAS`):

- metadata ``suspga``: scenario name and resolved settings, seed, command line,
  versions of suspga, mujoco, numpy and Python, CPU count;
- attachments: ``model.xml`` (the compiled model's MJCF with the scenario's values),
  ``scenario.yaml``, ``road.csv`` (the road profile);
- ``/suspga/generation``: best, mean, std, evaluations, simulations, elapsed per generation;
- ``/suspga/individual``: every evaluated individual (genes, objective, metrics, cached,
  failure);
- ``/suspga/response/improvement``: the best design's response whenever the best changes;
- ``/suspga/response/best``, ``/harder``, ``/softer``: the final best and two comparison
  designs (the report's Figs. 8-11);
- ``/tf`` (``foxglove.FrameTransforms``) and ``/scene`` (``foxglove.SceneUpdate``): a 3D
  replay of the final best driving the road.

Timestamps: optimisation topics at the run's wall-clock time; responses and the 3D
replay at run start + simulation time.
"""

from __future__ import annotations

import json
import os
import platform
import tempfile
import time
from collections.abc import Mapping, Sequence
from datetime import UTC, datetime
from pathlib import Path

import foxglove
import mujoco
import numpy as np
from foxglove import channels
from foxglove import messages as fm
from foxglove.mcap import MCAPWriteOptions

from suspga import __version__, roads, vehicle
from suspga.errors import InputError
from suspga.logreader import RunRecord
from suspga.optim.ga import GAState
from suspga.optim.pareto import FrontStats, ParetoResult
from suspga.optim.problem import Record
from suspga.optim.termination import GenerationStats
from suspga.responses import HalfCarResponses, Responses
from suspga.scenario import Scenario

NS = 1_000_000_000
RESPONSE_RATE_HZ = 200.0  # response samples in the log; the metrics use every step
IMPROVEMENT_RATE_HZ = 20.0  # the responses logged at every new best: lighter
REPLAY_RATE_HZ = 50.0  # 3D replay frames

_NUMBER = {"type": "number"}
_GENES = {"type": "object", "additionalProperties": {"type": "number"}}
SCHEMAS: dict[str, dict] = {
    "suspga.Generation": {
        "title": "suspga.Generation",
        "description": "Statistics of one GA generation (objective over finite values).",
        "type": "object",
        "properties": {
            "generation": {"type": "integer"},
            "best": _NUMBER,
            "mean": _NUMBER,
            "std": _NUMBER,
            "evaluations": {"type": "integer", "description": "requested, cumulative"},
            "simulations": {"type": "integer", "description": "rollouts run, cumulative"},
            "elapsed_s": _NUMBER,
            "best_genes": _GENES,
        },
    },
    "suspga.Individual": {
        "title": "suspga.Individual",
        "description": "One evaluated design. Metrics in SI units; null when failed.",
        "type": "object",
        "properties": {
            "generation": {"type": "integer"},
            "index": {"type": "integer"},
            "genes": _GENES,
            "objective": {"type": ["number", "null"]},
            "metrics": {"type": "object"},
            "cached": {"type": "boolean"},
            "failure": {"type": ["string", "null"]},
        },
    },
    "suspga.Response": {
        "title": "suspga.Response",
        "description": "One sample of a design's response, from static equilibrium (SI).",
        "type": "object",
        "properties": {
            "label": {"type": "string"},
            "generation": {"type": "integer"},
            "genes": _GENES,
            "t": _NUMBER,
            "z1": _NUMBER,
            "z2": _NUMBER,
            "z1_acc": _NUMBER,
            "travel": _NUMBER,
            "tire_force": _NUMBER,
            "road": _NUMBER,
            **{
                name: _NUMBER
                for name in (
                    "heave",
                    "pitch",
                    "heave_acc",
                    "pitch_acc",
                    "seat_acc",
                    "front_travel",
                    "rear_travel",
                    "front_tire_force",
                    "rear_tire_force",
                )
            },
        },
    },
}
SCHEMAS["suspga.GAState"] = {
    "title": "suspga.GAState",
    "description": "The GA's state after a generation, to resume the run from the log.",
    "type": "object",
    "properties": {
        "generation": {"type": "integer"},
        "population": {"type": "array", "items": {"type": "array", "items": _NUMBER}},
        "objective": {"type": "array", "items": {"type": ["number", "null"]}},
        "rng_state": {"type": "string", "description": "JSON of numpy bit_generator.state"},
    },
}
_POINT = {
    "type": "object",
    "properties": {"genes": _GENES, "objectives": _GENES},
}
SCHEMAS["suspga.Front"] = {
    "title": "suspga.Front",
    "description": "An NSGA-II generation's Pareto front (feasible, non-dominated), SI units.",
    "type": "object",
    "properties": {
        "generation": {"type": "integer"},
        "objectives": {"type": "array", "items": {"type": "string"}},
        "hypervolume": _NUMBER,
        "reference": {"type": "array", "items": _NUMBER},
        "evaluations": {"type": "integer"},
        "simulations": {"type": "integer"},
        "elapsed_s": _NUMBER,
        "points": {"type": "array", "items": _POINT},
        "weighted_optimum": {"type": ["object", "null"], "description": "final front only"},
        "constraints": {"type": "array", "description": "final front only: metric, min, max"},
    },
}
TOPICS = {
    "/suspga/generation": "suspga.Generation",
    "/suspga/pareto/front": "suspga.Front",
    "/suspga/pareto/final": "suspga.Front",
    "/suspga/state": "suspga.GAState",
    "/suspga/individual": "suspga.Individual",
    "/suspga/response/improvement": "suspga.Response",
    "/suspga/response/best": "suspga.Response",
    "/suspga/response/harder": "suspga.Response",
    "/suspga/response/softer": "suspga.Response",
}
# the report's "harder" design (Figs. 8-9); its "softer" one is misprinted (the same
# numbers), so the softer design mirrors the harder one about the optimum, gene by gene
# on a log scale: softer = optimum^2 / harder, within the bounds
HARDER = {"ks": 120000.0, "cs": 80000.0}


def comparison_designs(
    best: Mapping[str, float], low: Mapping[str, float], high: Mapping[str, float]
) -> dict[str, dict[str, float]]:
    """The harder and softer designs shown beside the optimum."""
    harder = {**best, **{k: v for k, v in HARDER.items() if k in best}}
    softer = {
        k: (min(max(best[k] ** 2 / harder[k], low[k]), high[k]) if k in HARDER else best[k])
        for k in best
    }
    return {"harder": harder, "softer": softer}


def default_log_path(scen: Scenario, seed: int, folder: Path = Path("logs")) -> Path:
    """``logs/<scenario>-<UTC time>-seed<N>.mcap``."""
    stamp = datetime.now(UTC).strftime("%Y%m%dT%H%M%SZ")
    return folder / f"{scen.name}-{stamp}-seed{seed}.mcap"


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


def compiled_mjcf(scen: Scenario) -> bytes:
    """The compiled model's MJCF with the scenario's parameter values written in."""
    model = mujoco.MjModel.from_xml_path(str(scen.model_path))
    vehicle.write_parameters(model, scen.parameters())
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / "model.xml"
        mujoco.mj_saveLastXML(str(out), model)
        return out.read_bytes()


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
        self._channels = {
            topic: foxglove.Channel(
                topic,
                schema=foxglove.Schema(
                    name=name, encoding="jsonschema", data=json.dumps(SCHEMAS[name]).encode()
                ),
                message_encoding="json",
                context=self._context,
            )
            for topic, name in TOPICS.items()
        }
        self._tf = channels.FrameTransformsChannel("/tf", context=self._context)
        self._scene = channels.SceneUpdateChannel("/scene", context=self._context)
        self._generation = 0
        self._index = 0
        self._best: float = float("inf")
        self.closed = False
        self._write_header(seed, argv, settings or {})

    # --- lifecycle -------------------------------------------------------------------
    def __enter__(self) -> RunLog:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Finishes the file (summary, indexes, CRCs)."""
        if not self.closed:
            self._writer.close()
            self.closed = True

    # --- contents --------------------------------------------------------------------
    def _write_header(self, seed: int, argv: Sequence[str], settings: Mapping[str, object]):
        scen = self.scenario
        meta = {
            "scenario": scen.name,
            "scenario_file": scen.source,
            "scenario_resolved": json.dumps(_jsonable(scen.raw)),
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
        self._writer.write_metadata("suspga", meta)
        attachments = [("model.xml", "application/xml", compiled_mjcf(scen))]
        if Path(scen.source).is_file():
            attachments.append(
                ("scenario.yaml", "application/yaml", Path(scen.source).read_bytes())
            )
        profile = roads.as_profile(scen.road)
        rows = "\n".join(
            f"{d:.6f},{z:.9f}" for d, z in zip(profile.distance_m, profile.elevation_m, strict=True)
        )
        attachments.append(("road.csv", "text/csv", f"distance_m,elevation_m\n{rows}\n".encode()))
        for name, media, data in attachments:
            self._writer.attach(
                log_time=self.start_ns,
                create_time=self.start_ns,
                name=name,
                media_type=media,
                data=data,
            )
        self._writer.flush()

    def individuals(self, records: Sequence[Record]) -> None:
        """Listener for :class:`~suspga.optim.problem.CachedObjective`: logs each record."""
        names = self.scenario_genes
        now = time.time_ns()
        for r in records:
            self._channels["/suspga/individual"].log(
                {
                    "generation": self._generation,
                    "index": self._index,
                    "genes": dict(zip(names, map(float, r.genes), strict=True)),
                    "objective": _finite(r.objective),
                    "metrics": {k: _finite(v) for k, v in r.metrics.items()},
                    "cached": r.cached,
                    "failure": r.failure,
                },
                log_time=now,
            )
            self._index += 1

    @property
    def scenario_genes(self) -> tuple[str, ...]:
        return tuple(g.name for g in self.scenario.genes)

    def state(self, snapshot: GAState, elapsed_s: float) -> None:
        """Logs the GA state after a generation (flushed with the generation)."""
        self._channels["/suspga/state"].log(
            {
                "generation": snapshot.generation,
                "population": snapshot.population.tolist(),
                "objective": [_finite(v) for v in snapshot.objective],
                "rng_state": json.dumps(snapshot.rng_state),
            },
            log_time=self.start_ns + int(elapsed_s * NS),
        )

    def carry_over(self, record: RunRecord, upto: int) -> None:
        """Copies a previous log's generations 0..upto into this one (for resume)."""
        for topic, items in (
            ("/suspga/individual", [i for i in record.individuals if i["generation"] <= upto]),
            ("/suspga/state", [x for x in record.states if x["generation"] <= upto]),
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
                "best_genes": {
                    n: _finite(float(v)) for n, v in zip(names, best_genes, strict=True)
                },
            },
            log_time=self.start_ns + int(stats.elapsed_s * NS),
        )
        improved = stats.best < self._best
        self._best = min(self._best, stats.best)
        self._generation = stats.generation + 1
        self._writer.flush()
        return improved

    def front(self, entry: FrontStats, objectives: Sequence[str]) -> None:
        """Logs an NSGA-II generation: its statistics and its front; flushes."""
        self._channels["/suspga/pareto/front"].log(
            self._front_message(entry, objectives),
            log_time=self.start_ns + int(entry.stats.elapsed_s * NS),
        )
        first = entry.genes[0] if len(entry.genes) else np.full(len(self.scenario_genes), np.nan)
        self.generation(entry.stats, first)

    def final_front(
        self, result: ParetoResult, objectives: Sequence[str], weighted: Mapping | None
    ) -> None:
        """Logs the final front, its reference point and the weighted-sum optimum."""
        last = result.history[-1]
        message = self._front_message(
            FrontStats(last.stats, result.genes, result.objectives, result.hypervolume), objectives
        )
        message["reference"] = [float(v) for v in result.reference]
        message["weighted_optimum"] = _jsonable(weighted) if weighted else None
        message["constraints"] = [
            {"metric": c.metric, "min": c.low, "max": c.high}
            for c in (self.scenario.pareto.constraints if self.scenario.pareto else ())
        ]
        self._channels["/suspga/pareto/final"].log(
            message, log_time=self.start_ns + int(result.wall_s * NS)
        )
        self._writer.flush()

    def _front_message(self, entry: FrontStats, objectives: Sequence[str]) -> dict:
        names = self.scenario_genes
        return {
            "generation": entry.stats.generation,
            "objectives": list(objectives),
            "hypervolume": entry.hypervolume,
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

    def response(
        self,
        topic: str,
        responses: Responses,
        index: int,
        genes: Mapping[str, float],
        *,
        generation: int,
        label: str,
        road: roads.RoadInput,
    ) -> None:
        """Logs one design's response at ``RESPONSE_RATE_HZ`` (``IMPROVEMENT_RATE_HZ`` on
        the improvement topic), at simulation time."""
        channel = self._channels[topic]
        dt = float(responses.time_s[1] - responses.time_s[0])
        rate = IMPROVEMENT_RATE_HZ if topic.endswith("/improvement") else RESPONSE_RATE_HZ
        step = max(1, round(1.0 / (rate * dt)))
        genes = dict(genes)
        signals = _signals(responses, index)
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
                log_time=self.start_ns + round(t * NS),
            )

    def replay(
        self,
        responses: Responses | HalfCarResponses,
        index: int,
        road: roads.RoadInput,
        params: Mapping[str, float] | None = None,
    ) -> None:
        """The 3D replay of one design at ``REPLAY_RATE_HZ``: the road surface, the
        wheels, the body (heaving, and pitching for a half car) and the springs.

        Args:
            responses: the design's responses (``index`` selects it).
            index: which row of ``responses``.
            road: the front wheel's road input.
            params: the design's full parameters (a half car's a and b), if a half car.
        """
        start = self.start_ns
        self._scene.log(fm.SceneUpdate(entities=[_road_entity(road)]), log_time=start)
        half = isinstance(responses, HalfCarResponses)
        if half:
            a, b = float(params["a"]), float(params["b"])
            wheels = {"front_wheel": (0.0, responses.front_wheel_disp_m, a),
                      "rear_wheel": (-(a + b), responses.rear_wheel_disp_m, -b)}  # fmt: skip
            bottom = 0.35  # the body's underside above the CG, as drawn
            body = _body_entity(a + b + 1.4, 0.35, bottom)
        else:
            wheels = {"wheel": (0.0, responses.wheel_disp_m, 0.0)}
            bottom = -0.15
            body = _body_entity(1.2, 0.3, bottom)
        self._scene.log(
            fm.SceneUpdate(entities=[*(_wheel_entity(w) for w in wheels), body]), log_time=start
        )
        dt = float(road.time_s[1] - road.time_s[0])
        step = max(1, round(1.0 / (REPLAY_RATE_HZ * dt)))
        for k in range(0, road.nstep, step):
            t_ns = start + round(float(road.time_s[k]) * NS)
            x = float(road.distance_m[k])
            if half:  # the CG a behind the front wheel, the body level with the wheels
                pitch = float(responses.pitch_rad[index, k])
                body_x, body_z = x - a, WHEEL_RADIUS + float(responses.heave_m[index, k])
            else:  # the body above the wheel
                pitch = 0.0
                body_x = x
                body_z = WHEEL_RADIUS + BODY_HEIGHT + float(responses.body_disp_m[index, k])
            transforms = [_transform("body", body_x, body_z, pitch)]
            coils = []
            for name, (offset, disp, arm) in wheels.items():
                z_wheel = WHEEL_RADIUS + float(disp[index, k])
                transforms.append(_transform(name, x + offset, z_wheel, 0.0))
                # the spring's top: the body's underside above the axle (pitch > 0: nose down)
                top = body_z + bottom * np.cos(pitch) - arm * np.sin(pitch)
                coils.append(_coil(x + offset, z_wheel, top))
            self._tf.log(fm.FrameTransforms(transforms=transforms), log_time=t_ns)
            self._scene.log(
                fm.SceneUpdate(
                    entities=[
                        _line_entity(f"spring_{i}", points, (0.85, 0.6, 0.2), 0.06)
                        for i, points in enumerate(coils)
                    ]
                ),
                log_time=t_ns,
            )
        self._writer.flush()


WHEEL_RADIUS = 0.3  # m, as drawn and as in the MJCF
BODY_HEIGHT = 0.9  # m, the quarter car's body above its wheel centre, as drawn
_IDENTITY = fm.Quaternion(x=0.0, y=0.0, z=0.0, w=1.0)
_ORIGIN = fm.Pose(position=fm.Vector3(x=0.0, y=0.0, z=0.0), orientation=_IDENTITY)


def _transform(frame: str, x: float, z: float, pitch: float) -> fm.FrameTransform:
    """A frame at (x, 0, z) in the world, rotated by ``pitch`` about y (rad)."""
    return fm.FrameTransform(
        parent_frame_id="world",
        child_frame_id=frame,
        translation=fm.Vector3(x=x, y=0.0, z=z),
        rotation=fm.Quaternion(
            x=0.0, y=float(np.sin(pitch / 2)), z=0.0, w=float(np.cos(pitch / 2))
        ),
    )


def _line_entity(
    name: str, points: list[fm.Point3], rgb: tuple[float, float, float], thickness: float
) -> fm.SceneEntity:
    return fm.SceneEntity(
        frame_id="world",
        id=name,
        lines=[
            fm.LinePrimitive(
                type=fm.LinePrimitiveLineType.LineStrip,
                pose=_ORIGIN,
                thickness=thickness,
                scale_invariant=False,
                points=points,
                color=fm.Color(r=rgb[0], g=rgb[1], b=rgb[2], a=1.0),
            )
        ],
    )


def _road_entity(road: roads.RoadInput) -> fm.SceneEntity:
    """The road surface under the front wheel's path (at most about 4,000 points)."""
    x = road.distance_m[:: max(1, len(road.distance_m) // 4000)]
    z = np.interp(x, road.distance_m, road.elevation_m)
    points = [fm.Point3(x=float(a), y=0.0, z=float(b)) for a, b in zip(x, z, strict=True)]
    return _line_entity("road", points, (0.3, 0.3, 0.3), 0.05)


def _wheel_entity(frame: str) -> fm.SceneEntity:
    return fm.SceneEntity(
        frame_id=frame,
        id=frame,
        frame_locked=True,
        cylinders=[
            fm.CylinderPrimitive(
                pose=fm.Pose(
                    position=fm.Vector3(x=0.0, y=0.0, z=0.0),
                    orientation=fm.Quaternion(x=0.7071068, y=0.0, z=0.0, w=0.7071068),
                ),
                size=fm.Vector3(x=2 * WHEEL_RADIUS, y=2 * WHEEL_RADIUS, z=0.2),
                bottom_scale=1.0,
                top_scale=1.0,
                color=fm.Color(r=0.1, g=0.1, b=0.1, a=1.0),
            )
        ],
    )


def _body_entity(length: float, height: float, bottom: float) -> fm.SceneEntity:
    """The body: a box ``length`` x 0.8 x ``height`` m whose underside is ``bottom`` m
    above its frame (the quarter car's frame at its centre: bottom = -height/2)."""
    return fm.SceneEntity(
        frame_id="body",
        id="body",
        frame_locked=True,
        cubes=[
            fm.CubePrimitive(
                pose=fm.Pose(
                    position=fm.Vector3(x=0.0, y=0.0, z=bottom + height / 2), orientation=_IDENTITY
                ),
                size=fm.Vector3(x=length, y=0.8, z=height),
                color=fm.Color(r=0.55, g=0.6, b=0.7, a=1.0),
            )
        ],
    )


def _signals(responses: Responses | HalfCarResponses, index: int) -> dict[str, np.ndarray]:
    """A design's logged signals, (nstep,) each, by their names in the log."""
    r = responses
    if isinstance(r, HalfCarResponses):
        pairs = {
            "heave": r.heave_m, "pitch": r.pitch_rad, "heave_acc": r.heave_accel_mps2,
            "pitch_acc": r.pitch_accel_radps2, "seat_acc": r.seat_accel_mps2,
            "front_travel": r.front_travel_m, "rear_travel": r.rear_travel_m,
            "front_tire_force": r.front_tire_force_n, "rear_tire_force": r.rear_tire_force_n,
        }  # fmt: skip
    else:
        pairs = {
            "z1": r.body_disp_m, "z2": r.wheel_disp_m, "z1_acc": r.body_accel_mps2,
            "travel": r.susp_travel_m, "tire_force": r.tire_force_n,
        }  # fmt: skip
    return {name: values[index] for name, values in pairs.items()}


def _coil(x: float, z_low: float, z_high: float, turns: int = 6) -> list[fm.Point3]:
    """A zig-zag spring between two heights at distance x (world frame)."""
    z = np.linspace(z_low, z_high, 2 * turns + 1)
    offset = (
        0.12
        * np.where(np.arange(z.size) % 2 == 0, 0.0, 1.0)
        * np.where(np.arange(z.size) % 4 == 1, 1.0, -1.0)
    )
    return [fm.Point3(x=x + float(o), y=0.0, z=float(h)) for o, h in zip(offset, z, strict=True)]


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
