"""Road replay on the time grid and profile files."""

from __future__ import annotations

import numpy as np
import pytest

from suspga.roads import files as road_files
from suspga.roads import profile as roads
from tests.conftest import SOREL


def test_sine_road_replay_is_analytic():
    road = roads.SineRoad(wavelength_m=24.4, amplitude_m=0.051, length_m=244.0)
    ri = roads.road_input(road, speed_mps=24.4, timestep_s=0.001, nstep=2001)
    t = ri.time_s
    np.testing.assert_allclose(ri.elevation_m, 0.051 * np.sin(2 * np.pi * t), atol=1e-15)
    np.testing.assert_allclose(
        ri.velocity_mps, 0.051 * 2 * np.pi * np.cos(2 * np.pi * t), atol=1e-12
    )
    cos_start = roads.SineRoad(24.4, 0.051, 244.0, start="one_minus_cos")
    ri = roads.road_input(cos_start, speed_mps=24.4, timestep_s=0.001, nstep=3)
    assert ri.elevation_m[0] == 0.0 and ri.velocity_mps[0] == 0.0


def test_profile_replay_interpolates_and_differentiates_consistently():
    profile = roads.Profile(
        distance_m=np.array([10.0, 10.5, 11.5, 13.0]),  # irregular spacing
        elevation_m=np.array([1.0, 1.01, 0.99, 1.02]),
    )
    road = roads.ProfileRoad(profile)
    ri = roads.road_input(road, speed_mps=2.0, timestep_s=0.05, nstep=31)
    # relative to the first sample, piecewise linear in distance
    expected = np.interp(ri.distance_m, [0, 0.5, 1.5, 3.0], [0, 0.01, -0.01, 0.02])
    np.testing.assert_allclose(ri.elevation_m, expected, atol=1e-15)
    # d(zg)/dt is speed times the slope of the segment the wheel is on
    slopes = np.array([0.02, -0.02, 0.02])
    segment = np.searchsorted([0.5, 1.5], ri.distance_m, side="right")
    np.testing.assert_allclose(ri.velocity_mps, 2.0 * slopes[segment], atol=1e-12)


def _triangle_average_by_quadrature(profile, base_m, x):
    """The definition, integrated numerically: int w(s) z(x+s) ds, w = (h-|s|)/h^2,
    with the profile flat at its end elevations beyond either end."""
    h = base_m / 2
    s = np.linspace(-h, h, 20001)
    w = (h - np.abs(s)) / h**2
    d = profile.distance_m - profile.distance_m[0]
    z = np.interp(x[:, None] + s[None, :], d, profile.elevation_m)
    return np.trapezoid(w * z, s, axis=1)


def test_envelope_is_the_triangle_weighted_average_of_the_profile():
    rng = np.random.default_rng(3)
    d = np.cumsum(rng.uniform(0.05, 0.4, 400))  # irregular spacing, ~90 m
    profile = roads.Profile(distance_m=d, elevation_m=200.0 + rng.normal(0, 0.01, d.size))
    x = np.sort(rng.uniform(-1.0, d[-1] - d[0] + 1.0, 300))
    for base in (0.1, 0.25, 0.6):
        zbar, slope = roads.envelope(profile, base, x)
        np.testing.assert_allclose(
            zbar, _triangle_average_by_quadrature(profile, base, x), rtol=0, atol=2e-9
        )
        step = 1e-5
        numeric = (
            roads.envelope(profile, base, x + step)[0] - roads.envelope(profile, base, x - step)[0]
        ) / (2 * step)
        np.testing.assert_allclose(slope, numeric, rtol=0, atol=1e-5)
    # a straight grade is its own average; beyond the ends the road is flat
    line = roads.Profile(distance_m=d, elevation_m=0.03 * d)
    inside = x[(x > 0.5) & (x < d[-1] - d[0] - 0.5)]
    zbar, slope = roads.envelope(line, 0.25, inside)
    np.testing.assert_allclose(zbar, 0.03 * (inside + d[0]), atol=1e-10)
    np.testing.assert_allclose(slope, 0.03, atol=1e-10)
    far = np.array([-5.0, d[-1] - d[0] + 5.0])
    np.testing.assert_allclose(roads.envelope(line, 0.25, far)[0], line.elevation_m[[0, -1]])


def test_enveloped_input_starts_at_rest_and_has_continuous_velocity():
    road = roads.ProfileRoad(road_files.read_road_file(SOREL))
    point = roads.road_input(road, speed_mps=24.4, timestep_s=1e-4, nstep=50001)
    tyre = roads.road_input(road, speed_mps=24.4, timestep_s=1e-4, nstep=50001, envelope_m=0.25)
    assert tyre.elevation_m[0] == pytest.approx(0.0, abs=1e-15)
    assert tyre.velocity_mps[0] == pytest.approx(0.0, abs=1e-15)
    # the point follower's road velocity jumps at samples; the tyre's changes by O(dt)
    jump_point = np.max(np.abs(np.diff(point.velocity_mps)))
    jump_tyre = np.max(np.abs(np.diff(tyre.velocity_mps)))
    assert jump_point > 0.1  # m/s in one 0.1 ms step
    assert jump_tyre < jump_point / 20
    # halving the step halves the largest velocity change: no steps remain
    fine = roads.road_input(road, speed_mps=24.4, timestep_s=5e-5, nstep=100001, envelope_m=0.25)
    assert np.max(np.abs(np.diff(fine.velocity_mps))) == pytest.approx(jump_tyre / 2, rel=0.05)
    # the same road, smoothed: the r.m.s. elevation is within a few percent
    assert np.std(tyre.elevation_m) == pytest.approx(np.std(point.elevation_m), rel=0.05)


def test_steps_for_a_road_length():
    assert roads.steps_for(244.0, speed_mps=24.4, timestep_s=0.001) == 10001


def test_measured_profile_loads(tmp_path):
    profile = road_files.read_profile(SOREL)
    assert len(profile.distance_m) == 2177
    assert profile.spacing_m == pytest.approx(0.25)
    assert profile.length_m == pytest.approx(1022.0 - 478.0)


@pytest.mark.parametrize(
    ("text", "units", "scale"),
    [
        ("distance,elevation\n0,1\n1,2\n2,4\n", "m", 1.0),
        ("# comment\n0;1\n1;2\n2;4\n", "mm", 1e-3),
        ("x\tz\n0\t1\n1\t2\n2\t4\n", "ft", 0.3048),
        ("0 1\n1   2\n2 4\n", "in", 0.0254),
    ],
)
def test_profile_file_formats_and_units(tmp_path, text, units, scale):
    path = tmp_path / "p.csv"
    path.write_text(text)
    profile = road_files.read_profile(path, distance_units=units, elevation_units=units)
    np.testing.assert_allclose(profile.distance_m, np.array([0, 1, 2]) * scale)
    np.testing.assert_allclose(profile.elevation_m, np.array([1, 2, 4]) * scale)
