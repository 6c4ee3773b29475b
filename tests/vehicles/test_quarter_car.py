"""The quarter car: MuJoCo against its exact linear reference, and analytic checks.

The exact solution (``quarter_car.exact``, scipy.signal.lsim) shares no code with
the MuJoCo path but the road input and the metric definitions.
"""

from __future__ import annotations

import itertools

import mujoco
import numpy as np
import pytest

from suspga import config
from suspga.config.scenario import Scenario
from suspga.sim.equilibrium import static_equilibrium
from suspga.sim.evaluation import Evaluator
from suspga.sim.model import build_model, write_parameters
from suspga.vehicles.quarter_car import METRICS, body_frequencies_hz
from tests.conftest import SOREL, SPREAD, exact_metrics, sine_mapping, worst_against_exact

TOL = 0.005  # 0.5 %

# every metric but jerk; see test_jerk_agrees_on_a_smooth_start and docs/design.md
SMOOTH_METRICS = [m for m in METRICS if m != "max_abs_body_jerk"]


def _compare(scen: Scenario, names: list[str]) -> dict[str, float]:
    worst = worst_against_exact(scen, SPREAD)
    return {name: worst[name] for name in [*names, "objective"]}


def _frequency(p: dict, method: str) -> float:
    return float(
        body_frequencies_hz(*(np.array([p[k]]) for k in ("ks", "kt", "ms", "mus")), method)[0]
    )


def test_sine_road_metrics_match_exact_solution(sine_scenario):
    worst = _compare(sine_scenario, SMOOTH_METRICS)
    bad = {k: v for k, v in worst.items() if v > TOL}
    assert not bad, f"relative errors above 0.5 %: {bad}"


def test_rough_road_metrics_match_exact_solution(rough_scenario):
    # the measured profile has content up to 2 cycles/m (49 Hz at 24.4 m/s); at 1 ms the
    # worst metric is 0.27 % off, at 2 ms 0.58 % (benchmarks/bench_rollout.py)
    assert rough_scenario.simulation.timestep_s == 0.001
    worst = _compare(rough_scenario, SMOOTH_METRICS)
    bad = {k: v for k, v in worst.items() if v > TOL}
    assert not bad, f"relative errors above 0.5 %: {bad}"


def test_jerk_agrees_on_a_smooth_start():
    scen = config.from_mapping(sine_mapping(road__start="one_minus_cos"))
    worst = _compare(scen, list(METRICS))
    assert worst["max_abs_body_jerk"] < TOL
    assert max(worst.values()) < TOL


def _enveloped(road: dict, **simulation: object) -> Scenario:
    data = sine_mapping(simulation=simulation)
    data["road"] = {**road, "envelope": 0.25}
    return config.from_mapping(data)


@pytest.mark.parametrize(
    "road",
    [
        {"kind": "sine", "wavelength": 24.4, "amplitude": 0.051, "length": 244.0, "start": "sin"},
        {"kind": "file", "path": str(SOREL)},
    ],
    ids=["sine-sin-start", "sorel"],
)
def test_every_metric_with_jerk_matches_exact_on_an_enveloping_tyre(road):
    """With a 0.25 m contact length the input has continuous velocity and acceleration,
    so jerk has a converged peak; RK4 at 0.5 ms resolves the wheel's fast mode
    (implicitfast at 0.5 ms leaves jerk 2.8 % off: docs/design.md)."""
    scen = _enveloped(road, timestep=0.0005, integrator="rk4")
    worst = _compare(scen, list(METRICS))
    bad = {k: v for k, v in worst.items() if v > TOL}
    assert not bad, f"relative errors above 0.5 %: {bad}"


def _exact_jerk(scen: Scenario) -> np.ndarray:
    return exact_metrics(scen, SPREAD)["max_abs_body_jerk"]


def test_point_follower_jerk_has_no_converged_peak_and_the_envelope_gives_one():
    """On a piecewise-linear profile the exact solution's own peak jerk depends on the
    sampling step (the road velocity jumps at every profile sample); under an enveloping
    tyre it converges, the change halving with the step."""
    rough = {"kind": "file", "path": str(SOREL)}
    steps = (0.001, 0.0005, 0.00025)
    point = [
        _exact_jerk(
            config.from_mapping(
                sine_mapping(road=rough, simulation={"timestep": dt, "duration": 10.0})
            )
        )
        for dt in steps
    ]
    tyre = [_exact_jerk(_enveloped(rough, timestep=dt, duration=10.0)) for dt in steps]
    change = [np.max(np.abs(b / a - 1)) for a, b in itertools.pairwise(point)]
    assert min(change) > 0.10
    change = [np.max(np.abs(b / a - 1)) for a, b in itertools.pairwise(tyre)]
    assert change[0] < 0.015
    assert change[1] < 0.6 * change[0]


def test_body_natural_frequency_of_the_mujoco_model():
    """The lower eigenfrequency of the undamped MuJoCo model equals the 2-DOF modal value."""
    scen = config.from_mapping(sine_mapping(simulation={"timestep": 1e-4}))
    for design in SPREAD:
        p = scen.parameters({**design, "cs": 0.0, "ct": 0.0})
        model = build_model(scen)
        write_parameters(model, scen.kind, p)
        data = mujoco.MjData(model)
        data.qpos[:] = static_equilibrium(model).qpos
        a = np.zeros((2 * model.nv, 2 * model.nv))
        mujoco.mjd_transitionFD(model, data, 1e-7, True, a, None, None, None)
        s = np.log(np.linalg.eigvals(a).astype(complex)) / model.opt.timestep
        f_mujoco = np.sort(np.abs(s.imag))[0] / (2 * np.pi)
        f_modal = _frequency(p, "modal")
        assert f_mujoco == pytest.approx(f_modal, rel=TOL)


def test_body_frequency_formulas_match_the_report():
    p = {"ks": 71744.0, "kt": 200000.0, "ms": 1500.0, "mus": 50.0}
    # REFERENCE section 1: Ks = 71,744 gives 1.10 Hz; the series ride rate gives 0.94 Hz
    assert _frequency(p, "spring") == pytest.approx(1.10, abs=0.005)
    assert _frequency(p, "ride_rate") == pytest.approx(0.94, abs=0.005)
    modal = _frequency(p, "modal")
    ks, kt, ms, mus = 71744.0, 200000.0, 1500.0, 50.0
    mass = np.diag([ms, mus])
    stiff = np.array([[ks, -ks], [-ks, ks + kt]])
    omega2 = np.sort(np.linalg.eigvals(np.linalg.solve(mass, stiff)).real)[0]
    assert modal == pytest.approx(np.sqrt(omega2) / (2 * np.pi), rel=1e-12)


def _frequency_response(p: dict, omega: float) -> tuple[complex, complex]:
    """Complex amplitudes of z1 and z1'' per metre of road at omega (rad/s), from
    the equations of motion: (K - w^2 M + j w C) z = [0, kt + j w ct] zg."""
    ks, cs, kt, ct, ms, mus = (p[k] for k in ("ks", "cs", "kt", "ct", "ms", "mus"))
    jw = 1j * omega
    dyn = np.array(
        [
            [ms * jw**2 + cs * jw + ks, -(cs * jw + ks)],
            [-(cs * jw + ks), mus * jw**2 + (cs + ct) * jw + ks + kt],
        ]
    )
    z = np.linalg.solve(dyn, np.array([0.0, kt + ct * jw]))
    return z[0], z[0] * jw**2


@pytest.mark.parametrize("design", [*SPREAD[::2], SPREAD[-1]])
def test_steady_state_sine_amplitude_equals_frequency_response(design):
    scen = config.from_mapping(sine_mapping(road__length=24.4 * 30, road__start="one_minus_cos"))
    with Evaluator(scen) as ev:
        _, resp = next(ev.simulator.simulate([scen.parameters(design)]))
    amplitude = scen.road.amplitude_m
    omega = 2 * np.pi * scen.speed_mps / scen.road.wavelength_m
    h_disp, h_acc = _frequency_response(scen.parameters(design), omega)
    last = resp.time_s >= resp.time_s[-1] - 3.0  # three periods, after 27 s
    z1 = resp.body_disp_m[0, last]
    acc = resp.body_accel_mps2[0, last]
    assert (z1.max() - z1.min()) / 2 == pytest.approx(abs(h_disp) * amplitude, rel=TOL)
    assert (acc.max() - acc.min()) / 2 == pytest.approx(abs(h_acc) * amplitude, rel=TOL)
