"""Logs written before the log recorded its kind and schema version (version 1) still
open: inspect, report and --resume. ``tests/data/legacy_v1.mcap`` was written by
suspga 0.1.0 at commit 0562387 (``suspga optimize tests/data/legacy_v1.yaml``)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from mcap.writer import Writer

from suspga.errors import InputError
from suspga.log.reader import RunRecord, read_log
from tests.conftest import DATA, assert_png, run_cli

LEGACY = DATA / "legacy_v1.mcap"


def test_a_version_1_log_reads_as_a_quarter_car():
    record = read_log(LEGACY)
    assert "schema_version" not in record.metadata and "kind" not in record.metadata
    assert record.schema_version == 1
    assert record.kind.name == "quarter_car"
    assert len(record.generations) == 4 and record.complete


def test_a_version_1_half_car_is_told_by_its_parameters():
    half = RunRecord(Path("x.mcap"), metadata={"parameters": json.dumps({"ms": 1.0, "iy": 2.0})})
    quarter = RunRecord(Path("x.mcap"), metadata={"parameters": json.dumps({"ms": 1.0})})
    assert half.kind.name == "half_car" and quarter.kind.name == "quarter_car"


def test_an_unknown_kind_is_one_clear_error(tmp_path):
    record = RunRecord(tmp_path / "x.mcap", metadata={"kind": "boat"})
    with pytest.raises(InputError, match="kind 'boat' is unknown here"):
        _ = record.kind


def test_a_newer_schema_version_is_one_clear_error_naming_it(tmp_path):
    path = tmp_path / "future.mcap"
    with path.open("wb") as handle:
        writer = Writer(handle)
        writer.start()
        writer.add_metadata("suspga", {"schema_version": "99", "scenario": "x"})
        writer.finish()
    with pytest.raises(InputError, match="schema version '99' is newer"):
        read_log(path)
    status, _, err = run_cli(["inspect", str(path)])
    assert status == 2 and err.count("\n") == 1 and "'99'" in err


def test_inspect_and_report_a_version_1_log(tmp_path):
    status, out, err = run_cli(["inspect", str(LEGACY), "--json"])
    assert status == 0, err
    info = json.loads(out)
    assert info["schema_version"] == 1 and info["kind"] == "quarter_car"
    status, out, err = run_cli(["report", str(LEGACY), "--out", str(tmp_path), "--json"])
    assert status == 0, err
    summary = json.loads(out)
    assert summary["best"] == read_log(LEGACY).best["genes"]
    assert len(summary["figures"]) == 6
    for figure in summary["figures"]:
        assert_png(Path(figure))


def test_resume_a_cut_short_version_1_log_gives_the_uncut_run(tmp_path):
    """The first tenth of the file holds one complete generation; resuming it with
    today's code reproduces the old run's trace and best design bit for bit."""
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(LEGACY.read_bytes()[: LEGACY.stat().st_size // 10])
    assert len(read_log(cut).generations) == 1
    # the log names its scenario as tests/data/legacy_v1.yaml, relative to the repo root
    resumed = tmp_path / "resumed.mcap"
    status, out, err = run_cli(
        ["optimize", "--resume", str(cut), "--log", str(resumed), "--json", "--quiet"]
    )
    assert status == 0, err
    payload = json.loads(out)
    old = read_log(LEGACY)
    assert payload["best"] == old.best["genes"]
    assert payload["objective"] == old.best["objective"]
    assert payload["metrics"] == old.best["metrics"]
    new = read_log(resumed)
    assert [g["best"] for g in new.generations] == [g["best"] for g in old.generations]
    assert new.schema_version == 3
