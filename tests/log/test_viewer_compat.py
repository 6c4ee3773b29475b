"""What the Foxglove/Lichtblick viewer needs of a log, checked without a browser:

- every JSON schema passes the viewer's parser, ported rule by rule from
  ``packages/mcap-support/src/parseJsonSchema.ts`` (Lichtblick v1.10.8), so that no
  channel is listed as undecodable;
- after a seek the viewer replays only the latest message of each topic before the
  new time: that must still hold the whole car;
- every layout panel has a title the viewer shows (``foxglovePanelTitle``).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory

from tests.conftest import (
    DATA,
    ROOT,
    half_mapping,
    pothole_mapping,
    run_cli,
    sine_mapping,
    write_scenario,
)


def viewer_schema_problems(schema: dict, where: str = "") -> list[str]:
    """What the viewer's JSON-schema parser rejects in ``schema`` (empty: it parses)."""
    if schema.get("type") != "object":
        return [f"{where or 'root'}: expected type 'object', got {schema.get('type')!r}"]
    problems = []
    for name, field in (schema.get("properties") or {}).items():
        path = f"{where}.{name}" if where else name
        if isinstance(field.get("oneOf"), list):
            if not all(isinstance(a.get("const"), int | float) for a in field["oneOf"]):
                problems.append(f"{path}: oneOf alternatives must have number values")
            continue
        kind = field.get("type")
        if kind in ("boolean", "number", "integer"):
            continue
        if kind == "string":
            if field.get("contentEncoding") not in (None, "base64"):
                problems.append(f"{path}: unsupported contentEncoding")
            continue
        if kind == "object":
            problems += viewer_schema_problems(field, path)
            continue
        if kind == "array":
            items = field.get("items")
            if not isinstance(items, dict):
                problems.append(f"{path}: array without items")
                continue
            item = items.get("type")
            if item in ("boolean", "number", "integer"):
                continue
            if item == "string" and items.get("contentEncoding") is None:
                continue
            if item == "object":
                problems += viewer_schema_problems(items, path)
                continue
            problems.append(f"{path}: unsupported array item type {item!r}")
            continue
        problems.append(f"{path}: unsupported type {kind!r}")
    return problems


def test_the_ported_rules_reject_what_the_viewer_rejects():
    assert viewer_schema_problems({"type": "object", "properties": {"a": {"type": "number"}}}) == []
    bad = {
        "type": "object",
        "properties": {
            "nullable": {"type": ["number", "null"]},
            "nested": {"type": "array", "items": {"type": "array", "items": {"type": "number"}}},
            "bare": {"type": "array"},
            "inner": {"type": "object", "properties": {"x": {"type": "null"}}},
        },
    }
    assert len(viewer_schema_problems(bad)) == 4


def _json_schemas(log: Path) -> dict[str, dict]:
    """Topic -> its JSON schema, for every JSON-schema channel of a log."""
    with log.open("rb") as handle:
        summary = make_reader(handle, validate_crcs=True).get_summary()
    schemas = {}
    for channel in summary.channels.values():
        schema = summary.schemas[channel.schema_id]
        if schema.encoding == "jsonschema":
            schemas[channel.topic] = json.loads(schema.data)
    return schemas


@pytest.fixture(scope="module")
def logs(tmp_path_factory) -> dict[str, Path]:
    """A quarter-car GA log, a quarter-car NSGA-II log, a half-car GA log, a GA log
    of the nonlinear quarter car over a pothole and a full-car NSGA-II log."""
    folder = tmp_path_factory.mktemp("viewer")
    short = {"road__length": 48.8}
    cases = {
        "ga": sine_mapping(ga={"population": 6, "generations": 2, "seed": 1}, **short),
        "nsga2": sine_mapping(
            algorithm="nsga2",
            objectives=["max_abs_body_accel", "mean_abs_body_disp"],
            constraints={"max_abs_susp_travel": {"max": 0.13}, "body_freq_hz": {"min": 1.0}},
            nsga2={"population": 8, "generations": 2, "seed": 1},
            **short,
        ),
        "half_car": half_mapping(ga={"population": 6, "generations": 2, "seed": 1}),
    }
    cases["half_car"]["road"]["length"] = 40.0
    cases["pothole"] = pothole_mapping()
    cases["pothole"]["ga"] = {"population": 6, "generations": 2, "seed": 1}
    full = yaml.safe_load((ROOT / "scenarios" / "full_car_iso.yaml").read_text())
    full["road"]["length"] = 40.0
    full["nsga2"] = {"population": 8, "generations": 2, "seed": 1}
    cases["full_car"] = full
    logs = {}
    for name, data in cases.items():
        path = write_scenario(folder, data, f"{name}.yaml")
        logs[name] = folder / f"{name}.mcap"
        status, _, err = run_cli(["optimize", str(path), "--log", str(logs[name]), "--quiet"])
        assert status == 0, err
    return logs


@pytest.mark.parametrize("name", ["ga", "nsga2", "half_car", "pothole", "full_car"])
def test_every_channel_of_a_log_parses_in_the_viewer(logs, name):
    schemas = _json_schemas(logs[name])
    assert {"/suspga/individual", "/suspga/generation"} <= set(schemas)
    if name in ("nsga2", "full_car"):
        assert {"/suspga/pareto/front", "/suspga/pareto/final"} <= set(schemas)
    else:
        assert "/suspga/state" in schemas
    problems = {topic: viewer_schema_problems(s) for topic, s in schemas.items()}
    assert not {t: p for t, p in problems.items() if p}


def test_a_version_2_log_had_channels_the_viewer_could_not_parse():
    """The rules catch what the viewer's Problems tab listed for logs before version 3."""
    problems = {
        t: viewer_schema_problems(s) for t, s in _json_schemas(DATA / "legacy_v1.mcap").items()
    }
    assert problems["/suspga/individual"] and problems["/suspga/state"]


def _latest_before(log: Path, topics: list[str], time_ns: int) -> dict:
    """What the viewer replays after a seek to ``time_ns``: per topic, the last message."""
    latest = {}
    with log.open("rb") as handle:
        reader = make_reader(handle, validate_crcs=True, decoder_factories=[DecoderFactory()])
        for _, channel, message, decoded in reader.iter_decoded_messages(topics=topics):
            if message.log_time <= time_ns:
                latest[channel.topic] = decoded
    return latest


@pytest.mark.parametrize(
    ("name", "frames"),
    [
        ("ga", {"road", "body", "wheel"}),
        ("half_car", {"road", "body", "front_wheel", "rear_wheel"}),
        ("pothole", {"road", "body", "wheel", "contact_wheel"}),
        ("full_car", {"road_left", "road_right", "body", "front_left_wheel",
                      "front_right_wheel", "rear_left_wheel", "rear_right_wheel"}),
    ],
)  # fmt: skip
def test_the_car_survives_a_seek(logs, name, frames):
    log = logs[name]
    with log.open("rb") as handle:
        start = make_reader(handle).get_summary().statistics.message_start_time
    for seconds in (0.7, 1.5):
        latest = _latest_before(log, ["/scene/static", "/scene", "/tf"], start + int(seconds * 1e9))
        assert set(latest) == {"/scene/static", "/scene", "/tf"}, seconds
        entities = [e for topic in ("/scene/static", "/scene") for e in latest[topic].entities]
        ids = {e.id for e in entities}
        assert frames <= ids, (seconds, ids)
        assert any(i.startswith("spring_") for i in ids)
        transforms = {t.child_frame_id: t for t in latest["/tf"].transforms}
        # every entity's frame is in the latest transforms, all stamped at that instant
        assert {e.frame_id for e in entities} - {"world"} <= set(transforms)
        stamps = {t.timestamp.seconds * 10**9 + t.timestamp.nanos for t in transforms.values()}
        assert len(stamps) == 1 and 0 < stamps.pop() - start <= seconds * 1e9
        assert all(e.timestamp.seconds > 0 for e in entities)
        assert "ground" in transforms


@pytest.mark.parametrize("name", ["ga", "nsga2", "half_car", "pothole", "full_car"])
def test_every_layout_panel_has_a_title_the_viewer_shows(logs, name, tmp_path):
    out = tmp_path / "layout.json"
    status, _, err = run_cli(["layout", "--for", str(logs[name]), "--out", str(out)])
    assert status == 0, err
    layout = json.loads(out.read_text())
    for panel_id, config in layout["configById"].items():
        if panel_id.startswith("Tab!"):  # a tab strip, each tab titled
            assert all(tab["title"] for tab in config["tabs"]), panel_id
            continue
        assert config.get("foxglovePanelTitle"), panel_id
        assert "title" not in config, panel_id
