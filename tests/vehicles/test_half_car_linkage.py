"""The half car on two linkage corners (``vehicle.hardpoints``, the same corner at both
axles): its rest on the design position, its rollouts through the simulator against
the exact small-motion pitch-plane reference (both templates, perturbed hardpoints),
each wheel's camber against the geometric solve, and a check that the reference can
tell a wrong wheel rate."""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pytest

from suspga import config
from suspga.linkage.hardpoints import load
from suspga.reference import linkage
from suspga.sim.equilibrium import static_equilibrium
from suspga.sim.model import build_model, write_parameters
from suspga.sim.rollout import BatchSimulator
from suspga.vehicles import half_car_linkage as hcl
from suspga.vehicles.base import linear_run
from tests.linkage.test_geometry import FILES
from tests.vehicles.test_quarter_car_linkage import hardpoints_file, rms

SPEED = 10.0  # m/s
DESIGNS = [
    {"ks_f": 60000.0, "cs_f": 4000.0, "ks_r": 50000.0, "cs_r": 3500.0},
    {"ks_f": 150000.0, "cs_f": 12000.0, "ks_r": 120000.0, "cs_r": 9000.0},
]


def scenario(hardpoints, frequency_hz: float = 2.0, amplitude_m: float = 0.001):
    """A short sine-road study of the half car on the corner of ``hardpoints``."""
    return config.from_mapping(
        {
            "name": "half-linkage-test",
            "vehicle": {"model": "half_car_linkage", "hardpoints": str(hardpoints)},
            "road": {"kind": "sine", "wavelength": SPEED / frequency_hz,
                     "amplitude": amplitude_m, "length": 1.5 * SPEED},
            "speed": SPEED,
            "design": {g: [20000.0, 200000.0] if g.startswith("ks") else [1000.0, 15000.0]
                       for g in ("ks_f", "cs_f", "ks_r", "cs_r")},
        }
    )  # fmt: skip


def simulated(scen, designs):
    model = build_model(scen)
    road = scen.road_input()
    with BatchSimulator(model, scen.kind, road, road_behind=scen.road_input, nthread=2) as sim:
        return sim.simulate_chunk([scen.parameters(d) for d in designs])


@pytest.mark.parametrize("template", sorted(FILES))
def test_the_rest_is_the_design_position(template):
    """The body level at its design height and both springs at their design length,
    to 1e-7 m (the loops' soft closures aside)."""
    scen = scenario(FILES[template])
    model = build_model(scen)
    write_parameters(model, scen.kind, scen.parameters(DESIGNS[0]))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    springs = [model.tendon(f"{axle}_spring").id for axle in hcl.AXLES]
    design = data.ten_length[springs].copy()
    eq = static_equilibrium(model)
    data.qpos[:] = eq.qpos
    mujoco.mj_forward(model, data)
    np.testing.assert_allclose(data.ten_length[springs], design, atol=1e-7)
    assert abs(float(data.joint("heave").qpos[0])) < 1e-7
    assert abs(float(data.joint("pitch").qpos[0])) < 1e-7
    # the tyres carry the car: statics of the whole car, each corner's parts at their
    # own centre of mass (a little off its axle)
    loads = eq.actuator_forces_n[[model.actuator(f"{a}_tire").id for a in hcl.AXLES]]
    p = scen.parameters(DESIGNS[0])
    mounts = [model.body(f"{a}_mount").id for a in hcl.AXLES]
    weight = model.body_subtreemass[mounts] * 9.81
    moment = float(weight @ data.subtree_com[mounts, 0])  # about the CG, + ahead
    total = p["ms"] * 9.81 + float(weight.sum())
    front = (total * p["b"] + moment) / (p["a"] + p["b"])
    np.testing.assert_allclose(loads, [front, total - front], rtol=1e-6)


FIELDS = (
    "heave_accel_mps2", "pitch_accel_radps2", "seat_accel_mps2", "front_travel_m",
    "rear_travel_m", "front_tire_force_n", "rear_tire_force_n", "front_spring_length_m",
)  # fmt: skip


@pytest.mark.parametrize("template", sorted(FILES))
@pytest.mark.parametrize("seed", [None, 3])
def test_small_motions_are_the_exact_pitch_plane_car_of_the_geometry(template, seed, tmp_path):
    """1 mm of road at 2 Hz (the body's modes) and 8 Hz, the rear a + b behind: every
    r.m.s. within 0.5 % of the reference's linear half car (each axle's wheel rate k
    MR^2 + F dMR/dz and damping c MR^2 from the geometric solve, the linkages' inertia,
    the load turning with the pitch as the wheel moves forward)."""
    path = hardpoints_file(template, seed, tmp_path)
    for frequency in (2.0, 8.0):
        scen = scenario(path, frequency)
        got = simulated(scen, DESIGNS)
        want = scen.kind.exact([scen.parameters(d) for d in DESIGNS], scen.road_input)
        for field in FIELDS:
            a, b = getattr(got, field), getattr(want, field)
            if field.endswith("length_m"):
                a, b = a - a[:, :1], b - b[:, :1]
            np.testing.assert_allclose(rms(a), rms(b), rtol=0.005, err_msg=field)


@pytest.mark.parametrize("template", sorted(FILES))
def test_each_wheels_camber_is_the_geometric_solves_at_its_travel(template):
    """Sample by sample, each wheel's camber change is the loop-closure solve's at the
    wheel's travel relative to the body, to 1e-3 deg (the sweep's tolerance is 0.01)."""
    h = load(FILES[template])
    scen = scenario(FILES[template], 2.0, 0.004)
    got = simulated(scen, DESIGNS[:1])
    rest = linkage.angles(h, linkage.solve(h, 0.0)[0])[0]
    for axle in hcl.AXLES:
        travel = -getattr(got, f"{axle}_travel_m")[0, ::250]
        camber = getattr(got, f"{axle}_camber_deg")[0, ::250]
        want = [linkage.angles(h, linkage.solve(h, float(s))[0])[0] - rest for s in travel]
        assert np.max(np.abs(travel)) > 3e-3  # the wheel moves well past linear
        np.testing.assert_allclose(camber, want, atol=1e-3, err_msg=axle)


def test_the_reference_tells_a_slide_joint_wheel_rate():
    """The check can fail: the same reference with the slide-joint wheel rate k MR^2
    (the preload's F dMR/dz left out) misses the HMMWV's r.m.s. body acceleration by
    more than 2 %."""
    h = load(FILES["double_wishbone"])
    scen = scenario(FILES["double_wishbone"], 2.0)
    p = scen.parameters(DESIGNS[0])
    ratio, _ = linkage.motion_ratio(h)
    right = hcl.axles_of(h, p)
    wrong = tuple(
        dataclasses.replace(a, rate=p[f"ks_{s}"] * ratio**2)
        for a, s in zip(right, ("f", "r"), strict=True)
    )
    front, rear = scen.road_input(0.0), scen.road_input(p["a"] + p["b"])
    u = np.column_stack(
        [front.elevation_m, front.velocity_mps, rear.elevation_m, rear.velocity_mps]
    )
    accel = [linear_run(*hcl.matrices_of(p, axles), u, front.time_s)[1][:, 4] for axles in
             (right, wrong)]  # fmt: skip
    got = simulated(scen, DESIGNS[:1]).heave_accel_mps2[0]
    assert rms(got) == pytest.approx(rms(accel[0]), rel=0.005)
    assert abs(rms(accel[1]) / rms(got) - 1.0) > 0.02


def test_the_load_turning_with_the_pitch_is_in_the_car():
    """The reference's stiffness (F_t - m_u g) * forward between travel and pitch is
    MuJoCo's: on the strut (its wheel moves forward 0.10 m per m of travel) at 2 Hz,
    the reference without it misses the r.m.s. heave acceleration by more than 0.8 %,
    with it MuJoCo is within 0.3 %."""
    h = load(FILES["macpherson"])
    scen = scenario(FILES["macpherson"], 2.0)
    p = scen.parameters(DESIGNS[0])
    right = hcl.axles_of(h, p)
    without = tuple(dataclasses.replace(a, forward=0.0) for a in right)
    front, rear = scen.road_input(0.0), scen.road_input(p["a"] + p["b"])
    u = np.column_stack(
        [front.elevation_m, front.velocity_mps, rear.elevation_m, rear.velocity_mps]
    )
    accel = [linear_run(*hcl.matrices_of(p, axles), u, front.time_s)[1][:, 4] for axles in
             (right, without)]  # fmt: skip
    got = rms(simulated(scen, DESIGNS[:1]).heave_accel_mps2[0])
    assert got == pytest.approx(rms(accel[0]), rel=0.003)
    assert abs(rms(accel[1]) / got - 1.0) > 0.008


def test_a_nonlinear_damper_and_stops_act_along_each_spring_line():
    """A bilinear damper on each axle (knee 5 mm/s), a bump stop at the front and a
    rebound stop at the rear (1 and 0.7 mm along the line), against the small-motion
    half car (:func:`hcl.mck`, no linear damping) with the damper's and stops' forces
    F along each line written out by hand (the line's extension -MR s and its rate,
    MR F on the travel s) and integrated with scipy (DOP853, tight tolerances): the
    r.m.s. heave and pitch accelerations, travels, tyre loads and damper forces within
    0.5 %, each stop's engaged time within 2 % and peak force within 1 %."""
    from scipy.integrate import solve_ivp

    from suspga.vehicles.components import Fitted, corner_values

    damper = {"kind": "bilinear", "bump_low": 6000.0, "bump_high": 2000.0,
              "rebound_low": 15000.0, "rebound_high": 5000.0, "knee": 0.005}  # fmt: skip
    data = {
        "name": "half-linkage-components",
        "vehicle": {
            "model": "half_car_linkage", "hardpoints": str(FILES["double_wishbone"]),
            "front_damper": damper, "rear_damper": damper,
            "front_bump_stop": {"clearance": 0.001, "stiffness": 300000.0},
            "rear_rebound_stop": {"clearance": 0.0007, "stiffness": 200000.0},
        },
        "road": {"kind": "sine", "wavelength": SPEED / 2.0, "amplitude": 0.002,
                 "length": 1.5 * SPEED},
        "speed": SPEED,
        "design": {"ks_f": [50000, 600000], "ks_r": [50000, 600000]},
    }  # fmt: skip
    scen = config.from_mapping(data)
    design = {"ks_f": 150000.0, "ks_r": 120000.0}
    p = scen.parameters(design)
    assert p["cs_f"] == p["cs_r"] == 0.0  # the dampers replace the lines' linear damping
    got = simulated(scen, [design])
    h = load(FILES["double_wishbone"])
    fitted = [Fitted(chosen, corner_values(corner, p)) for corner, chosen in scen.kind.fitted()]
    mr, _ = linkage.motion_ratio(h)
    m, c, k = hcl.mck(p, hcl.axles_of(h, p))
    inverse = np.linalg.inv(m)
    t = got.time_s
    xs = (p["a"], -p["b"])
    wave = 2 * np.pi / scen.road.wavelength_m  # rad/m

    def road(ti: float) -> np.ndarray:
        """(zg_f, zg_f', zg_r, zg_r') at ti: the sine from the road's start, the rear
        wheel a + b behind (on the flat before it)."""
        out = []
        for behind in (0.0, p["a"] + p["b"]):
            x_m = SPEED * ti - behind
            on = x_m >= 0.0
            out += [on * scen.road.amplitude_m * np.sin(wave * x_m),
                    on * scen.road.amplitude_m * wave * SPEED * np.cos(wave * x_m)]  # fmt: skip
        return np.array(out)

    def forces(x: np.ndarray) -> tuple[np.ndarray, list]:
        """The lines' generalised forces on the travels, and each line's (damper,
        bump, rebound) force."""
        q = np.zeros(4)
        parts = []
        for i, f in enumerate(fitted):
            line_rate = -mr * x[6 + i]
            extension = -mr * x[2 + i]
            d = float(f.damper_force(np.array([line_rate]))[0])
            bump, rebound = (float(v[0]) for v in f.stop_force(np.array([extension])))
            q[2 + i] = mr * (d - bump + rebound)
            parts.append((d, bump, rebound))
        return q, parts

    def rhs(ti: float, x: np.ndarray) -> np.ndarray:
        u = road(ti)
        q = -c @ x[4:] - k @ x[:4] + forces(x)[0]
        for i, (s, x_m) in enumerate(zip(("f", "r"), xs, strict=True)):
            tyre = np.array([1.0, -x_m, 0.0, 0.0]) + np.eye(4)[2 + i]
            q += tyre * (p[f"kt_{s}"] * u[2 * i] + p[f"ct_{s}"] * u[2 * i + 1])
        return np.r_[x[4:], inverse @ q]

    sol = solve_ivp(rhs, (0, t[-1]), np.zeros(8), method="DOP853", t_eval=t, rtol=1e-10,
                    atol=1e-13, max_step=1e-3)  # fmt: skip
    x = sol.y
    accel = np.array([rhs(ti, xi)[4:6] for ti, xi in zip(t, x.T, strict=True)])
    parts = np.array([forces(xi)[1] for xi in x.T])  # (nstep, axle, 3)
    metrics = scen.kind.ride_metrics(got, [p])
    assert np.abs(-mr * x[6]).max() > 4 * 0.005  # the knee is crossed
    tyres = []
    for i, axle in enumerate(hcl.AXLES):
        wheel = x[0] - xs[i] * x[1] + x[2 + i]
        rate = x[4] - xs[i] * x[5] + x[6 + i]
        u = np.array([road(ti) for ti in t])
        s = axle[0]
        tyre = p[f"kt_{s}"] * (u[:, 2 * i] - wheel) + p[f"ct_{s}"] * (u[:, 2 * i + 1] - rate)
        tyres.append(tyre)
    for i, axle in enumerate(hcl.AXLES):
        tyre = tyres[i]
        for name, mine, theirs in (
            ("travel", getattr(got, f"{axle}_travel_m")[0], -x[2 + i]),
            ("tyre", getattr(got, f"{axle}_tire_force_n")[0], tyre),
            ("damper", getattr(got, f"{axle}_damper_force_n")[0], parts[:, i, 0]),
        ):
            assert rms(mine) == pytest.approx(rms(theirs), rel=0.005), (axle, name)
        for j, stop in ((1, "bump"), (2, "rebound")):
            force = parts[:, i, j]
            if not force.any():
                assert metrics[f"{axle}_{stop}_stop_time_s"][0] == 0.0
                continue
            assert metrics[f"{axle}_{stop}_stop_time_s"][0] == pytest.approx(
                np.count_nonzero(force > 0) * got.timestep_s, rel=0.02
            ), (axle, stop)
            assert metrics[f"{axle}_max_{stop}_stop_force"][0] == pytest.approx(
                force.max(), rel=0.01
            ), (axle, stop)
    assert parts[:, 0, 1].max() > 0 and parts[:, 1, 2].max() > 0  # both stops engaged
    for j, field in enumerate(("heave_accel_mps2", "pitch_accel_radps2")):
        assert rms(getattr(got, field)[0]) == pytest.approx(rms(accel[:, j]), rel=0.005), field


def test_a_short_study_logs_a_replay_of_both_corners_moving_with_their_wheels(tmp_path):
    """``suspga optimize`` on a small half-car study over a pothole: the log reads back
    with CRCs; its replay draws each corner's arms rigid, the front corner's upright
    down into the dip with its wheel and back, the rear corner's a + b later; the
    layout's camera follows the front corner."""
    import json

    import yaml

    from suspga.linkage.hardpoints import LINKS
    from suspga.log import layout
    from suspga.log.reader import read_log
    from tests.conftest import run_cli
    from tests.linkage.test_kinematics_log import scene_frames

    data = {
        "name": "half-linkage-log",
        "vehicle": {"model": "half_car_linkage", "hardpoints": str(FILES["double_wishbone"]),
                    "front_suspension_damping": 8000.0, "rear_suspension_damping": 8000.0},
        "road": {"kind": "event", "length": 10.0, "background": "flat",
                 "events": [{"shape": "cosine_dip", "start": 2.0, "length": 0.8,
                             "depth": 0.04}]},
        "speed": 8.0,
        "design": {"ks_f": [100000, 400000], "ks_r": [100000, 400000]},
        "ga": {"population": 6, "generations": 2, "seed": 2},
    }  # fmt: skip
    scen_file = tmp_path / "half.yaml"
    scen_file.write_text(yaml.safe_dump(data))
    log = tmp_path / "run.mcap"
    status, out, err = run_cli(["optimize", str(scen_file), "--json", "--log", str(log)])
    assert status == 0, err
    assert json.loads(out)["best"]
    record = read_log(log)  # CRCs checked
    assert record.complete and record.kind.name == "half_car_linkage"
    frames = scene_frames(log)
    assert len(frames) == record.counts["/scene"] > 30
    dips = {}
    for axle in hcl.AXLES:
        for link in (*LINKS["double_wishbone"], "spring"):
            assert f"{axle}_{link}" in frames[0], (axle, link)
        for link in LINKS["double_wishbone"]:
            drawn = np.array([f[f"{axle}_{link}"] for f in frames])  # (frames, points, 3)
            sides = np.linalg.norm(np.diff(drawn, axis=1), axis=2)
            np.testing.assert_allclose(sides, sides[:1].repeat(len(frames), 0), atol=1e-5)
        upright = np.array([f[f"{axle}_upright"][1, 2] for f in frames])  # the wheel centre
        assert upright.min() < upright[0] - 0.01 and abs(upright[-1] - upright[0]) < 0.01
        dips[axle] = int(np.argmin(upright))
    p = config.from_mapping(data).parameters()
    frame_s = 1.0 / 50.0
    assert dips["rear"] - dips["front"] == pytest.approx((p["a"] + p["b"]) / 8.0 / frame_s, abs=3)
    replay = layout.build_layout(record.kind)["configById"]["3D!replay"]
    assert replay["followTf"] == "front_wheel" and replay["cameraState"]["distance"] < 3
