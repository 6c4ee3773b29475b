"""Reading a run log back (the other edge of :mod:`suspga.log.writer`).

Records are streamed with ``mcap``'s reader and CRC validation on, so a corrupt
chunk is an error rather than silently missing messages. A log cut short by a
killed run (no summary, a partial last chunk) is read up to its last complete
chunk, which the writer finishes after every generation.
"""

from __future__ import annotations

import json
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from mcap.exceptions import EndOfFile, McapError
from mcap.records import Attachment, Channel, Footer, Message, Metadata
from mcap.stream_reader import StreamReader
from zstandard import ZstdError

from suspga.control import ControlSpec
from suspga.control import compose as control_compose
from suspga.errors import InputError
from suspga.log.schema import METADATA, RESPONSE_LABELS, SCHEMA_VERSION
from suspga.vehicles import KINDS, components
from suspga.vehicles.base import Kind


@dataclass
class RunRecord:
    """Everything a log holds, decoded.

    Attributes:
        path: the file.
        metadata: the ``suspga`` metadata record (strings).
        attachments: name -> bytes.
        generations: the ``/suspga/generation`` messages in order.
        individuals: the ``/suspga/individual`` messages in order.
        states: the ``/suspga/state`` messages (GA state per generation) in order.
        fronts: the ``/suspga/pareto/front`` messages (NSGA-II front per generation).
        final_front: the ``/suspga/pareto/final`` message, if the NSGA-II run finished.
        responses: label -> {field -> (n,) array}: ``best``, ``harder``, ``softer``, and
            ``improvement`` (the last improvement only).
        counts: topic -> number of messages.
        schemas: topic -> schema name.
        time_span_ns: (first, last) message log times.
        complete: True if the file ended with its footer (not cut short).
        kinematics: a kinematics log's ``/suspga/kinematics`` messages, per travel in
            order (:mod:`suspga.log.linkage`).
    """

    path: Path
    metadata: dict[str, str] = field(default_factory=dict)
    attachments: dict[str, bytes] = field(default_factory=dict)
    generations: list[dict] = field(default_factory=list)
    individuals: list[dict] = field(default_factory=list)
    states: list[dict] = field(default_factory=list)
    fronts: list[dict] = field(default_factory=list)
    final_front: dict | None = None
    responses: dict[str, dict[str, np.ndarray]] = field(default_factory=dict)
    counts: dict[str, int] = field(default_factory=dict)
    schemas: dict[str, str] = field(default_factory=dict)
    time_span_ns: tuple[int, int] = (0, 0)
    complete: bool = False
    kinematics: list[dict] = field(default_factory=list)
    response_genes: dict[str, dict[str, float]] = field(default_factory=dict)

    @property
    def scenario_name(self) -> str:
        return self.metadata.get("scenario", "?")

    @property
    def best(self) -> dict | None:
        """The run's best design as an individual (genes, objective, metrics), or None.

        A GA log: the lowest finite objective logged. An NSGA-II log: the weighted-sum
        optimum under the front's constraints when the run finished, else the front
        point (feasible) with the lowest single objective; an individual that breaks a
        constraint is never the best of a multi-objective run.
        """
        finite = [i for i in self.individuals if i["objective"] is not None]
        if not self.is_pareto:
            return min(finite, key=lambda i: i["objective"]) if finite else None
        weighted = (self.final_front or {}).get("weighted_optimum")
        if weighted:
            wanted = [weighted["design"]]
        elif self.fronts or self.final_front:
            wanted = [p["genes"] for p in (self.final_front or self.fronts[-1])["points"]]
        else:
            wanted = []
        on_front = [i for i in finite if i["genes"] in wanted]
        return min(on_front, key=lambda i: i["objective"]) if on_front else None

    @property
    def is_kinematics(self) -> bool:
        """A kinematics sweep's log (``suspga kinematics --log``), not a run's."""
        return self.metadata.get("log") == "kinematics"

    @property
    def is_pareto(self) -> bool:
        """An NSGA-II run's log."""
        return (
            bool(self.fronts)
            or self.final_front is not None
            or ('"nsga2"' in self.metadata.get("settings", ""))
        )

    @property
    def schema_version(self) -> int:
        """The log's schema version (1: written before versions were recorded)."""
        return int(self.metadata.get("schema_version", "1"))

    @property
    def kind(self) -> Kind:
        """The vehicle kind the run simulated, with its nonlinear components, as its
        metadata records them. A version-1 log recorded no kind: its parameter set tells
        (only the half car has ``iy``)."""
        name = self.metadata.get("kind")
        if name is None:
            name = (
                "half_car"
                if "iy" in json.loads(self.metadata.get("parameters", "{}"))
                else ("quarter_car")
            )
        if name not in KINDS:
            raise InputError(
                f"the log's vehicle kind {name!r} is unknown here (known: {', '.join(KINDS)})",
                file=str(self.path),
            )
        chosen = components.from_json(self.metadata.get("components", "[]"))
        controls = tuple(
            (prefix, ControlSpec(**spec))
            for prefix, spec in json.loads(self.metadata.get("controls", "[]"))
        )
        return control_compose.compose(components.compose(KINDS[name], chosen), controls)


def read_log(path: Path) -> RunRecord:
    """Reads a run log, tolerating a cut-short tail.

    Raises:
        InputError: not an MCAP file, or a CRC mismatch (corruption).
    """
    path = Path(path)
    record = RunRecord(path=path)
    channels: dict[int, Channel] = {}
    schema_names: dict[int, str] = {}
    samples: dict[str, dict[int, dict[str, list[float]]]] = defaultdict(dict)
    first, last = None, None
    try:
        handle = path.open("rb")
    except OSError as exc:
        raise InputError(f"cannot read log ({exc.strerror or exc})", file=str(path)) from None
    with handle:
        reader = StreamReader(handle, validate_crcs=True)
        try:
            for rec in reader.records:
                if isinstance(rec, Channel):
                    channels[rec.id] = rec
                elif type(rec).__name__ == "Schema":
                    schema_names[rec.id] = rec.name
                elif isinstance(rec, Metadata) and rec.name == METADATA:
                    record.metadata = dict(rec.metadata)
                elif isinstance(rec, Attachment):
                    record.attachments[rec.name] = rec.data
                elif isinstance(rec, Footer):
                    record.complete = True
                elif isinstance(rec, Message):
                    channel = channels[rec.channel_id]
                    topic = channel.topic
                    record.counts[topic] = record.counts.get(topic, 0) + 1
                    record.schemas[topic] = schema_names.get(channel.schema_id, "")
                    first = rec.log_time if first is None else min(first, rec.log_time)
                    last = rec.log_time if last is None else max(last, rec.log_time)
                    if channel.message_encoding == "json":
                        _take(record, samples, topic, json.loads(rec.data))
        except EndOfFile:
            pass  # cut short: everything up to the last complete chunk is in
        except McapError as exc:
            if "crc" in type(exc).__name__.lower() or "crc" in str(exc).lower():
                raise InputError(f"corrupt log: {exc}", file=str(path)) from None
            if not record.counts and not record.metadata:
                raise InputError(f"not a readable MCAP log: {exc}", file=str(path)) from None
        except (KeyError, ValueError, TypeError, AttributeError, RuntimeError, ZstdError) as exc:
            # a chunk that does not decompress, a record
            # naming a channel never written, a message that is not JSON: damage
            raise InputError(
                f"corrupt log ({type(exc).__name__}: {str(exc)[:120]})", file=str(path)
            ) from None
        except OSError as exc:
            raise InputError(f"cannot read log ({exc.strerror or exc})", file=str(path)) from None
    if not record.metadata:
        raise InputError("not a suspga log (no suspga metadata)", file=str(path))
    if not record.metadata.get("schema_version", "1").isdigit() or (
        record.schema_version > SCHEMA_VERSION
    ):
        raise InputError(
            f"log schema version {record.metadata['schema_version']!r} is newer than this "
            f"suspga reads (up to {SCHEMA_VERSION}): upgrade suspga",
            file=str(path),
        )
    for label, by_generation in samples.items():
        generation = max(by_generation)  # the improvement topic keeps the latest
        record.responses[label] = {
            k: np.asarray(v, dtype=float) for k, v in by_generation[generation].items()
        }
    record.time_span_ns = (first or 0, last or 0)
    return record


def _take(record: RunRecord, samples: dict, topic: str, payload: dict) -> None:
    if topic == "/suspga/kinematics":
        record.kinematics.append(payload)
    elif topic == "/suspga/generation":
        record.generations.append(payload)
    elif topic == "/suspga/individual":
        # version 3 leaves out a failed design's objective and a success's failure
        payload.setdefault("objective", None)
        payload.setdefault("failure", None)
        record.individuals.append(payload)
    elif topic == "/suspga/state":
        population = payload["population"]
        if population and isinstance(population[0], dict):  # version 3: objects
            payload["objective"] = [p.get("objective") for p in population]
            payload["population"] = [p["genes"] for p in population]
        record.states.append(payload)
    elif topic == "/suspga/pareto/front":
        record.fronts.append(payload)
    elif topic == "/suspga/pareto/final":
        payload.setdefault("weighted_optimum", None)
        for c in payload.get("constraints", []):
            c.setdefault("min", None)
            c.setdefault("max", None)
        record.final_front = payload
    elif topic.startswith("/suspga/response/"):
        label = topic.rsplit("/", 1)[-1]
        record.response_genes[label] = payload["genes"]
        fields = [k for k in payload if k not in RESPONSE_LABELS]
        series = samples[label].setdefault(payload["generation"], {k: [] for k in fields})
        for k in fields:
            series[k].append(payload[k])
