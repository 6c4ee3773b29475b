"""Dask evaluation on real clusters on 127.0.0.1: identical to local, robust to a killed
worker. Every process a test starts is stopped by the test."""

from __future__ import annotations

import io
import json
import os
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

distributed = pytest.importorskip("distributed")

from suspga import config  # noqa: E402
from suspga.cli import main  # noqa: E402
from suspga.sim.evaluation import Evaluator  # noqa: E402
from suspga.sim.executors import DaskExecutor  # noqa: E402
from tests.conftest import DATA  # noqa: E402

KNOWN = DATA / "known_optimum.yaml"


def designs(n: int, seed: int = 0) -> list[dict[str, float]]:
    rng = np.random.default_rng(seed)
    return [
        {"ks": float(k), "cs": float(c)}
        for k, c in zip(rng.uniform(20000, 170000, n), rng.uniform(1000, 20000, n), strict=True)
    ]


def assert_same(a, b) -> None:
    assert a.failure == b.failure
    assert set(a.metrics) == set(b.metrics)
    for name in a.metrics:
        np.testing.assert_array_equal(a.metrics[name], b.metrics[name])


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    """A scheduler and two worker processes started from the command line."""
    folder = tmp_path_factory.mktemp("dask")
    env = {**os.environ, "DASK_TEMPORARY_DIRECTORY": str(folder)}
    sched_file = folder / "scheduler.json"
    procs = [
        subprocess.Popen(
            [
                sys.executable,
                "-m",
                "distributed.cli.dask_scheduler",
                "--host",
                "127.0.0.1",
                "--port",
                "0",
                "--dashboard-address",
                "127.0.0.1:0",
                "--scheduler-file",
                str(sched_file),
            ],
            cwd=folder,
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
    ]
    try:
        deadline = time.monotonic() + 60
        while not sched_file.exists() and time.monotonic() < deadline:
            time.sleep(0.1)
        address = json.loads(sched_file.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        procs.append(
            subprocess.Popen(
                [
                    sys.executable,
                    "-m",
                    "distributed.cli.dask_worker",
                    address,
                    "--nworkers",
                    "2",
                    "--nthreads",
                    "1",
                    "--host",
                    "127.0.0.1",
                    "--no-dashboard",
                    "--local-directory",
                    str(folder),
                ],
                cwd=folder,
                env=env,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
            )
        )
        with distributed.Client(address, timeout=30) as client:
            client.wait_for_workers(2, timeout=60)
        yield address.removeprefix("tcp://")
    finally:
        for p in reversed(procs):
            p.send_signal(signal.SIGTERM)
        for p in reversed(procs):
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()


def test_dask_local_equals_local_evaluation():
    scen = config.load(KNOWN)
    batch = designs(37)
    with Evaluator(scen) as local:
        expected = local.evaluate(batch)
    executor = DaskExecutor(scen, "dask-local:2")
    try:
        assert executor.workers == 2
        assert executor.width == 2  # two single-threaded workers: the GA's batch
        assert_same(executor.evaluate(batch), expected)
        # the scheduler and workers listen on loopback only
        info = executor.client.scheduler_info()
        assert info["address"].startswith("tcp://127.0.0.1:")
        assert all(w.startswith("tcp://127.0.0.1:") for w in info["workers"])
    finally:
        executor.close()


@pytest.mark.parametrize("batch", [None, 8])
def test_external_cluster_run_equals_local_run(cluster, batch):
    """Same seed and same batch width: the same run on the cluster as on local threads
    (the cluster's width, two worker threads, and this machine's cores agree; a fixed
    ``--batch`` makes a wide run)."""
    args = [
        "optimize",
        str(KNOWN),
        "--seed",
        "4",
        "--generations",
        "6",
        "--json",
        "--quiet",
        "--no-log",
        *(["--batch", str(batch)] if batch else ["--threads", "2"]),
    ]
    outs = []
    for extra in ([], ["--executor", f"dask://{cluster}"]):
        out = io.StringIO()
        assert main([*args, *extra], out=out, err=io.StringIO()) == 0
        outs.append(json.loads(out.getvalue()))
    local, remote = outs
    assert local["batch"] == remote["batch"] == (batch or 2)
    for key in (
        "best",
        "objective",
        "metrics",
        "evaluations",
        "simulations",
        "generations",
        "rounds",
    ):
        assert local[key] == remote[key], key


def test_half_car_nsga2_on_the_cluster_equals_local(cluster, tmp_path):
    from tests.conftest import half_mapping, write_scenario

    data = half_mapping(
        algorithm="nsga2",
        objectives=["wk_rms_seat_accel", "rms_rear_dynamic_tire_load_ratio"],
        nsga2={"population": 8, "generations": 2, "seed": 5},
    )
    data["road"]["length"] = 40.0
    path = write_scenario(tmp_path, data)
    outs = []
    for extra in ([], ["--executor", f"dask://{cluster}"]):
        out = io.StringIO()
        args = ["optimize", str(path), "--json", "--quiet", "--no-log", *extra]
        err = io.StringIO()
        assert main(args, out=out, err=err) == 0, err.getvalue()
        outs.append(json.loads(out.getvalue()))
    local, remote = outs
    for key in ("front", "hypervolume", "evaluations", "simulations", "weighted_optimum"):
        assert local[key] == remote[key], key


@pytest.mark.parametrize("warm", [False, True])
def test_a_worker_killed_mid_generation_loses_no_individual(cluster, warm):
    """A fresh executor (the kill lands while the actors are being made, as when this
    test runs alone on a new cluster, or while they run their shares) or ``warm``, its
    actors made by an earlier generation (the kill lands while they run)."""
    scen = config.load(KNOWN)
    batch = designs(400, seed=1)
    with Evaluator(scen) as local:
        expected = local.evaluate(batch)
    executor = DaskExecutor(scen, f"dask://{cluster}", chunks_per_worker=8)
    try:
        if warm:
            assert_same(executor.evaluate(batch[:4]), local_head(expected, 4))
            assert len(executor._actors) == 2  # one actor per worker, kept
        pids = executor.client.run(os.getpid)  # worker address -> pid
        assert len(pids) == 2
        victim = next(iter(pids.values()))
        assert victim != os.getpid()
        timer = threading.Timer(0.5, os.kill, args=(victim, signal.SIGKILL))
        timer.start()
        started = time.monotonic()
        got = executor.evaluate(batch)
        timer.join()
        assert time.monotonic() - started > 0.5  # the kill landed while it ran
        assert_same(got, expected)
        executor.client.wait_for_workers(2, timeout=60)  # the nanny restarted it
    finally:
        executor.close()


def local_head(evaluation, n: int):
    """The first n designs of an evaluation."""
    return type(evaluation)(
        designs=evaluation.designs[:n],
        metrics={k: v[:n] for k, v in evaluation.metrics.items()},
        failure=evaluation.failure[:n],
    )


def test_unreachable_scheduler_is_a_clear_error():
    err = io.StringIO()
    status = main(
        ["optimize", str(KNOWN), "--no-log", "--executor", "dask://127.0.0.1:9"],
        out=io.StringIO(),
        err=err,
    )
    assert status == 2 and "cannot reach the Dask scheduler" in err.getvalue()


def test_bad_executor_value():
    err = io.StringIO()
    assert main(["optimize", str(KNOWN), "--executor", "ray"], out=io.StringIO(), err=err) == 2
    assert "unknown executor" in err.getvalue()
