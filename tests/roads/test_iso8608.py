"""ISO 8608 synthesis against its definition: the sum of cosines, the class PSD, seeds."""

from __future__ import annotations

import io
import json

import matplotlib.image as mpimg
import numpy as np
import pytest

from suspga import config
from suspga.cli import main
from suspga.roads import iri, iso8608
from tests.conftest import ROOT


def test_synthesis_is_the_sum_of_cosines_it_claims():
    profile = iso8608.synthesize(
        gd_n0=256e-6, length_m=60.0, spacing_m=0.5, rng=np.random.default_rng(3), band=(0.05, 0.9)
    )
    n_samples = len(profile.distance_m)
    period = n_samples * 0.5
    freq = np.arange(n_samples // 2 + 1) / period
    phase = np.random.default_rng(3).uniform(0, 2 * np.pi, size=freq.size)
    keep = (freq >= 0.05) & (freq <= 0.9)
    amp = np.sqrt(2 * 256e-6 * (freq[keep] / 0.1) ** -2 / period)
    x = profile.distance_m[:, None]
    explicit = np.sum(amp * np.cos(2 * np.pi * freq[keep] * x + phase[keep]), axis=1)
    np.testing.assert_allclose(profile.elevation_m, explicit, atol=1e-12)


@pytest.mark.parametrize("grade", ["A", "C", "E"])
def test_synthesised_psd_lies_within_the_requested_class(grade):
    profile = iso8608.synthesize(
        gd_n0=iso8608.CLASS_CENTRES[grade],
        length_m=5000.0,
        spacing_m=0.1,
        rng=np.random.default_rng(11),
    )
    n, gd = iso8608.estimate_psd(profile, segment_m=200.0)
    band = (n >= 0.02) & (n <= 2.0)
    gd_n0_seen = gd[band] * (n[band] / iso8608.N0) ** 2
    low, high = iso8608.class_bounds(grade)
    assert np.all(gd_n0_seen > low) and np.all(gd_n0_seen < high)
    # and on average at the centre (Welch scatter is about +-30 % per bin)
    assert np.exp(np.mean(np.log(gd_n0_seen))) == pytest.approx(
        iso8608.CLASS_CENTRES[grade], rel=0.1
    )


def test_variance_equals_the_integral_of_the_psd():
    profile = iso8608.synthesize(
        gd_n0=64e-6, length_m=2000.0, spacing_m=0.1, rng=np.random.default_rng(5)
    )
    period = len(profile.distance_m) * 0.1
    freq = np.arange(1, len(profile.distance_m) // 2 + 1) / period
    keep = (freq >= iso8608.BAND[0]) & (freq <= iso8608.BAND[1])
    variance = np.sum(iso8608.psd(freq[keep], 64e-6) / period)
    assert np.var(profile.elevation_m) == pytest.approx(variance, rel=1e-9)


def test_same_seed_same_profile_other_seed_other_profile():
    kwargs = {"gd_n0": 256e-6, "length_m": 300.0, "spacing_m": 0.25}
    a = iso8608.synthesize(rng=np.random.default_rng(7), **kwargs)
    b = iso8608.synthesize(rng=np.random.default_rng(7), **kwargs)
    c = iso8608.synthesize(rng=np.random.default_rng(8), **kwargs)
    np.testing.assert_array_equal(a.elevation_m, b.elevation_m)
    assert not np.allclose(a.elevation_m, c.elevation_m)


def test_class_lookup():
    assert iso8608.class_of(25e-6) == "A"
    assert iso8608.class_of(256e-6) == "C"
    assert iso8608.class_bounds("C") == pytest.approx((128e-6, 512e-6))


def test_iri_follows_the_rough_guide():
    # REFERENCE section 3: IRI ~ 0.543 sqrt(Gd(n0) in 1e-6 m^3), a rough guide
    profile = iso8608.synthesize(
        gd_n0=256e-6, length_m=5000.0, spacing_m=0.152, rng=np.random.default_rng(2)
    )
    assert iri.iri(profile).iri_m_per_km == pytest.approx(0.543 * 16, rel=0.1)


def test_paper_pa42_stand_in_road_has_the_reports_iri():
    out = io.StringIO()
    path = ROOT / "scenarios" / "paper_pa42.yaml"
    assert main(["road", str(path), "--json"], out=out, err=io.StringIO()) == 0
    info = json.loads(out.getvalue())
    assert info["iri_m_per_km"] == pytest.approx(2.68, rel=0.02)
    assert info["iri_in_per_mi"] == pytest.approx(170, rel=0.02)
    assert info["spacing_m"] == pytest.approx(0.152)
    assert info["length_m"] == pytest.approx(500.0, abs=0.2)
    scen = config.load(path)
    assert scen.speed_mps == pytest.approx(80 / 3.6, rel=1e-5)
    assert scen.vehicle["ct"] == 876.0


def test_road_plot_is_a_real_png(tmp_path):
    png = tmp_path / "road.png"
    out = io.StringIO()
    status = main(
        ["road", str(ROOT / "scenarios" / "paper_pa42.yaml"), "--plot", str(png)],
        out=out,
        err=io.StringIO(),
    )
    assert status == 0
    image = mpimg.imread(png)
    assert image.shape[0] > 400 and image.shape[1] > 400
    # not blank: many distinct colours, dark ink present
    assert np.unique(image.reshape(-1, image.shape[-1]), axis=0).shape[0] > 20
    assert image[..., :3].min() < 0.2
    assert list(tmp_path.iterdir()) == [png]  # no temporary left behind
