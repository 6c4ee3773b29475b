"""Two-track roads: the isotropic coherence model against its defining integral,
synthesised pairs against their PSD and coherence, two-path files, the scenario keys
and ``suspga road`` on both paths."""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy import integrate, special

from suspga import config
from suspga.errors import InputError
from suspga.roads import iso8608
from suspga.roads.two_track import TwoTrackRoad, coherence
from tests.conftest import ROOT, run_cli, sine_mapping, write_scenario

WIDTH = 1.5  # m


@pytest.mark.parametrize("waviness", [2.0, 2.5, 3.0])
@pytest.mark.parametrize("n", [0.02, 0.1, 0.3])
def test_isotropic_coherence_is_the_cross_spectrum_of_an_isotropic_surface(waviness, n):
    # an isotropic surface's 2D spectrum ~ |k|^-(w+1); two tracks B apart see the
    # integral over the lateral wavenumber m of it times cos(2 pi m B), over its
    # integral without the cosine (the track's own PSD)
    def spectrum(m: float) -> float:
        return (n * n + m * m) ** (-(waviness + 1) / 2)

    cross, _ = integrate.quad(spectrum, 0, np.inf, weight="cos", wvar=2 * np.pi * WIDTH)
    auto, _ = integrate.quad(spectrum, 0, np.inf)
    rho = iso8608.isotropic_coherence(np.array([n]), WIDTH, waviness)[0]
    assert rho == pytest.approx(cross / auto, rel=1e-6)


def test_isotropic_coherence_for_w2_is_x_k1():
    n = np.array([0.0, 0.01, 0.1, 1.0])
    x = 2 * np.pi * n[1:] * WIDTH
    rho = iso8608.isotropic_coherence(n, WIDTH)
    assert rho[0] == 1.0
    np.testing.assert_allclose(rho[1:], x * special.k1(x), rtol=1e-12)


def pair(coherence: str = "isotropic", seed: int = 11, length: float = 4000.0):
    return iso8608.synthesize_pair(
        gd_n0=64e-6, length_m=length, spacing_m=0.1, rng=np.random.default_rng(seed),
        track_width_m=WIDTH, coherence=coherence,
    )  # fmt: skip


def test_the_left_path_is_the_one_track_road_of_the_same_seed():
    left, _ = pair(length=500.0)
    alone = iso8608.synthesize(
        gd_n0=64e-6, length_m=500.0, spacing_m=0.1, rng=np.random.default_rng(11)
    )
    np.testing.assert_array_equal(left.elevation_m, alone.elevation_m)


def test_both_paths_have_the_class_psd_and_the_model_coherence():
    left, right = pair()
    for path in (left, right):
        n, gd = iso8608.estimate_psd(path, segment_m=100.0)
        band = (n > 0.05) & (n < 1.0)
        ratio = gd[band] / iso8608.psd(n[band], 64e-6)
        assert np.median(ratio) == pytest.approx(1.0, abs=0.15)
    road = TwoTrackRoad(None, None, WIDTH, "isotropic")
    coh = coherence(road, left, right)
    informative = coh.band_model > 0.05  # below, the estimate's bias (~1/segments) dominates
    assert informative.sum() >= 3
    np.testing.assert_allclose(
        coh.band_estimate[informative], coh.band_model[informative], atol=0.06
    )
    # and not the other models: identical paths (1) nor independent ones (0)
    assert np.all(coh.band_estimate[informative] < 0.95)
    assert coh.band_estimate[0] > 0.5


def test_identical_and_independent_pairs():
    left, right = pair("identical", length=500.0)
    np.testing.assert_allclose(right.elevation_m, left.elevation_m, atol=1e-15)
    left, right = pair("independent")
    road = TwoTrackRoad(None, None, WIDTH, "independent")
    assert np.max(coherence(road, left, right).band_estimate) < 0.06


ERD2 = """ERDFILEV2.00
      2,      6,     -1,      1,      6,       0.25,     -1,
TITLE   two wheel paths
UNITSNAMm       m
END
 0.000 0.000
 0.010 -0.010
 0.020 0.005
 0.010 0.000
 0.000 0.010
 0.000 0.020
"""


@pytest.mark.parametrize(
    ("name", "text"),
    [
        ("paths.erd", ERD2),
        ("paths.csv", "distance,left,right\n" + "\n".join(
            f"{0.25 * i},{row.split()[0]},{row.split()[1]}"
            for i, row in enumerate(ERD2.split("END\n")[1].strip().splitlines())
        )),
    ],
)  # fmt: skip
def test_a_profiler_file_gives_both_paths(tmp_path, name, text):
    (tmp_path / name).write_text(text)
    road = {"kind": "file", "path": name, "channel": 1, "right_channel": 2}
    scen = config.from_mapping(sine_mapping(road=road), base_dir=tmp_path)
    assert isinstance(scen.road, TwoTrackRoad)
    left, right = scen.road.left.profile, scen.road.right.profile
    np.testing.assert_allclose(left.elevation_m, [0, 0.01, 0.02, 0.01, 0, 0])
    np.testing.assert_allclose(right.elevation_m, [0, -0.01, 0.005, 0, 0.01, 0.02])
    np.testing.assert_allclose(left.distance_m, np.arange(6) * 0.25)
    # a one-track vehicle drives the centreline
    np.testing.assert_allclose(
        scen.road.elevation(np.array([0.25, 1.0]))[0], [0.0, 0.005], atol=1e-15
    )


def test_a_missing_right_column_names_the_line(tmp_path):
    (tmp_path / "two.csv").write_text("0,0\n1,0.01\n")
    road = {"kind": "file", "path": "two.csv", "right_channel": 2}
    with pytest.raises(InputError) as info:
        config.from_mapping(sine_mapping(road=road), base_dir=tmp_path)
    assert "3 columns" in str(info.value) and "line 1" in str(info.value)


def test_two_track_envelope_is_given_once(tmp_path):
    road = {
        "kind": "two_track",
        "left": {"kind": "sine", "wavelength": 5.0, "amplitude": 0.01, "length": 20.0,
                 "envelope": 0.2},
        "right": "flat",
    }  # fmt: skip
    with pytest.raises(InputError) as info:
        config.from_mapping(sine_mapping(road=road))
    assert info.value.key == "road.left.envelope"


def test_road_command_shows_both_paths_and_their_coherence(tmp_path):
    data = {
        **sine_mapping(),
        "road": {"kind": "iso8608", "class": "C", "length": 400.0, "spacing": 0.1, "seed": 4,
                 "tracks": {"width": WIDTH}},
    }  # fmt: skip
    path = write_scenario(tmp_path, data)
    status, out, err = run_cli(["road", str(path), "--json", "--plot", str(tmp_path / "r.png")])
    assert status == 0, err
    info = json.loads(out)
    assert set(info["tracks"]) == {"left", "right"}
    assert info["tracks"]["left"]["iri_m_per_km"] != info["tracks"]["right"]["iri_m_per_km"]
    c = info["coherence"]
    assert c["model"] == "isotropic" and c["track_width_m"] == WIDTH
    assert len(c["estimated"]) == len(c["modelled"]) == len(c["bands_cycle_per_m"])
    assert c["modelled"][0] > 0.7 > c["modelled"][-1]
    assert (tmp_path / "r.png").stat().st_size > 10_000
    status, out, _ = run_cli(["road", str(path)])
    assert "coherence" in out and "left" in out and "right" in out


def test_shipped_full_car_road_is_a_two_track_pair():
    scen = config.load(ROOT / "scenarios" / "full_car_iso.yaml")
    assert isinstance(scen.road, TwoTrackRoad) and scen.road.track_width_m == 1.56
    assert not np.allclose(scen.road.left.profile.elevation_m, scen.road.right.profile.elevation_m)
