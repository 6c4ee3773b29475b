"""Shared fixtures: small scenarios built in the test's own folder."""

from __future__ import annotations

import copy
import io
import os
import signal
import subprocess
import tempfile
import time
from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pytest
import yaml
from threadpoolctl import threadpool_limits

from suspga import config
from suspga.config.scenario import Scenario
from suspga.ride.objectives import objective

# one BLAS thread per test process (and the processes tests start): the references'
# many small matrix products slow down a hundredfold when two workers' BLAS thread
# pools contend for two cores
threadpool_limits(1)
for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")

# Hypothesis keeps its caches outside the checkout (the suite writes nothing there)
os.environ.setdefault(
    "HYPOTHESIS_STORAGE_DIRECTORY", str(Path(tempfile.gettempdir()) / "suspga-hypothesis")
)

ROOT = Path(__file__).resolve().parent.parent
DATA = Path(__file__).resolve().parent / "data"
SOREL = DATA / "sorel_profile_1.txt"

SINE = {
    "name": "test-sine",
    "vehicle": {
        "model": "quarter_car",
        "sprung_mass": 1500.0,
        "unsprung_mass": 50.0,
        "tire_stiffness": 200000.0,
        "tire_damping": 850.0,
    },
    "road": {
        "kind": "sine",
        "wavelength": 24.4,
        "amplitude": 0.051,
        "length": 244.0,
        "start": "sin",
    },
    "speed": 24.4,
    "simulation": {"timestep": 0.001},
    "design": {"ks": [40000, 170000], "cs": [10000, 140000]},
}

# five designs spread over the report's bounds, plus its GA optimum
SPREAD = [
    {"ks": 40000.0, "cs": 10000.0},
    {"ks": 40000.0, "cs": 140000.0},
    {"ks": 170000.0, "cs": 10000.0},
    {"ks": 170000.0, "cs": 140000.0},
    {"ks": 105000.0, "cs": 75000.0},
    {"ks": 71744.0, "cs": 48774.0},
]


def sine_mapping(**overrides: object) -> dict:
    """A deep copy of the sine scenario with top-level or dotted overrides."""
    data = copy.deepcopy(SINE)
    for key, value in overrides.items():
        *parents, last = key.split("__")
        node = data
        for p in parents:
            node = node.setdefault(p, {})
        node[last] = value
    return data


def write_scenario(folder: Path, data: dict, name: str = "scenario.yaml") -> Path:
    path = folder / name
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


HALF = {
    "name": "test-half",
    "vehicle": {"model": "half_car", "seat_position": 0.4},
    "road": {
        "kind": "sine",
        "wavelength": 20.0,
        "amplitude": 0.01,  # m; at 0.02 m the rigid-body pitch geometry is 0.46 % off the
        # small-angle reference in peak pitch acceleration at any dt (0.16 % at 0.002 m)
        "length": 160.0,
        "start": "one_minus_cos",
    },
    "speed": 20.0,
    "simulation": {"timestep": 0.0005},
    "design": {
        "ks_f": [15000, 80000],
        "cs_f": [1000, 8000],
        "ks_r": [15000, 80000],
        "cs_r": [1000, 8000],
    },
}


# corners of the 4-D box (soft/hard, under/over-damped, front/rear unlike) and a middle
HALF_SPREAD = [
    {"ks_f": 15000.0, "cs_f": 1000.0, "ks_r": 15000.0, "cs_r": 1000.0},
    {"ks_f": 80000.0, "cs_f": 8000.0, "ks_r": 80000.0, "cs_r": 8000.0},
    {"ks_f": 15000.0, "cs_f": 8000.0, "ks_r": 80000.0, "cs_r": 1000.0},
    {"ks_f": 80000.0, "cs_f": 1000.0, "ks_r": 15000.0, "cs_r": 8000.0},
    {"ks_f": 40000.0, "cs_f": 3000.0, "ks_r": 35000.0, "cs_r": 2500.0},
]


def half_mapping(**sections: object) -> dict:
    """A deep copy of the half-car sine scenario with whole sections replaced."""
    data = copy.deepcopy(HALF)
    data.update(sections)
    return data


# a light quarter car with every nonlinear component, over a dip and a bump on a flat
# road (short: the nonlinear reference integrates in Python)
POTHOLE = {
    "name": "test-pothole",
    "vehicle": {
        "model": "quarter_car",
        "sprung_mass": 400.0,
        "unsprung_mass": 40.0,
        "tire_stiffness": 200000.0,
        "tire_damping": 200.0,
        "damper": {
            "kind": "bilinear",
            "bump_low": 2500.0,
            "bump_high": 900.0,
            "rebound_low": 6000.0,
            "rebound_high": 2000.0,
            "knee": 0.1,
        },
        "bump_stop": {"clearance": 0.04, "stiffness": 300000.0},
        "rebound_stop": {"clearance": 0.06, "stiffness": 300000.0},
        "tire": {"lift_off": True},
    },
    "road": {
        "kind": "event",
        "length": 18.0,
        "events": [
            {"shape": "cosine_dip", "start": 4.0, "length": 0.8, "depth": 0.06},
            {"shape": "half_sine", "start": 12.0, "length": 0.5, "height": 0.08},
        ],
    },
    "speed": 15.0,
    "simulation": {"timestep": 0.0005, "integrator": "rk4"},
    "design": {"ks": [15000, 60000]},
    "objective": {"kind": "metric", "metric": "wk_rms_body_accel"},
}


# a half car with components on both axles over a dip and a bump (small: the reference
# is small-angle, as the exact linear one)
HALF_POTHOLE = {
    "name": "test-half-pothole",
    "vehicle": {
        "model": "half_car",
        "seat_position": 0.4,
        "front_damper": {
            "kind": "bilinear",
            "bump_low": 2500.0,
            "bump_high": 900.0,
            "rebound_low": 5000.0,
            "rebound_high": 1500.0,
            "knee": 0.1,
        },
        "rear_damper": {"kind": "table", "path": str(DATA / "damper_dyno.csv"),
                        "motion_ratio": 0.8},
        "front_bump_stop": {"clearance": 0.02, "stiffness": 400000.0},
        "rear_rebound_stop": {"clearance": 0.02, "stiffness": 400000.0},
        "rear_spring": {"kind": "progressive", "k2": 3.0e5, "k3": 0.0},
        "front_tire": {"lift_off": True},
        "rear_tire": {"lift_off": True},
    },
    "road": {
        "kind": "event",
        "length": 30.0,
        "events": [
            {"shape": "cosine_dip", "start": 6.0, "length": 0.6, "depth": 0.04},
            {"shape": "half_sine", "start": 16.0, "length": 0.4, "height": 0.04},
        ],
    },
    "speed": 12.0,
    "simulation": {"timestep": 0.00025, "integrator": "rk4"},
    "design": {"ks_f": [15000, 80000], "ks_r": [15000, 80000], "cs_f": 0, "cs_r": 0},
    "objective": {"kind": "metric", "metric": "wk_rms_seat_accel"},
}  # fmt: skip


def pothole_mapping(**vehicle: object) -> dict:
    """A deep copy of the pothole scenario, with ``vehicle`` sections replaced (None
    removes one)."""
    data = copy.deepcopy(POTHOLE)
    for key, value in vehicle.items():
        if value is None:
            data["vehicle"].pop(key, None)
        else:
            data["vehicle"][key] = value
    return data


@pytest.fixture
def sine_scenario() -> Scenario:
    return config.from_mapping(sine_mapping())


@pytest.fixture
def rough_scenario(tmp_path: Path) -> Scenario:
    """The measured Sorel profile (0.25 m spacing, 544 m) at 24.4 m/s."""
    data = sine_mapping(road={"kind": "file", "path": str(SOREL)})
    return config.load(write_scenario(tmp_path, data))


def exact_metrics(scen: Scenario, designs: list[dict]) -> dict[str, np.ndarray]:
    """The kind's metrics and the objective of designs from its exact linear reference."""
    params = [scen.parameters(d) for d in designs]
    kind = scen.kind
    metrics = kind.ride_metrics(
        kind.exact(params, scen.road_input), params, body_freq=scen.body_freq
    )
    metrics["objective"] = objective(metrics, scen.objective)
    return metrics


def worst_against_reference(scen: Scenario, designs: list[dict]) -> dict[str, float]:
    """For a scenario with nonlinear components: per metric, the largest disagreement
    of MuJoCo with the scipy reference over ``designs`` and every speed, as a relative
    error (``reference.nonlinear.agreement``'s score times its 0.5 % tolerance)."""
    from suspga.reference import nonlinear as nr
    from suspga.sim.evaluation import Evaluator

    worst: dict[str, float] = {}
    for speed in scen.speeds:
        one = scen.at_speed(speed)
        with Evaluator(one) as ev:
            sim = ev.evaluate(designs)
        assert sim.failure == (None,) * len(designs)
        for i, design in enumerate(designs):
            scores = nr.agreement(
                sim.row(i),
                nr.scenario_metrics(one, design),
                dt=one.simulation.timestep_s,
                weight_n=one.parameters(design)["ms"] * 9.81,
            )
            for name, score in scores.items():
                worst[name] = max(worst.get(name, 0.0), score * nr.TOLERANCE)
    return worst


def linearised_frequencies_hz(scen: Scenario, params: dict) -> np.ndarray:
    """MuJoCo's own linearisation of a design at rest: the undamped natural frequencies
    (Hz, ascending) of ``mjd_transitionFD`` at a 10 us step, through ``logm``. Give
    ``params`` with the damping zeroed."""
    import mujoco
    import scipy.linalg

    from suspga.sim.equilibrium import static_equilibrium
    from suspga.sim.model import build_model, write_parameters

    model = build_model(scen)
    write_parameters(model, scen.kind, params)
    model.opt.timestep = 1e-5
    data = mujoco.MjData(model)
    data.qpos[:] = static_equilibrium(model).qpos
    mujoco.mj_forward(model, data)
    a_d = np.zeros((2 * model.nv, 2 * model.nv))
    mujoco.mjd_transitionFD(model, data, 1e-8, 1, a_d, None, None, None)
    rates = np.linalg.eigvals(scipy.linalg.logm(a_d).real / model.opt.timestep)
    return np.sort(np.abs(rates.imag[rates.imag > 0])) / (2 * np.pi)


def worst_against_exact(scen: Scenario, designs: list[dict]) -> dict[str, float]:
    """Per metric (and the objective), the largest relative error of MuJoCo's value
    against the exact linear reference over ``designs`` (the scipy reference for a
    scenario with nonlinear components)."""
    from suspga.sim.evaluation import Evaluator

    if scen.kind.components:
        return worst_against_reference(scen, designs)
    with Evaluator(scen) as ev:
        sim = ev.evaluate(designs)
    assert sim.failure == (None,) * len(designs)
    exact = exact_metrics(scen, designs)
    return {k: float(np.max(np.abs(sim.metrics[k] / exact[k] - 1.0))) for k in exact}


def logged_generations(log: Path) -> int:
    """Completed generations in a run log that may still be written (0 until readable)."""
    from suspga.errors import InputError
    from suspga.log.reader import read_log

    if not log.exists():
        return 0
    try:
        return len(read_log(log).generations)
    except InputError:  # the header is not flushed yet
        return 0


def wait_for_generations(
    log: Path, proc: subprocess.Popen, n: int, *, timeout: float = 120.0, poll: float = 0.02
) -> int:
    """Waits until a running optimize has logged ``n`` generations; returns how many.

    Raises:
        AssertionError: the process ended first, or the timeout passed.
    """
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        assert proc.poll() is None, "the run ended before reaching the generations"
        done = logged_generations(log)
        if done >= n:
            return done
        time.sleep(poll)
    raise AssertionError(f"the run did not log {n} generations in {timeout:g} s")


def kill_when(proc: subprocess.Popen, ready, *, timeout: float = 120.0, poll: float = 0.01) -> None:
    """SIGKILLs a running command as soon as ``ready()`` holds (the kill tests).

    Raises:
        AssertionError: the process ended first, or the timeout passed.
    """
    deadline = time.monotonic() + timeout
    try:
        while not ready():
            assert proc.poll() is None, "the run ended before the kill"
            assert time.monotonic() < deadline, "the run did not reach the kill point"
            time.sleep(poll)
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=10)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == -signal.SIGKILL


def run_cli(argv: list[str]) -> tuple[int, str, str]:
    """Runs ``suspga`` in-process: (exit status, stdout, stderr)."""
    from suspga.cli import main

    out, err = io.StringIO(), io.StringIO()
    status = main(argv, out=out, err=err)
    return status, out.getvalue(), err.getvalue()


def assert_png(path: Path) -> None:
    """A real figure: a PNG of some size with more than a few colours in it."""
    image = mpimg.imread(path)
    assert image.shape[0] > 300 and image.shape[1] > 300
    assert np.unique(image.reshape(-1, image.shape[-1]), axis=0).shape[0] > 20


def optimize_and_report(folder: Path, data: dict) -> tuple[dict, Path, dict]:
    """Writes a scenario, runs ``suspga optimize --json`` with a log, then ``suspga report
    --json`` on that log: (optimize's JSON, the log, report's JSON). Asserts both succeed."""
    import json

    path = write_scenario(folder, data)
    log = folder / "run.mcap"
    status, out, err = run_cli(["optimize", str(path), "--json", "--log", str(log), "--quiet"])
    assert status == 0, err
    payload = json.loads(out)
    status, out, err = run_cli(["report", str(log), "--out", str(folder / "report"), "--json"])
    assert status == 0, err
    return payload, log, json.loads(out)


def assert_layout_fits(log: Path, layout_file: Path, extra: list[str] = ()) -> dict:
    """Every message path of a layout (``suspga layout [--for LOG]``) is in ``log``."""
    import json

    from suspga.log.reader import read_log

    assert run_cli(["layout", "--out", str(layout_file), *extra])[0] == 0
    layout = json.loads(layout_file.read_text())
    record = read_log(log)
    messages = {
        "/suspga/generation": record.generations[0],
        "/suspga/pareto/front": record.fronts[0] if record.fronts else {},
        **{f"/suspga/response/{k}": v for k, v in record.responses.items()},
    }

    def resolves(message: dict, field: str) -> bool:
        """A message path's field (``a.b``, ``points[:].objectives.x``) is in the
        message: a ``[:]`` slice looks in the array's first item."""
        value = message
        for part in field.split("."):
            name, sliced = part.removesuffix("[:]"), part.endswith("[:]")
            if not isinstance(value, dict) or name not in value:
                return False
            value = value[name]
            if sliced:
                if not value:
                    return False
                value = value[0]
        return True

    paths = []
    for panel_id, panel in layout["configById"].items():
        for item in panel.get("paths", []):
            paths.append(item["value"])
        if "xAxisPath" in panel:
            paths.append(panel["xAxisPath"]["value"])
        for topic in panel.get("topics", {}):
            assert topic in record.counts, (panel_id, topic)
    assert paths
    for p in paths:
        topic, _, field = p.partition(".")
        assert topic in record.counts, p
        assert resolves(messages[topic], field), p
    assert layout["configById"]["3D!replay"]["followTf"] == "body"
    return layout


def replay_factor(static) -> int:
    """The vertical exaggeration a replay is drawn with, as its ``/scene/static`` scene
    says it above the body (``vertical motion xN``; no label: 1)."""
    for entity in static.entities:
        for text in entity.texts:
            if text.text.startswith("vertical motion x"):
                return int(text.text.removeprefix("vertical motion x"))
    return 1


def worst_against_controlled(scen: Scenario, count: int = 5, seed: int = 8) -> dict[str, float]:
    """The worst error of each metric over ``count`` random designs of a controlled
    scenario (genes uniform in their bounds), MuJoCo against the exact controlled
    reference, as ``metric_errors`` measures them; every rollout must succeed."""
    import suspga
    from suspga.reference.controlled import metric_errors, scenario_metrics

    rng = np.random.default_rng(seed)
    designs = [
        {g.name: float(g.low + (g.high - g.low) * u) for g, u in zip(scen.genes, row, strict=True)}
        for row in rng.random((count, len(scen.genes)))
    ]
    worst: dict[str, float] = {}
    for design, sim in zip(designs, suspga.simulate(scen, designs), strict=True):
        assert sim.failure is None, sim.failure
        assert np.isfinite(sim.objective)
        for name, error in metric_errors(sim.metrics, scenario_metrics(scen, design)).items():
            worst[name] = max(worst.get(name, 0.0), error)
    return worst
