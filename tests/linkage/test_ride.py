"""Ride with a linkage corner (``linkage.ride``): the car rests at its design position,
and for small motions it is the linear quarter car of its geometry (the wheel rate
k MR^2 + F dMR/dz from the geometric reference, the damping c MR^2, the linkage's
inertia), every r.m.s. within 0.5 %, for both templates and perturbed hardpoints; the
slide-joint car with k MR^2 alone misses the preload's term."""

from __future__ import annotations

import numpy as np
import pytest

from suspga.linkage import ride
from suspga.linkage.hardpoints import load
from suspga.reference import linkage
from suspga.vehicles.base import linear_run
from tests.linkage.test_geometry import FILES, perturbed

CAR = ride.LinkageCar()


def small_road(seconds: float = 3.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(time s, zg m, zg' m/s) at the car's timestep: twelve sines from 0.5 to 20 Hz,
    0.5 mm r.m.s. each over sqrt(12), faded in over 0.5 s."""
    t = np.arange(round(seconds / CAR.timestep)) * CAR.timestep
    rng = np.random.default_rng(8608)
    freq = np.geomspace(0.5, 20.0, 12)
    phase = rng.uniform(0.0, 2 * np.pi, 12)
    zg = (0.5e-3 / np.sqrt(12) * np.sin(2 * np.pi * freq * t[:, None] + phase)).sum(axis=1)
    zg *= np.clip(t / 0.5, 0.0, 1.0)
    return t, zg, np.gradient(zg, CAR.timestep)


def rms(v: np.ndarray) -> float:
    return float(np.sqrt(np.mean(v**2)))


def linear_rms(h, built, rate: float, masses) -> np.ndarray:
    """The linear car's r.m.s. (body acceleration, travel, dynamic tyre load)."""
    ratio, _ = linkage.motion_ratio(h)
    a, b = linkage.small_motion(masses, rate, CAR.damping * ratio**2, CAR.tire_stiffness,
                                CAR.tire_damping)  # fmt: skip
    t, zg, vg = small_road()
    x, xdot = linear_run(a, b, np.column_stack([zg, vg]), t)
    tyre = CAR.tire_stiffness * (zg - x[:, 1]) + CAR.tire_damping * (vg - x[:, 3])
    return np.array([rms(xdot[:, 2]), rms(x[:, 0] - x[:, 1]), rms(tyre)])


def mujoco_rms(h) -> np.ndarray:
    _, zg, vg = small_road()
    r = ride.run(h, CAR, zg, vg)
    assert r.closure_m < 2e-6
    return np.array([rms(r.body_accel_mps2), rms(r.susp_travel_m), rms(r.tire_force_n)])


@pytest.mark.parametrize("template", sorted(FILES))
def test_the_car_rests_at_its_design_position(template):
    h = load(FILES[template])
    r = ride.run(h, CAR, np.zeros(5000), np.zeros(5000))
    assert np.abs(r.susp_travel_m).max() < 1e-5
    assert np.abs(r.body_accel_mps2).max() < 1e-3
    # the loops' equality constraints give a little under the static load: the
    # strut's weld turns the wheel by 0.012 deg, the wishbones' connects by 0.002 deg
    assert np.abs(r.camber_deg).max() < 0.02


@pytest.mark.parametrize("template", sorted(FILES))
@pytest.mark.parametrize("seed", [None, 1, 2])
def test_small_motions_are_the_linear_car_of_the_geometry(template, seed):
    h = load(FILES[template])
    if seed is not None:
        h = perturbed(h, seed)
    built = ride.build(h, CAR)
    rate = linkage.wheel_rate(h, CAR.spring_rate, built.preload_n)
    expected = linear_rms(h, built, rate, ride.masses(built))
    got = mujoco_rms(h)
    np.testing.assert_allclose(got, expected, rtol=0.005)


def test_a_slide_joint_with_k_mr2_alone_misses_the_preload():
    """The HMMWV front's motion ratio falls as the wheel rises (dMR/dz < 0): the
    preload's term takes 15 % off k MR^2, and the slide-joint car with k MR^2 rides
    stiffer than the linkage (body acceleration 3-4 % higher)."""
    h = load(FILES["double_wishbone"])
    built = ride.build(h, CAR)
    ratio, rate = linkage.motion_ratio(h)
    assert rate < 0
    total, wheel, _ = ride.masses(built)
    slide = (total, wheel, wheel)  # a slide joint: no coupling of its own
    plain = linear_rms(h, built, CAR.spring_rate * ratio**2, slide)
    full = linkage.wheel_rate(h, CAR.spring_rate, built.preload_n)
    assert full / (CAR.spring_rate * ratio**2) == pytest.approx(0.85, abs=0.02)
    got = mujoco_rms(h)
    assert plain[0] / got[0] - 1 > 0.02


@pytest.mark.parametrize("template", sorted(FILES))
def test_the_rest_is_the_design_position(template):
    """The secant step on the free length puts the rest on the design: the spring at
    its design length to 1e-8 m, the body and wheel where the file puts them to 1e-6 m
    (the loops' soft closures aside), from 0.7 mm off on the strut without it."""
    import mujoco

    from suspga.linkage import mjcf

    h = load(FILES[template])
    built = ride.build(h, CAR)
    model, data = built.model, mujoco.MjData(built.model)
    mujoco.mj_forward(model, data)
    design = float(data.ten_length[0])
    data.qpos[:] = built.rest_qpos
    mujoco.mj_forward(model, data)
    assert abs(float(data.ten_length[0]) - design) < 1e-8
    assert abs(float(data.qpos[model.joint("heave").qposadr[0]])) < 1e-6
    assert abs(float(data.site("wheel_centre").xpos[2] - h.points["wheel_centre"][2])) < 1e-6
    assert mjcf.closure(data, h) < 1e-6
