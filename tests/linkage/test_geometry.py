"""The geometric reference for linkage corners: the Chrono::Vehicle files read, the loop
closed to 1e-12 m over +-80 mm of travel for both templates and five perturbed hardpoint
sets each, a parallelogram linkage's exact answer (no camber, no toe, the arc it swings
on), the mirror corner, and bad input."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yaml

from suspga.errors import InputError
from suspga.linkage.hardpoints import Hardpoints, load
from suspga.reference import linkage

DATA = Path(__file__).resolve().parent.parent / "data" / "suspensions"
FILES = {
    "double_wishbone": DATA / "HMMWV_DoubleWishboneFront.json",
    "macpherson": DATA / "Generic_MacPhersonStrut.json",
}


def perturbed(h: Hardpoints, seed: int) -> Hardpoints:
    """Every hardpoint moved by up to 5 mm in each coordinate (wheel centre included)."""
    rng = np.random.default_rng(seed)
    points = {k: v + rng.uniform(-0.005, 0.005, 3) for k, v in h.points.items()}
    return Hardpoints(h.template, points, h.source)


@pytest.mark.parametrize("template", sorted(FILES))
@pytest.mark.parametrize("seed", [None, 1, 2, 3, 4, 5])
def test_the_loop_closes_over_the_travel(template, seed):
    h = load(FILES[template])
    assert h.template == template
    if seed is not None:
        h = perturbed(h, seed)
    k = linkage.sweep(h, -0.08, 0.08, 17)
    assert k.closure_error_m.max() <= linkage.CLOSURE_TOLERANCE_M
    assert k.camber_deg[8] == pytest.approx(0.0, abs=1e-9)  # the design: spin axis +y
    assert k.toe_deg[8] == pytest.approx(0.0, abs=1e-9)
    assert np.all(np.isfinite(k.motion_ratio)) and np.all(k.motion_ratio > 0)


def parallelogram() -> Hardpoints:
    """Upper arm, lower arm and tie rod all 0.4 m long and parallel (pivots along x):
    the upright translates on an arc without turning."""
    p = {
        "upper_arm_front": [0.2, 0.3, 0.2], "upper_arm_back": [-0.2, 0.3, 0.2],
        "upper_arm_upright": [0.0, 0.7, 0.2],
        "lower_arm_front": [0.2, 0.3, -0.1], "lower_arm_back": [-0.2, 0.3, -0.1],
        "lower_arm_upright": [0.0, 0.7, -0.1],
        "tierod_chassis": [-0.15, 0.3, 0.05], "tierod_upright": [-0.15, 0.7, 0.05],
        "spring_chassis": [0.0, 0.45, 0.45], "spring_arm": [0.0, 0.5, -0.1],
        "wheel_centre": [0.0, 0.9, 0.05],
    }  # fmt: skip
    return Hardpoints("double_wishbone", {k: np.array(v) for k, v in p.items()})


def test_a_parallelogram_translates_on_its_arc():
    h = parallelogram()
    k = linkage.sweep(h, -0.08, 0.08, 9)
    np.testing.assert_allclose(k.camber_deg, 0.0, atol=1e-9)
    np.testing.assert_allclose(k.toe_deg, 0.0, atol=1e-9)
    assert k.camber_gain_deg_per_m == pytest.approx(0.0, abs=1e-6)
    for travel in k.travel_m:
        pose, _ = linkage.solve(h, float(travel))
        lateral = 0.4 * (np.cos(np.arcsin(travel / 0.4)) - 1.0)  # the arms' arc
        np.testing.assert_allclose(pose.translation, [0.0, lateral, travel], atol=1e-12)
        # the spring's lower end turns with the lower arm: a 0.2 m radius about its axis
        angle = np.arcsin(travel / 0.4)
        end = np.array([0.0, 0.3 + 0.2 * np.cos(angle), -0.1 + 0.2 * np.sin(angle)])
        assert linkage.spring_length(h, pose) == pytest.approx(
            np.linalg.norm(end - h.points["spring_chassis"]), abs=1e-12
        )


@pytest.mark.parametrize("template", sorted(FILES))
def test_the_right_corner_mirrors_the_left(template):
    left = load(FILES[template])
    a = linkage.sweep(left, -0.05, 0.05, 5, tyre_radius_m=0.4)
    b = linkage.sweep(left.mirrored(), -0.05, 0.05, 5, tyre_radius_m=0.4)
    for name in ("camber_deg", "toe_deg", "caster_deg", "kingpin_deg", "spring_length_m"):
        np.testing.assert_allclose(getattr(a, name), getattr(b, name), atol=1e-10)
    for name in ("roll_centre_height_m", "scrub_radius_m", "trail_m"):
        np.testing.assert_allclose(getattr(a, name), getattr(b, name), atol=1e-10, err_msg=name)
    np.testing.assert_allclose(a.wheel_rate_n_per_m, b.wheel_rate_n_per_m, rtol=1e-10)


def test_the_same_points_in_yaml_give_the_same_sweep(tmp_path):
    h = load(FILES["double_wishbone"])
    path = tmp_path / "hmmwv.yaml"
    points = {k: v.tolist() for k, v in h.points.items()}
    path.write_text(yaml.safe_dump({"template": "double_wishbone", "points": points}))
    a, b = linkage.sweep(h, -0.05, 0.05, 5), linkage.sweep(load(path), -0.05, 0.05, 5)
    np.testing.assert_array_equal(a.camber_deg, b.camber_deg)


def test_hardpoints_move_by_coordinate():
    h = load(FILES["double_wishbone"]).moved({"tierod_chassis.z": 0.07})
    assert h.points["tierod_chassis"][2] == 0.07
    with pytest.raises(InputError, match=r"tierod_chassis\.w"):
        h.moved({"tierod_chassis.w": 0.0})


def chrono(tmp_path: Path, change) -> Path:
    data = json.loads(FILES["double_wishbone"].read_text())
    change(data)
    path = tmp_path / "corner.json"
    path.write_text(json.dumps(data))
    return path


def _same_pivots(d: dict) -> None:
    arm = d["Upper Control Arm"]
    arm["Location Chassis Back"] = arm["Location Chassis Front"]


BAD = {
    "a missing hardpoint": (
        lambda d: d["Tierod"].pop("Location Chassis"),
        "Tierod.Location Chassis",
    ),
    "an arm of zero length": (_same_pivots, "Upper Control Arm.Location Chassis Back"),
    "another template": (lambda d: d.update(Template="SolidAxle"), "Template"),
    "a point that is not three numbers": (
        lambda d: d["Tierod"].update({"Location Upright": [0.1, 0.2]}),
        "Tierod.Location Upright",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_hardpoint_files_name_the_file_and_key(case, tmp_path):
    change, key = BAD[case]
    path = chrono(tmp_path, change)
    with pytest.raises(InputError) as caught:
        load(path)
    text = str(caught.value)
    assert str(path) in text and key in text, text


def test_a_travel_the_linkage_cannot_reach_is_named():
    with pytest.raises(linkage.Locked, match=r"\+600\.0 mm"):  # the first that locks
        linkage.sweep(parallelogram(), 0.0, 1.2, 3)


def converging() -> Hardpoints:
    """A double wishbone whose arms' pivot axes run along x, so that the upright moves in
    the front view about the arms' instant centre: the lower arm level, the upper one
    rising outward, meeting at y = -1.75 m, z = 0 (the tie rod on a line through it:
    no bump steer); the wheel centre 0.15 m above the lower arm, spin axis +y."""
    p = {
        "upper_arm_front": [0.2, 0.35, 0.30], "upper_arm_back": [-0.2, 0.35, 0.30],
        "upper_arm_upright": [0.0, 0.70, 0.35],
        "lower_arm_front": [0.2, 0.30, 0.0], "lower_arm_back": [-0.2, 0.30, 0.0],
        "lower_arm_upright": [0.0, 0.75, 0.0],
        "tierod_chassis": [-0.15, 0.33, 0.06052 * (0.33 + 1.75)],
        "tierod_upright": [-0.15, 0.75 - 0.05 * 0.15 / 0.35, 0.15],
        "spring_chassis": [0.0, 0.45, 0.45], "spring_arm": [0.0, 0.5, 0.0],
        "wheel_centre": [0.0, 0.85, 0.15],
    }  # fmt: skip
    return Hardpoints("double_wishbone", {k: np.array(v) for k, v in p.items()})


def front_view_roll_centre(h: Hardpoints, radius_m: float) -> float:
    """The classical construction at design: the arms' lines in the front view meet at
    the instant centre; the line from the contact point through it meets the centre
    plane (y = 0) at the roll centre. Its height above the contact point, m."""
    p = {k: v[1:] for k, v in h.points.items()}  # (y, z)

    def line(a: str, b: str) -> tuple[np.ndarray, np.ndarray]:
        return p[a], p[b] - p[a]

    (a, da), (b, db) = (
        line("upper_arm_front", "upper_arm_upright"),
        line("lower_arm_front", "lower_arm_upright"),
    )
    s, _ = np.linalg.solve(np.column_stack([da, -db]), b - a)
    centre = a + s * da
    contact = p["wheel_centre"] - np.array([0.0, radius_m])
    direction = centre - contact
    return float(contact[1] + (0.0 - contact[0]) / direction[0] * direction[1] - contact[1])


def test_the_roll_centre_is_the_front_view_construction():
    h = converging()
    k = linkage.sweep(h, -0.02, 0.02, 5, tyre_radius_m=0.4)
    expected = front_view_roll_centre(h, 0.4)
    assert expected == pytest.approx(0.0817, abs=1e-4)  # worked by hand: 0.85 * 0.25 / 2.6
    assert k.roll_centre_height_design_m == pytest.approx(expected, abs=2e-4)
    assert abs(k.bump_steer_deg_per_m) < 0.5  # the tie rod keeps the toe


def test_a_parallelogram_has_its_roll_centre_where_its_arc_says():
    # the upright translates on the arms' 0.4 m arc: the contact point's path is that arc,
    # dy/dz = -t / sqrt(0.4^2 - t^2), and the roll centre y dy/dz above the ground
    h = parallelogram()
    k = linkage.sweep(h, -0.06, 0.06, 121, tyre_radius_m=0.3)
    t = k.travel_m
    y = 0.9 + 0.4 * (np.sqrt(1 - (t / 0.4) ** 2) - 1)
    exact = y * -t / np.sqrt(0.16 - t**2)
    np.testing.assert_allclose(k.roll_centre_height_m[1:-1], exact[1:-1], atol=2e-4)
    assert k.roll_centre_height_design_m == pytest.approx(0.0, abs=1e-9)
    # the kingpin axis through both ball joints is vertical at y = 0.7, the wheel at 0.9
    np.testing.assert_allclose(k.scrub_radius_m, 0.2, atol=1e-9)
    np.testing.assert_allclose(k.trail_m, 0.0, atol=1e-9)


def test_a_tyre_radius_is_read_from_yaml_and_checked(tmp_path):
    points = {k: v.tolist() for k, v in parallelogram().points.items()}
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump({"template": "double_wishbone", "points": points,
                                    "tyre_radius": 0.31}))  # fmt: skip
    assert load(path).tyre_radius_m == 0.31
    for bad, key in ((-0.3, "tyre_radius"), ("big", "tyre_radius")):
        path.write_text(yaml.safe_dump({"template": "double_wishbone", "points": points,
                                        "tyre_radius": bad}))  # fmt: skip
        with pytest.raises(InputError, match=key):
            load(path)
    path.write_text(yaml.safe_dump({"template": "double_wishbone", "points": points,
                                    "tyre": 0.3}))  # fmt: skip
    with pytest.raises(InputError, match="tyre"):
        load(path)


def parallelogram_motion_ratio(travel_m: np.ndarray) -> np.ndarray:
    """The parallelogram's spring motion ratio in closed form: its lower end 0.2 m from
    the lower arm's pivot axis (x through y 0.3, z -0.1), the arm 0.4 m to the upright, so
    travel z = 0.4 sin(angle) and MR = -dL/dz = -(dL/d angle) / (0.4 cos(angle))."""
    angle = np.arcsin(travel_m / 0.4)
    end = np.stack([np.zeros_like(angle), 0.3 + 0.2 * np.cos(angle), -0.1 + 0.2 * np.sin(angle)])
    moving = np.stack([np.zeros_like(angle), -0.2 * np.sin(angle), 0.2 * np.cos(angle)])
    top = np.array([0.0, 0.45, 0.45])[:, None]
    length = np.linalg.norm(end - top, axis=0)
    return -((end - top) * moving).sum(axis=0) / length / (0.4 * np.cos(angle))


def test_the_wheel_rate_is_the_spring_rate_through_the_motion_ratio_squared():
    h = replace(parallelogram(), spring=(0.6, (0.0, 1.0), (0.0, 50_000.0)))  # 50 kN/m
    k = linkage.sweep(h, -0.06, 0.06, 121)
    exact = 50_000.0 * parallelogram_motion_ratio(k.travel_m) ** 2
    np.testing.assert_allclose(k.wheel_rate_n_per_m[1:-1], exact[1:-1], rtol=1e-4)
    design = 50_000.0 * parallelogram_motion_ratio(np.zeros(1))[0] ** 2
    assert k.wheel_rate_design_n_per_m == pytest.approx(design, rel=1e-4)


def test_a_spring_curve_gives_its_slope_at_the_compression(tmp_path):
    # force 40 kN/m d + 200 kN/m^2 d^2: the slope 40,000 + 400,000 d, d = free - length
    d = np.linspace(0.0, 0.2, 21)
    points = {k: v.tolist() for k, v in parallelogram().points.items()}
    path = tmp_path / "c.yaml"
    curve = np.column_stack([d, 4e4 * d + 2e5 * d**2]).tolist()
    path.write_text(yaml.safe_dump({
        "template": "double_wishbone", "points": points,
        "spring": {"free_length": 0.7, "curve": curve},
    }))  # fmt: skip
    h = load(path)
    k = linkage.sweep(h, -0.04, 0.04, 9)
    slope = 4e4 + 4e5 * (0.7 - k.spring_length_m)
    np.testing.assert_allclose(k.wheel_rate_n_per_m, slope * k.motion_ratio**2, rtol=1e-9)


@pytest.mark.parametrize(
    ("spring", "key"),
    [
        ({"rate": -5.0}, "spring.rate"),
        ({"rate": 5.0, "curve": [[0, 0], [1, 1]]}, "spring.rate"),
        ({"curve": [[0.0, 0.0], [0.1, 10.0]]}, "spring.free_length"),
        ({"free_length": 0.3, "curve": [[0.1, 0.0], [0.0, 10.0]]}, "spring.curve"),
        ({"free_length": 0.3, "curve": [[0.1, 0.0]]}, "spring.curve"),
        ({"stiffness": 5.0}, "spring"),
    ],
)
def test_a_bad_spring_names_its_key(spring, key, tmp_path):
    points = {k: v.tolist() for k, v in parallelogram().points.items()}
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump({"template": "double_wishbone", "points": points,
                                    "spring": spring}))  # fmt: skip
    with pytest.raises(InputError, match=key.replace(".", r"\.")):
        load(path)
