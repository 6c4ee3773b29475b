"""Run logs: round trip with CRCs, a killed run, Ctrl-C, the layout, the report figures."""

from __future__ import annotations

import io
import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest
import yaml
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory

from suspga.log.reader import read_log
from suspga.optim.ga import params_for
from suspga.vehicles import KINDS
from tests.conftest import (
    DATA,
    ROOT,
    assert_layout_fits,
    assert_png,
    run_cli,
    wait_for_generations,
)

KNOWN = DATA / "known_optimum.yaml"


run = run_cli


@pytest.fixture(scope="module")
def logged(tmp_path_factory):
    path = tmp_path_factory.mktemp("log") / "run.mcap"
    status, out, _ = run(
        [
            "optimize",
            str(KNOWN),
            "--seed",
            "5",
            "--generations",
            "8",
            "--json",
            "--quiet",
            "--log",
            str(path),
        ]
    )
    assert status == 0
    return path, json.loads(out)


def test_log_reads_back_with_crc_validation_and_matches_the_run(logged):
    path, payload = logged
    # the mcap library's own reader, CRCs validated, every message decodable
    with path.open("rb") as handle:
        reader = make_reader(handle, validate_crcs=True, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        assert summary is not None and summary.statistics.message_count > 0
        decoded = {}
        for schema, channel, message in reader.iter_messages():
            if channel.message_encoding == "json":
                json.loads(message.data)
            decoded.setdefault(channel.topic, schema.name)
        handle.seek(0)
        tf = [
            m
            for _, _, _, m in make_reader(
                handle, decoder_factories=[DecoderFactory()]
            ).iter_decoded_messages(topics=["/tf"])
        ]
    assert decoded["/tf"] == "foxglove.FrameTransforms"
    assert decoded["/scene"] == decoded["/scene/static"] == "foxglove.SceneUpdate"
    assert {t.child_frame_id for t in tf[0].transforms} == {"wheel", "body", "ground"}

    record = read_log(path)
    assert record.complete
    gens = record.generations
    assert [g["generation"] for g in gens] == list(range(payload["generations"] + 1))
    assert gens[-1]["evaluations"] == payload["evaluations"]
    assert gens[-1]["simulations"] == payload["simulations"]
    assert len(record.individuals) == payload["evaluations"]
    assert sum(not i["cached"] for i in record.individuals) == payload["simulations"]
    best = record.best
    assert best["genes"] == payload["best"]
    assert best["objective"] == payload["objective"]
    assert best["metrics"] == payload["metrics"]
    assert gens[-1]["best"] == payload["objective"]


def test_log_metadata_and_attachments(logged):
    path, _ = logged
    record = read_log(path)
    meta = record.metadata
    assert meta["scenario"] == "known-optimum" and meta["seed"] == "5"
    assert meta["mujoco"] == mujoco.__version__ and meta["numpy"] == np.__version__
    assert int(meta["cpu_count"]) >= 1 and json.loads(meta["command"])[:2] == ["suspga", "optimize"]
    assert meta["kind"] == "quarter_car" and meta["schema_version"] == "3"
    assert record.kind.name == "quarter_car" and record.schema_version == 3
    assert set(record.attachments) == {"model.xml", "scenario.yaml", "road.csv", "best.xml"}
    model = mujoco.MjModel.from_xml_string(record.attachments["model.xml"].decode())
    # the compiled model carries the scenario's values (midpoint genes, tyre damping 850)
    assert model.joint("suspension").stiffness[0] == pytest.approx(95000.0)
    assert -model.actuator("tire").biasprm[2] == pytest.approx(850.0)
    assert yaml.safe_load(record.attachments["scenario.yaml"])["name"] == "known-optimum"
    road = np.loadtxt(io.BytesIO(record.attachments["road.csv"]), delimiter=",", skiprows=1)
    assert road.shape[1] == 2 and road[-1, 0] == pytest.approx(60.0, abs=0.2)


def test_responses_cover_the_run(logged):
    path, payload = logged
    record = read_log(path)
    best = record.responses["best"]
    assert best["t"][0] == 0.0 and best["t"][-1] == pytest.approx(3.0, abs=0.01)
    # logged at 200 Hz: the peak can only be under-read, and not by much
    peak = np.max(np.abs(best["z1_acc"]))
    assert 0.8 * payload["metrics"]["max_abs_body_accel"] <= peak
    assert peak <= payload["metrics"]["max_abs_body_accel"] + 1e-12
    assert record.response_genes["best"] == payload["best"]
    assert record.response_genes["harder"]["ks"] == 120000.0
    # the last improvement is the final best, logged at 20 Hz from the same simulation
    last = record.responses["improvement"]
    assert record.response_genes["improvement"] == payload["best"]
    np.testing.assert_allclose(np.diff(last["t"]), 0.05)
    np.testing.assert_array_equal(last["z1_acc"], best["z1_acc"][::10])


def test_layout_paths_exist_in_a_real_log(logged, tmp_path):
    path, _ = logged
    layout = assert_layout_fits(path, tmp_path / "layout.json")
    plots = {f"Plot!{p.key}" for p in KINDS["quarter_car"].plots}
    assert {"Plot!convergence", "Plot!spread", *plots} <= set(layout["configById"])
    # --for picks the same panels for a quarter-car GA log, naming the comparison designs
    again = assert_layout_fits(path, tmp_path / "again.json", ["--for", str(path)])
    assert again["layout"] == layout["layout"] and set(again["configById"]) == set(
        layout["configById"]
    )
    labels = [p["label"] for p in again["configById"]["Plot!fig8_10_displacement"]["paths"]]
    genes = read_log(path).response_genes
    assert labels[1] == "best design"  # the plot's title names the signal
    # each comparison design named by the genes it does not share with the best
    differ = {k: v for k, v in genes["softer"].items() if genes["best"][k] != v}
    assert (
        differ
        and "softer (" + ", ".join(f"{k} {v:,.0f}" for k, v in differ.items()) + ")" in labels
    )


def test_report_figures_and_summary_from_the_log_alone(logged, tmp_path):
    path, payload = logged
    status, out, _ = run(["report", str(path), "--out", str(tmp_path / "rep"), "--json"])
    assert status == 0
    summary = json.loads(out)
    # Figs. 5-7 from the optimisation, then one figure per entry of the kind's plot table
    names = {Path(f).name for f in summary["figures"]}
    plots = {f"{p.key}.png" for p in KINDS["quarter_car"].plots}
    assert names == {"fig5_population.png", "fig6_7_convergence.png", *plots}
    for figure in summary["figures"]:
        assert_png(Path(figure))
    record = read_log(path)
    assert summary["best"] == record.best["genes"] == payload["best"]
    assert summary["objective"] == record.best["objective"]
    assert summary["generations"] == record.generations[-1]["generation"]
    status, out, _ = run(["inspect", str(path), "--json"])
    info = json.loads(out)
    assert info["topics"]["/suspga/individual"]["messages"] == payload["evaluations"]
    assert info["best"] == payload["best"] and info["scenario"] == "known-optimum"


def _slow_scenario(tmp_path: Path) -> Path:
    data = yaml.safe_load(KNOWN.read_text())
    data["ga"] = {"generations": 400, "stall_generations": 0}
    path = tmp_path / "slow.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _start(tmp_path: Path, log: Path) -> subprocess.Popen:
    return subprocess.Popen(
        [
            sys.executable,
            "-m",
            "suspga",
            "optimize",
            str(_slow_scenario(tmp_path)),
            "--log",
            str(log),
            "--quiet",
            "--threads",
            "1",
        ],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def test_a_killed_run_leaves_a_log_readable_to_its_last_generation(tmp_path):
    log = tmp_path / "killed.mcap"
    proc = _start(tmp_path, log)
    try:
        wait_for_generations(log, proc, 3)
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=10)
    finally:
        if proc.poll() is None:
            proc.kill()
    record = read_log(log)
    assert not record.complete
    gens = [g["generation"] for g in record.generations]
    assert gens == list(range(len(gens))) and len(gens) >= 3
    # every logged generation is whole: its individuals were flushed with it
    per_generation = np.bincount([i["generation"] for i in record.individuals])
    params = params_for("suspga")
    initial = params.population + 4  # and the box's corners
    assert per_generation[0] == initial
    assert np.all(per_generation[1 : len(gens)] == params.offspring)
    assert record.generations[-1]["evaluations"] == (initial + params.offspring * (len(gens) - 1))
    status, out, _ = run(["report", str(log), "--out", str(tmp_path / "rep")])
    assert status == 0 and "cut short" in out
    for png in (tmp_path / "rep").glob("*.png"):
        assert_png(png)


@pytest.mark.parametrize(
    ("sig", "status", "reason"),
    [(signal.SIGINT, 130, "interrupted"), (signal.SIGTERM, 143, "terminated")],
)
def test_a_signal_stops_after_the_generation_and_finishes_the_log(tmp_path, sig, status, reason):
    log = tmp_path / "stopped.mcap"
    proc = _start(tmp_path, log)
    try:
        wait_for_generations(log, proc, 2)
        proc.send_signal(sig)
        out, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == status
    assert reason in err and str(log) in err and "Traceback" not in err
    assert "best design" in out  # the run ended normally with its result
    record = read_log(log)
    assert record.complete and len(record.generations) >= 2
    assert "best" in record.responses  # the final best was logged


def test_unwritable_log_folder_is_refused_before_any_simulation(tmp_path):
    status, out, err = run(["optimize", str(KNOWN), "--log", str(tmp_path / "nope" / "x.mcap")])
    assert status == 2 and out == "" and "does not exist" in err
    existing = tmp_path / "there.mcap"
    existing.write_bytes(b"keep me")
    status, _, err = run(["optimize", str(KNOWN), "--log", str(existing)])
    assert status == 2 and "exists" in err and existing.read_bytes() == b"keep me"
