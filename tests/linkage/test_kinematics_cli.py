"""``suspga kinematics``: the MuJoCo sweep of both shipped corners against the geometric
reference, its JSON keys and figure, and bad input (one line, exit 2, nothing written)."""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml

from suspga.linkage.hardpoints import load
from suspga.reference import linkage
from tests.conftest import assert_png, run_cli
from tests.linkage.test_geometry import FILES, parallelogram

KEYS = {
    "travel_m", "camber_deg", "toe_deg", "caster_deg", "kingpin_deg", "spring_length_m",
    "motion_ratio", "closure_error_m", "camber_gain_deg_per_m", "bump_steer_deg_per_m",
    "motion_ratio_design",
}  # fmt: skip


@pytest.mark.parametrize("template", sorted(FILES))
def test_the_sweep_matches_the_geometric_reference(template, tmp_path):
    path = FILES[template]
    plot = tmp_path / "kc.png"
    status, out, err = run_cli(
        ["kinematics", str(path), "--travel", "-0.08", "0.08", "--steps", "5", "--json",
         "--plot", str(plot)]
    )  # fmt: skip
    assert status == 0, err
    got = json.loads(out)
    assert KEYS <= set(got) and got["template"] == template
    reference = linkage.sweep(load(path), -0.08, 0.08, 5)
    for name in ("camber_deg", "toe_deg", "caster_deg", "kingpin_deg"):
        np.testing.assert_allclose(got[name], getattr(reference, name), atol=0.01, err_msg=name)
    np.testing.assert_allclose(got["spring_length_m"], reference.spring_length_m, atol=5e-5)
    assert max(got["closure_error_m"]) < 1e-6
    for name in ("camber_gain_deg_per_m", "bump_steer_deg_per_m"):
        # a 10 mm central difference: 0.001 deg of pose error is 0.1 deg/m
        assert got[name] == pytest.approx(getattr(reference, name), abs=0.2), name
    assert got["motion_ratio_design"] == pytest.approx(reference.motion_ratio_design, abs=1e-4)
    assert_png(plot)


GROUND = ("roll_centre_height_m", "scrub_radius_m", "trail_m")


@pytest.mark.parametrize("template", sorted(FILES))
def test_the_ground_quantities_match_the_geometric_reference(template):
    status, out, err = run_cli(
        ["kinematics", str(FILES[template]), "--travel", "-0.08", "0.08", "--steps", "9",
         "--tyre-radius", "0.45", "--json"]
    )  # fmt: skip
    assert status == 0, err
    got = json.loads(out)
    assert set(GROUND) | {"tyre_radius_m", "roll_centre_height_design_m"} <= set(got)
    reference = linkage.sweep(load(FILES[template]), -0.08, 0.08, 9, tyre_radius_m=0.45)
    np.testing.assert_allclose(got["scrub_radius_m"], reference.scrub_radius_m, atol=5e-5)
    np.testing.assert_allclose(got["trail_m"], reference.trail_m, atol=5e-5)
    np.testing.assert_allclose(
        got["roll_centre_height_m"], reference.roll_centre_height_m, atol=5e-4
    )
    assert got["roll_centre_height_design_m"] == pytest.approx(
        reference.roll_centre_height_design_m, abs=5e-4
    )
    # the file's spring (HMMWV: its curve; the strut: its coefficient) through the ratio
    np.testing.assert_allclose(got["wheel_rate_n_per_m"], reference.wheel_rate_n_per_m, rtol=1e-3)
    assert got["wheel_rate_design_n_per_m"] == pytest.approx(
        reference.wheel_rate_design_n_per_m, rel=1e-3
    )


def test_without_a_tyre_radius_the_ground_quantities_are_left_out():
    status, out, err = run_cli(
        ["kinematics", str(FILES["macpherson"]), "--steps", "3", "--json"]
    )  # fmt: skip
    assert status == 0, err
    assert not set(GROUND) & set(json.loads(out))
    status, out, _ = run_cli(["kinematics", str(FILES["macpherson"]), "--steps", "3"])
    assert status == 0 and "--tyre-radius" in out


def write(tmp_path, points: dict, name: str = "corner.yaml") -> str:
    path = tmp_path / name
    data = {
        "template": "double_wishbone",
        "points": {k: list(map(float, v)) for k, v in points.items()},
    }
    path.write_text(yaml.safe_dump(data))
    return str(path)


def test_bad_input_is_one_line_and_exit_2(tmp_path):
    good = dict(parallelogram().points)
    short = dict(good)  # arms and tie rod 0.1 m long: 0.25 m of travel is out of reach
    for name in ("upper_arm_front", "upper_arm_back", "lower_arm_front", "lower_arm_back",
                 "tierod_chassis"):  # fmt: skip
        short[name] = good[name] + np.array([0.0, 0.3, 0.0])
    missing = {k: v for k, v in good.items() if k != "tierod_upright"}
    cases = [
        (["kinematics", write(tmp_path, missing, "missing.yaml")], "points.tierod_upright"),
        (["kinematics", write(tmp_path, good), "--travel", "0.05", "-0.05"], "--travel"),
        (["kinematics", write(tmp_path, good), "--steps", "1"], "--steps"),
        (["kinematics", write(tmp_path, good), "--tyre-radius", "-0.3"], "--tyre-radius"),
        (["kinematics", write(tmp_path, good), "--tyre-radius", "nan"], "--tyre-radius"),
        (["kinematics", write(tmp_path, short, "short.yaml"), "--travel", "0", "0.25",
          "--steps", "2", "--plot", str(tmp_path / "p.png")], "+250.0 mm"),
    ]  # fmt: skip
    for argv, key in cases:
        status, _, err = run_cli(argv)
        assert status == 2 and err.count("\n") == 1 and key in err, (argv, err)
        assert "Traceback" not in err
    written = sorted(p.name for p in tmp_path.iterdir())
    assert written == ["corner.yaml", "missing.yaml", "short.yaml"]  # nothing written
