"""Road events against their definitions: shape, slope and where the slope jumps."""

from __future__ import annotations

import numpy as np
import pytest

from suspga import config
from suspga.roads.events import Event, EventRoad
from suspga.roads.profile import as_profile
from tests.conftest import pothole_mapping

EVENTS = [
    Event("cosine_dip", 2.0, 0.8, -0.06),
    Event("half_sine", 2.0, 0.5, 0.08),
    Event("hump", 2.0, 3.7, 0.075),
    Event("flat_top", 2.0, 6.0, 0.1, ramp_m=1.5),
    Event("pothole", 2.0, 1.2, -0.05, ramp_m=0.05),
]


@pytest.mark.parametrize("event", EVENTS, ids=lambda e: e.shape)
def test_slope_is_the_derivative_of_the_elevation(event):
    x = np.linspace(0.0, 10.0, 100_001)
    z, slope = event.elevation(x)
    # away from the slope's kinks and the edges (where the curvature jumps)
    kinks = np.array([*event.kinks_m(), event.start_m, event.end_m])
    away = np.all(np.abs(x[1:-1, None] - kinks[None, :]) > 1e-3, axis=1)
    numeric = (z[2:] - z[:-2]) / (x[2:] - x[:-2])
    np.testing.assert_allclose(numeric[away], slope[1:-1][away], atol=2e-5)
    assert z[0] == 0.0 and z[-1] == 0.0  # flat outside


def test_shapes_reach_their_heights():
    dip, bump, hump, table, hole = EVENTS
    assert dip.elevation(np.array(2.4))[0] == pytest.approx(-0.06)
    assert bump.elevation(np.array(2.25))[0] == pytest.approx(0.08)
    # a circular arc through both chord ends and the apex
    x = np.array([2.0, 3.85, 5.7])
    np.testing.assert_allclose(hump.elevation(x)[0], [0.0, 0.075, 0.0], atol=1e-12)
    radius = (3.7**2 / 4 + 0.075**2) / (2 * 0.075)
    s = np.linspace(2.0, 5.7, 50)
    z = hump.elevation(s)[0]
    np.testing.assert_allclose((s - 3.85) ** 2 + (z - 0.075 + radius) ** 2, radius**2)
    assert table.elevation(np.array(5.0))[0] == pytest.approx(0.1)
    assert hole.elevation(np.array(2.6))[0] == pytest.approx(-0.05)


def test_events_add_to_the_background():
    scen = config.from_mapping(pothole_mapping())
    base = config.from_mapping(
        {
            **pothole_mapping(),
            "road": {"kind": "iso8608", "class": "B", "length": 18.0, "spacing": 0.05, "seed": 3},
        }
    )
    road = EventRoad(18.0, scen.road.events, base.road)
    x = np.linspace(0.0, 18.0, 3601)
    z, slope = road.elevation(x)
    zb, sb = base.road.elevation(x)
    ze, se = EventRoad(18.0, scen.road.events).elevation(x)
    np.testing.assert_allclose(z, zb + ze, atol=1e-15)
    np.testing.assert_allclose(slope, sb + se, atol=1e-12)
    assert set(np.round(road.kinks_m(), 9)) >= {12.0, 12.5}  # the bump's edges
    assert len(road.kinks_m()) > 300  # and the background's samples


def test_loaded_events_and_sampling():
    scen = config.from_mapping(pothole_mapping())
    assert [e.shape for e in scen.road.events] == ["cosine_dip", "half_sine"]
    profile = as_profile(scen.road)
    assert profile.spacing_m <= 0.005 + 1e-12  # 1/100 of the shortest event
    assert np.min(profile.elevation_m) == pytest.approx(-0.06, abs=1e-5)


@pytest.mark.parametrize("event", [*EVENTS, Event("step", 3.0, 0.0, 0.1)], ids=lambda e: e.shape)
def test_scalar_path_is_the_vectorised_definition(event):
    x = np.linspace(0.0, 10.0, 2001)
    z, slope = event.elevation(x)
    at = np.array([event.at(float(v)) for v in x])
    np.testing.assert_allclose(at[:, 0], z, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(at[:, 1], slope, rtol=1e-12, atol=1e-12)


def test_road_scalar_path_with_a_background():
    base = config.from_mapping(
        {
            **pothole_mapping(),
            "road": {"kind": "iso8608", "class": "C", "length": 18.0, "spacing": 0.25, "seed": 5},
        }
    )
    road = EventRoad(18.0, config.from_mapping(pothole_mapping()).road.events, base.road)
    x = np.linspace(0.0, 18.0, 1801)
    z, slope = road.elevation(x)
    at = np.array([road.at(float(v)) for v in x])
    np.testing.assert_allclose(at[:, 0], z, rtol=1e-12, atol=1e-15)
    # at a sample the two may take either side's slope; away from them they agree
    away = np.abs((x / 0.25) - np.round(x / 0.25)) > 1e-6
    np.testing.assert_allclose(at[away, 1], slope[away], rtol=1e-12, atol=1e-12)
