"""IRI against its definition: REFERENCE check values, Sayers' loop, analytic sine IRI."""

from __future__ import annotations

import io
import json

import numpy as np
import pytest
from scipy import linalg

from suspga.cli import main
from suspga.roads import files as road_files
from suspga.roads import iri
from suspga.roads import profile as roads
from tests.conftest import SOREL


def test_transition_matrices_match_reference_check_values():
    s, p = iri.transition(0.25)
    expected_s0 = [0.9966071, 0.01091514, -0.002083275, 0.0003190145]
    expected_p = [0.005476206, 1.388777, 0.2275969, 35.79262]
    np.testing.assert_allclose(s[0], expected_s0, rtol=5e-7)
    np.testing.assert_allclose(p, expected_p, rtol=5e-7)


def sayers_loop(elevation: np.ndarray, dx: float) -> float:
    """Sayers' recursion written out sample by sample (the published algorithm)."""
    k1, k2, c, mu, v = 653.0, 63.3, 6.0, 0.15, 80 / 3.6
    a = np.array(
        [[0, 1, 0, 0], [-k2, -c, k2, c], [0, 0, 0, 1], [k2 / mu, c / mu, -(k1 + k2) / mu, -c / mu]],
        dtype=float,
    )
    b = np.array([0, 0, 0, k1 / mu])
    s = linalg.expm(a * dx / v)
    p = np.linalg.solve(a, (s - np.eye(4)) @ b)
    k = max(1, round(0.25 / dx))
    i11 = round(11 / dx)
    y0 = (elevation[i11] - elevation[0]) / (i11 * dx)
    z = np.array([y0, 0.0, y0, 0.0])
    total, count = 0.0, 0
    for i in range(k, len(elevation)):
        slope = (elevation[i] - elevation[i - k]) / (k * dx)
        z = s @ z + p * slope
        total += abs(z[0] - z[2])
        count += 1
    return 1000.0 * total / count


def test_vectorised_iri_equals_sayers_loop_on_the_measured_profile():
    profile = road_files.read_profile(SOREL)
    result = iri.iri(profile)
    assert result.iri_m_per_km == pytest.approx(sayers_loop(profile.elevation_m, 0.25), rel=1e-10)
    assert result.iri_in_per_mi == pytest.approx(result.iri_m_per_km * 63.36)


def golden_car_gain(wavelength_m: float) -> float:
    """|relative slope / slope| of the Golden Car at 80 km/h, from its equations of motion."""
    k1, k2, c, mu = 653.0, 63.3, 6.0, 0.15
    w = 2 * np.pi * (80 / 3.6) / wavelength_m
    jw = 1j * w
    dyn = np.array(
        [[jw**2 + c * jw + k2, -(c * jw + k2)], [-(c * jw + k2), mu * jw**2 + c * jw + k2 + k1]]
    )
    zs, zu = np.linalg.solve(dyn, np.array([0.0, k1]))
    return abs(zs - zu)


def test_golden_car_gains_match_reference():
    assert golden_car_gain(24.4) == pytest.approx(0.775, abs=0.005)
    assert golden_car_gain(5.0) == pytest.approx(1.17, abs=0.01)


@pytest.mark.parametrize("wavelength", [2.0, 3.0, 5.0, 10.0, 24.4, 30.0])
def test_sine_iri_matches_the_analytic_value(wavelength):
    dx, amplitude = 0.05, 0.002
    n_periods = max(40, round(1500 / wavelength))
    x = np.arange(round(n_periods * wavelength / dx) + 1) * dx
    profile = roads.Profile(x, amplitude * np.sin(2 * np.pi * x / wavelength))
    expected = (
        1000 * 4 * amplitude * golden_car_gain(wavelength) * np.sinc(0.25 / wavelength) / wavelength
    )
    assert iri.iri(profile).iri_m_per_km == pytest.approx(expected, rel=0.01)


def test_segments_are_stationed_in_the_files_chainage_and_cover_the_profile():
    profile = road_files.read_profile(SOREL)  # distances 478 ... 1022 m
    assert profile.distance_m[0] == 478.0
    result = iri.iri(profile, segment_m=100.0)
    starts = [s.start_m for s in result.segments]
    assert starts == [478.0, 578.0, 678.0, 778.0, 878.0, 978.0]
    assert result.segments[-1].end_m == pytest.approx(1022.0)
    # the same profile shifted to start at 0 has the same segment IRIs, stationed from 0
    shifted = iri.iri(
        roads.Profile(profile.distance_m - 478.0, profile.elevation_m), segment_m=100.0
    )
    assert [s.start_m for s in shifted.segments] == [0.0, 100.0, 200.0, 300.0, 400.0, 500.0]
    assert [s.iri_m_per_km for s in shifted.segments] == pytest.approx(
        [s.iri_m_per_km for s in result.segments], rel=1e-12
    )
    # the segments' sample-weighted mean is the whole IRI
    rs = np.abs(iri.relative_slope(profile.elevation_m, 0.25))
    assert 1000 * rs.mean() == pytest.approx(result.iri_m_per_km, rel=1e-12)


def test_iri_cli_json(capsys):
    out, err = io.StringIO(), io.StringIO()
    assert main(["iri", str(SOREL), "--segment", "250", "--json"], out=out, err=err) == 0
    payload = json.loads(out.getvalue())
    assert set(payload) == {"iri_m_per_km", "iri_in_per_mi", "segments"}
    assert [s["start"] for s in payload["segments"]] == [478.0, 728.0, 978.0]  # its chainage
    profile = road_files.read_profile(SOREL)
    assert payload["iri_m_per_km"] == pytest.approx(sayers_loop(profile.elevation_m, 0.25))


def test_irregular_spacing_is_resampled_before_iri(tmp_path):
    profile = road_files.read_profile(SOREL)
    keep = np.ones(len(profile.distance_m), bool)
    keep[1::7] = False  # drop every 7th sample: gaps of 0.5 m
    path = tmp_path / "gappy.txt"
    np.savetxt(path, np.column_stack([profile.distance_m[keep], profile.elevation_m[keep]]))
    out = io.StringIO()
    assert main(["iri", str(path), "--json"], out=out, err=io.StringIO()) == 0
    gappy = json.loads(out.getvalue())["iri_m_per_km"]
    assert gappy == pytest.approx(iri.iri(profile).iri_m_per_km, rel=0.1)
