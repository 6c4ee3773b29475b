"""The MJCF double wishbone against the geometric reference: the HMMWV front corner and
five perturbed hardpoint sets, the lower arm held at angles across about +-80 mm of
wheel travel, the loops closed below 1e-6 m, camber and toe within 0.01 deg and the
spring's length within 0.05 mm of the loop-closure solution at the travel MuJoCo
reached."""

from __future__ import annotations

import pytest

from suspga.linkage import mjcf
from suspga.linkage.hardpoints import load
from suspga.reference import linkage
from tests.linkage.test_geometry import FILES, perturbed

ANGLES = (-0.15, -0.05, 0.0, 0.05, 0.15)  # rad of the lower arm: about -75 .. +78 mm


@pytest.mark.parametrize("seed", [None, 1, 2, 3, 4, 5])
def test_the_mujoco_corner_settles_on_the_geometric_solution(seed):
    h = load(FILES["double_wishbone"])
    if seed is not None:
        h = perturbed(h, seed)
    model = mjcf.double_wishbone(h)
    travels = []
    for angle in ANGLES:
        got = mjcf.settle(model, h, angle)
        assert got.closure_m < 1e-6 and got.speed < 1e-9, got
        pose, _ = linkage.solve(h, got.travel_m)
        camber, toe, _, _ = linkage.angles(h, pose)
        assert got.camber_deg == pytest.approx(camber, abs=0.01)
        assert got.toe_deg == pytest.approx(toe, abs=0.01)
        assert got.spring_length_m == pytest.approx(linkage.spring_length(h, pose), abs=5e-5)
        travels.append(got.travel_m)
    assert min(travels) < -0.07 and max(travels) > 0.07  # the sweep's range


def test_only_a_double_wishbone_builds():
    with pytest.raises(ValueError, match="macpherson"):
        mjcf.double_wishbone(load(FILES["macpherson"]))
