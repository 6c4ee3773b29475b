"""The full car on four linkage corners (``vehicle.hardpoints``: the file's corner at the
left wheels, its mirror at the right): its rest on the design position, its rollouts
through the simulator against the exact small-motion reference over two-track roads
(both templates, perturbed hardpoints), a check that the reference can tell the load
turning with the roll, and a short logged study whose replay draws all four corners."""

from __future__ import annotations

import json

import mujoco
import numpy as np
import pytest
import yaml

from suspga import config
from suspga.linkage.hardpoints import LINKS, load
from suspga.log.reader import read_log
from suspga.reference import linkage
from suspga.sim.equilibrium import static_equilibrium
from suspga.sim.model import build_model, write_parameters
from suspga.vehicles import full_car_linkage as fcl
from suspga.vehicles import half_car_linkage as hcl
from suspga.vehicles.base import linear_run
from tests.conftest import run_cli
from tests.linkage.test_geometry import FILES
from tests.linkage.test_kinematics_log import scene_frames
from tests.vehicles.test_half_car_linkage import simulated
from tests.vehicles.test_quarter_car_linkage import hardpoints_file, rms

SPEED = 10.0  # m/s
DESIGNS = [
    {"ks_f": 60000.0, "cs_f": 4000.0, "ks_r": 50000.0, "cs_r": 3500.0},
    {"ks_f": 150000.0, "cs_f": 12000.0, "ks_r": 120000.0, "cs_r": 9000.0},
]


def scenario(hardpoints, frequency_hz: float = 2.0, **extra):
    """A short study over a two-track road: 1 mm sines of different wavelengths on
    the two paths (so the body heaves, pitches and rolls)."""
    track = {"kind": "sine", "length": 1.5 * SPEED}
    data = {
        "name": "full-linkage-test",
        "vehicle": {"model": "full_car_linkage", "hardpoints": str(hardpoints)},
        "road": {"kind": "two_track",
                 "left": track | {"wavelength": SPEED / frequency_hz, "amplitude": 0.001},
                 "right": track | {"wavelength": SPEED / frequency_hz / 1.3,
                                   "amplitude": 0.0007}},
        "speed": SPEED,
        "design": {g: [20000.0, 200000.0] if g.startswith("ks") else [1000.0, 15000.0]
                   for g in ("ks_f", "cs_f", "ks_r", "cs_r")},
    }  # fmt: skip
    data.update(extra)
    return config.from_mapping(data)


@pytest.mark.parametrize("template", sorted(FILES))
def test_the_rest_is_the_design_position_level_and_symmetric(template):
    """The body level at its design height and all four springs at their design
    length, to 1e-7 m; the tyre loads the car's statics, left equal to right (the
    warp four tyres leave free taken as none)."""
    scen = scenario(FILES[template])
    model = build_model(scen)
    write_parameters(model, scen.kind, scen.parameters(DESIGNS[0]))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    springs = [model.tendon(f"{c}_spring").id for c in fcl.CORNER_NAMES]
    design = data.ten_length[springs].copy()
    eq = static_equilibrium(model)
    data.qpos[:] = eq.qpos
    mujoco.mj_forward(model, data)
    np.testing.assert_allclose(data.ten_length[springs], design, atol=1e-7)
    for joint in ("heave", "pitch", "roll"):
        assert abs(float(data.joint(joint).qpos[0])) < 1e-7, joint
    loads = eq.actuator_forces_n[[model.actuator(f"{c}_tire").id for c in fcl.CORNER_NAMES]]
    np.testing.assert_allclose(loads[0], loads[1], rtol=1e-9)
    np.testing.assert_allclose(loads[2], loads[3], rtol=1e-9)
    p = scen.parameters(DESIGNS[0])
    mounts = [model.body(f"{c}_mount").id for c in fcl.CORNER_NAMES]
    weight = model.body_subtreemass[mounts] * 9.81
    total = p["ms"] * 9.81 + float(weight.sum())
    moment = float(weight @ data.subtree_com[mounts, 0])  # about the CG, + ahead
    front = (total * p["b"] + moment) / (p["a"] + p["b"])
    np.testing.assert_allclose(loads.sum(), total, rtol=1e-9)
    np.testing.assert_allclose(loads[:2].sum(), front, rtol=1e-6)


FIELDS = (
    "heave_accel_mps2", "pitch_accel_radps2", "roll_accel_radps2", "seat_accel_mps2",
    *(f"{c}_{f}" for c in fcl.CORNER_NAMES for f in ("travel_m", "tire_force_n")),
    "front_left_spring_length_m", "rear_right_spring_length_m",
)  # fmt: skip


@pytest.mark.parametrize("template", sorted(FILES))
@pytest.mark.parametrize("seed", [None, 3])
def test_small_motions_are_the_exact_full_car_of_the_geometry(template, seed, tmp_path):
    """1 mm and 0.7 mm sines on the two paths at 2 and 5 Hz, the rears a + b behind:
    every r.m.s. within 0.5 % of the reference's linear full car (each wheel's rate k
    MR^2 + F dMR/dz and damping c MR^2 from the geometric solve, the car's inertia
    through its least-energy motions, the load through each linkage turning with the
    pitch and the roll as the wheel moves forward and outward), each wheel's camber
    (its own and the body's roll) too."""
    path = hardpoints_file(template, seed, tmp_path)
    for frequency in (2.0, 5.0):
        scen = scenario(path, frequency)
        got = simulated(scen, DESIGNS)
        want = scen.kind.exact([scen.parameters(d) for d in DESIGNS], scen.road_input)
        for field in FIELDS:
            a, b = getattr(got, field), getattr(want, field)
            if field.endswith("length_m"):
                a, b = a - a[:, :1], b - b[:, :1]
            np.testing.assert_allclose(rms(a), rms(b), rtol=0.005, err_msg=field)
        for c in fcl.CORNER_NAMES:
            field = f"{c}_camber_deg"
            np.testing.assert_allclose(
                rms(getattr(got, field)), rms(getattr(want, field)), rtol=0.005, err_msg=field
            )


def test_the_load_turning_with_the_roll_is_in_the_car():
    """The check can fail: on the HMMWV corner (its wheel moves outward 0.20 m per m of
    travel) the reference without the roll term (F_t - m_u g) * lateral misses MuJoCo's
    r.m.s. roll acceleration by more than 5 %, with it by under 0.5 %."""
    h = load(FILES["double_wishbone"])
    scen = scenario(FILES["double_wishbone"])
    p = scen.parameters(DESIGNS[0])
    axles = hcl.axles_of(h, {**p, "ms": p["ms"] / 2.0})
    lateral = linkage.gradients(h)[1]
    roads = [
        scen.road_input(0.0 if c.startswith("front") else p["a"] + p["b"], c.split("_")[1])
        for c in fcl.CORNER_NAMES
    ]
    u = np.column_stack([col for w in roads for col in (w.elevation_m, w.velocity_mps)])
    track, mass = fcl.track_of(h), fcl.inertia(h, p)
    roll = [
        rms(
            linear_run(*fcl.matrices_of(p, axles, mass, sideways, track), u, roads[0].time_s)[1][
                :, 9
            ]
        )
        for sideways in (lateral, 0.0)
    ]
    got = rms(simulated(scen, DESIGNS[:1]).roll_accel_radps2[0])
    assert got == pytest.approx(roll[0], rel=0.005)
    assert abs(roll[1] / got - 1.0) > 0.05


def test_a_short_study_logs_a_replay_of_all_four_corners(tmp_path):
    """``suspga optimize`` on a small study over a pothole under the left wheels: the
    log reads back with CRCs; its replay draws each corner's arms rigid, the left
    uprights down into the dip and back, the right ones at their side of the car; the
    layout's camera follows the front left corner."""
    from suspga.log import layout

    data = {
        "name": "full-linkage-log",
        "vehicle": {"model": "full_car_linkage", "hardpoints": str(FILES["double_wishbone"]),
                    "front_suspension_damping": 8000.0, "rear_suspension_damping": 8000.0},
        "road": {"kind": "two_track",
                 "left": {"kind": "event", "length": 10.0, "background": "flat",
                          "events": [{"shape": "cosine_dip", "start": 2.0, "length": 0.8,
                                      "depth": 0.03}]},
                 "right": {"kind": "sine", "wavelength": 10.0, "amplitude": 0.0,
                           "length": 10.0}},
        "speed": 8.0,
        "design": {"ks_f": [100000, 300000], "ks_r": [100000, 300000]},
        "ga": {"population": 4, "generations": 1, "seed": 2},
    }  # fmt: skip
    scen_file = tmp_path / "full.yaml"
    scen_file.write_text(yaml.safe_dump(data))
    log = tmp_path / "run.mcap"
    status, out, err = run_cli(["optimize", str(scen_file), "--json", "--log", str(log)])
    assert status == 0, err
    assert json.loads(out)["best"]
    record = read_log(log)  # CRCs checked
    assert record.complete and record.kind.name == "full_car_linkage"
    frames = scene_frames(log)
    assert len(frames) == record.counts["/scene"] > 30
    for c in fcl.CORNER_NAMES:
        for link in LINKS["double_wishbone"]:
            drawn = np.array([f[f"{c}_{link}"] for f in frames])  # (frames, points, 3)
            sides = np.linalg.norm(np.diff(drawn, axis=1), axis=2)
            np.testing.assert_allclose(sides, sides[:1].repeat(len(frames), 0), atol=1e-5)
        upright = np.array([f[f"{c}_upright"][1] for f in frames])  # the wheel centre
        assert np.sign(upright[0, 1]) == (1.0 if c.endswith("left") else -1.0), c
        if c.endswith("left"):
            assert upright[:, 2].min() < upright[0, 2] - 0.01, c
    replay = layout.build_layout(record.kind)["configById"]["3D!replay"]
    assert replay["followTf"] == "front_left_wheel"
