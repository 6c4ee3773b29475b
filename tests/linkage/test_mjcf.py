"""The MJCF linkage corners against the geometric reference: the HMMWV front double
wishbone and Chrono's generic MacPherson strut, five perturbed hardpoint sets each, the
lower arm held at angles across +-70 mm of wheel travel or more, the loops closed below
1e-6 m, camber and toe within 0.01 deg and the spring's length within 0.05 mm of the
loop-closure solution at the travel MuJoCo reached."""

from __future__ import annotations

import pytest

from suspga.linkage import mjcf
from suspga.linkage.hardpoints import load
from suspga.reference import linkage
from tests.linkage.test_geometry import FILES, perturbed

# rad of the lower arm: about -73 .. +78 mm (double wishbone), -89 .. +86 mm (strut)
ANGLES = {
    "double_wishbone": (-0.15, -0.05, 0.0, 0.05, 0.15),
    "macpherson": (-0.2, -0.1, 0.0, 0.1, 0.2),
}


@pytest.mark.parametrize("template", sorted(FILES))
@pytest.mark.parametrize("seed", [None, 1, 2, 3, 4, 5])
def test_the_mujoco_corner_settles_on_the_geometric_solution(template, seed):
    h = load(FILES[template])
    if seed is not None:
        h = perturbed(h, seed)
    model = mjcf.build(h)
    travels = []
    for angle in ANGLES[template]:
        got = mjcf.settle(model, h, angle)
        assert got.closure_m < 1e-6, got
        pose, _ = linkage.solve(h, got.travel_m)
        camber, toe, _, _ = linkage.angles(h, pose)
        assert got.camber_deg == pytest.approx(camber, abs=0.01)
        assert got.toe_deg == pytest.approx(toe, abs=0.01)
        assert got.spring_length_m == pytest.approx(linkage.spring_length(h, pose), abs=5e-5)
        travels.append(got.travel_m)
    assert min(travels) < -0.07 and max(travels) > 0.07  # the sweep's range


def test_each_builder_takes_its_own_template():
    with pytest.raises(ValueError, match="macpherson"):
        mjcf.double_wishbone(load(FILES["macpherson"]))
    with pytest.raises(ValueError, match="double_wishbone"):
        mjcf.macpherson(load(FILES["double_wishbone"]))
