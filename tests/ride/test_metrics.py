"""Metric definitions on signals with known answers, and the ISO 2631-1 Wk weighting."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import signal

from suspga.ride import comfort, objectives
from suspga.vehicles.quarter_car import QuarterCarResponses, ride_metrics

P = {"ks": 71744.0, "cs": 48774.0, "kt": 200000.0, "ct": 876.0, "ms": 1500.0, "mus": 50.0}


def _responses(t, accel, disp, travel, tire, static=14715.0):
    return QuarterCarResponses(
        time_s=t,
        timestep_s=float(t[1] - t[0]),
        body_disp_m=disp[None],
        wheel_disp_m=np.zeros_like(disp)[None],
        body_accel_mps2=accel[None],
        susp_travel_m=travel[None],
        tire_force_n=tire[None],
        static_tire_force_n=np.array([static]),
        failure=(None,),
    )


def test_time_domain_metrics_of_pure_sines():
    dt = 1e-3
    t = np.arange(200_000) * dt  # 200 s: 800 periods at 4 Hz
    f = 4.0
    # a 10 s ramp-in keeps the Wk filter's start-up transient out of the peak
    envelope = np.minimum(t / 10.0, 1.0)
    a = 2.0 * envelope * np.sin(2 * np.pi * f * t)
    disp = 0.05 * np.sin(2 * np.pi * 1.0 * t)
    travel = 0.02 * np.cos(2 * np.pi * 1.0 * t)
    tire = 0.3 * 14715.0 * np.sin(2 * np.pi * 2.0 * t)
    m = {k: v[0] for k, v in ride_metrics(_responses(t, a, disp, travel, tire), [P]).items()}
    rms_a = np.sqrt(np.mean(a**2))
    assert m["max_abs_body_accel"] == pytest.approx(2.0, rel=1e-4)
    assert m["rms_body_accel"] == pytest.approx(2.0 / np.sqrt(2), rel=2e-2)
    assert m["rms_body_accel"] == pytest.approx(rms_a, rel=1e-12)
    assert m["mean_abs_body_disp"] == pytest.approx(0.05 * 2 / np.pi, rel=1e-4)
    assert m["max_abs_susp_travel"] == pytest.approx(0.02, rel=1e-6)
    assert m["rms_susp_travel"] == pytest.approx(0.02 / np.sqrt(2), rel=1e-4)
    assert m["max_abs_body_jerk"] == pytest.approx(2.0 * 2 * np.pi * f, rel=1e-3)
    assert m["rms_dynamic_tire_load_ratio"] == pytest.approx(0.3 / np.sqrt(2), rel=1e-4)
    # at 4 Hz Wk scales a (slowly modulated) sine by |Wk(4 Hz)| = 0.9672 (REFERENCE section 4)
    wk = 0.9672
    assert m["wk_rms_body_accel"] == pytest.approx(wk * rms_a, rel=5e-3)
    # VDV = (int a_w^4 dt)^(1/4); crest factor = peak / r.m.s. of a_w
    vdv = wk * (np.sum(a**4) * dt) ** 0.25
    assert m["vdv_body"] == pytest.approx(vdv, rel=5e-3)
    assert m["crest_factor"] == pytest.approx(2.0 / rms_a, rel=5e-3)


@pytest.mark.parametrize(("freq", "gain"), [(1.0, 0.4825), (4.0, 0.9672), (8.0, 1.0364)])
def test_wk_analog_gains_match_iso_2631(freq, gain):
    assert comfort.wk_gain(np.array(freq)) == pytest.approx(gain, rel=5e-3)


def test_wk_digital_filter_follows_the_analog_weighting():
    freqs = np.array([0.5, 1.0, 2.0, 4.0, 8.0, 12.5, 20.0])
    _, h = signal.sosfreqz(comfort.wk_sos(1000.0), worN=freqs, fs=1000.0)
    np.testing.assert_allclose(np.abs(h), comfort.wk_gain(freqs), rtol=2e-3)


def test_paper_objective_terms_and_penalties():
    spec = objectives.ObjectiveSpec()
    base = {
        "mean_abs_body_disp": np.array([0.075]),
        "max_abs_body_accel": np.array([6.3]),
        "body_freq_hz": np.array([1.1]),
        "max_abs_susp_travel": np.array([0.05]),
    }
    # feasible: (0.075 + 3 * 6.3) * 100
    assert objectives.objective(base, spec)[0] == pytest.approx(1897.5)
    soft = {**base, "body_freq_hz": np.array([0.9])}  # 0.1 Hz below the limit
    assert objectives.objective(soft, spec)[0] == pytest.approx(1897.5 + 0.1 * 100)
    hard = {**base, "max_abs_body_accel": np.array([10.8])}  # 1 m/s^2 over
    assert objectives.objective(hard, spec)[0] == pytest.approx((0.075 + 32.4) * 100 + 1.0 * 1e4)
    travel = {**base, "max_abs_susp_travel": np.array([0.14])}  # 1 cm over
    assert objectives.objective(travel, spec)[0] == pytest.approx(1897.5 + 1000 * 0.01 * 1e4)
    failed = {**base, "max_abs_body_accel": np.array([np.nan])}
    assert objectives.objective(failed, spec)[0] == np.inf


@pytest.mark.parametrize("freq", [0.5, 1.0, 2.0, 8.0, 31.5])
def test_we_rotational_weighting_is_its_definition(freq):
    # ISO 2631-1 Table A.2, We: f1 0.4, f2 100 Hz Butterworth band limits, the
    # acceleration-velocity transition at f3 = f4 = 1 Hz with Q4 = 0.63, no upward step
    s = 2j * np.pi * freq
    w1, w2, w34 = 2 * np.pi * 0.4, 2 * np.pi * 100.0, 2 * np.pi * 1.0
    hh = s**2 / (s**2 + np.sqrt(2) * w1 * s + w1**2)
    hl = w2**2 / (s**2 + np.sqrt(2) * w2 * s + w2**2)
    ht = (1 + s / w34) / (1 + s / (0.63 * w34) + (s / w34) ** 2)
    assert comfort.gain(np.array(freq), comfort.WE) == pytest.approx(abs(hh * hl * ht), rel=1e-9)
