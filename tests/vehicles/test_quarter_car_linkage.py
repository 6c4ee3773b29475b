"""The quarter car on a linkage corner as a scenario's kind (``vehicle.hardpoints``):
its rollouts through the simulator against the exact small-motion reference (both
templates, perturbed hardpoints), a short study logged and read back with CRCs whose
replay draws the arms rigid and moving with the wheel, and bad input refused."""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml

from suspga import config
from suspga.errors import InputError
from suspga.linkage.hardpoints import COLOURS, LINKS, load
from suspga.log import layout
from suspga.log.reader import read_log
from suspga.reference import linkage
from suspga.sim.model import build_model
from suspga.sim.rollout import BatchSimulator
from suspga.vehicles import quarter_car
from suspga.vehicles.base import linear_run
from tests.conftest import ROOT, run_cli
from tests.linkage.test_geometry import FILES, perturbed
from tests.linkage.test_kinematics_log import scene_frames


def mapping(hardpoints, **changes) -> dict:
    """A small study of the linkage car: a sine road of small amplitude."""
    data = {
        "name": "linkage-test",
        "vehicle": {"model": "quarter_car_linkage", "hardpoints": str(hardpoints)},
        "road": {"kind": "sine", "wavelength": 4.0, "amplitude": 0.002, "length": 12.0},
        "speed": 8.0,
        "design": {"ks": [100000, 400000], "cs": [3000, 20000]},
    }
    data.update(changes)
    return data


def rms(v: np.ndarray) -> np.ndarray:
    return np.sqrt(np.mean(v**2, axis=-1))


def simulated(scen, designs):
    model = build_model(scen)
    with BatchSimulator(model, scen.kind, scen.road_input(), nthread=2) as sim:
        return sim.simulate_chunk([scen.parameters(d) for d in designs])


def hardpoints_file(template: str, seed: int | None, tmp_path):
    """The template's file, or its points perturbed (written as YAML)."""
    if seed is None:
        return FILES[template]
    h = perturbed(load(FILES[template]), seed)
    path = tmp_path / f"{template}-{seed}.yaml"
    points = {k: [float(x) for x in v] for k, v in h.points.items()}
    path.write_text(yaml.safe_dump({"template": template, "points": points}))
    return path


@pytest.mark.parametrize("template", sorted(FILES))
@pytest.mark.parametrize("seed", [None, 3])
def test_small_motions_are_the_exact_linear_car_of_the_geometry(template, seed, tmp_path):
    """2 mm of road at 2 Hz (near the body's resonance) and 8 Hz: every r.m.s. within
    0.5 % of the reference's linear car (wheel rate k MR^2 + F dMR/dz, damping c MR^2,
    the linkage's inertia, camber and track change at the geometric gradients)."""
    path = hardpoints_file(template, seed, tmp_path)
    designs = [{"ks": 150000.0, "cs": 5000.0}, {"ks": 350000.0, "cs": 15000.0}]
    for wavelength in (4.0, 1.0):
        road = {"kind": "sine", "wavelength": wavelength, "amplitude": 0.002, "length": 12.0}
        scen = config.from_mapping(mapping(path, road=road))
        got = simulated(scen, designs)
        want = scen.kind.exact([scen.parameters(d) for d in designs], scen.road_input)
        for field in ("body_accel_mps2", "susp_travel_m", "tire_force_n", "camber_deg"):
            np.testing.assert_allclose(
                rms(getattr(got, field)), rms(getattr(want, field)), rtol=0.005, err_msg=field
            )
        # the wheel's sideways move is small to first order at design, so its second
        # order shows in r.m.s.: instead, at every sample, where the geometric solve puts
        # the wheel at the travel MuJoCo's car has then
        h = load(path)
        grid = np.linspace(-0.012, 0.012, 49)
        x0 = linkage.solve(h, 0.0)[1]
        poses = [linkage.solve(h, z, x0)[0] for z in grid]
        rest = h.side * linkage.axes(h, poses[24])[0][1]
        outward = [h.side * linkage.axes(h, pose)[0][1] - rest for pose in poses]
        wheel = -got.susp_travel_m
        assert np.abs(wheel).max() < grid[-1]
        lateral = got.wheel_lateral_m - np.interp(wheel, grid, outward)
        assert np.abs(lateral).max() < 1e-6, np.abs(lateral).max()  # m
        length = got.spring_length_m - want.spring_length_m
        assert np.abs(length).max() < 5e-5  # m: the spring's line, travel x MR


def test_a_slide_joint_at_k_mr2_is_not_the_linkage(tmp_path):
    """The reference can fail: the slide-joint car with k MR^2 alone (no preload term)
    misses the HMMWV corner's body acceleration by more than 2 %."""
    scen = config.from_mapping(mapping(FILES["double_wishbone"]))
    design = {"ks": 150000.0, "cs": 5000.0}
    got = simulated(scen, [design])
    mr, _ = linkage.motion_ratio(load(FILES["double_wishbone"]))
    p = scen.parameters(design)
    slide = {**p, "ks": p["ks"] * mr**2, "cs": p["cs"] * mr**2}
    road = scen.road_input()
    u = np.column_stack([road.elevation_m, road.velocity_mps])
    _, xdot = linear_run(*quarter_car.matrices(slide), u, road.time_s)
    assert abs(rms(xdot[:, 1]) / rms(got.body_accel_mps2[0]) - 1) > 0.02


def test_a_short_study_logs_a_replay_of_the_arms_moving_with_the_wheel(tmp_path):
    scen_file = tmp_path / "linkage.yaml"
    data = mapping(FILES["double_wishbone"], ga={"population": 6, "generations": 2, "seed": 2})
    data["road"] = {"kind": "event", "length": 6.0, "background": "flat",
                    "events": [{"shape": "cosine_dip", "start": 2.0, "length": 0.8,
                                "depth": 0.04}]}  # fmt: skip
    scen_file.write_text(yaml.safe_dump(data))
    log = tmp_path / "run.mcap"
    status, out, err = run_cli(["optimize", str(scen_file), "--json", "--log", str(log)])
    assert status == 0, err
    result = json.loads(out)
    record = read_log(log)  # CRCs checked
    assert record.complete and record.kind.name == "quarter_car_linkage"
    frames = scene_frames(log)
    assert len(frames) == record.counts["/scene"] > 30
    for link in LINKS["double_wishbone"]:
        assert link in COLOURS, link
        drawn = np.array([f[link] for f in frames])  # (frames, points, 3)
        sides = np.linalg.norm(np.diff(drawn, axis=1), axis=2)
        np.testing.assert_allclose(sides, sides[:1].repeat(len(frames), 0), atol=1e-5)
    # the upright's points follow the wheel down into the dip and back, the chassis's
    # pivots the body
    upright = np.array([f["upright"][1, 2] for f in frames])  # the wheel centre
    pivot = np.array([f["lower_arm"][0, 2] for f in frames])
    assert upright.min() < upright[0] - 0.01 and abs(upright[-1] - upright[0]) < 0.01
    assert np.ptp(pivot) < np.ptp(upright)
    assert "spring" in frames[0] and result["best"]
    fitted = layout.build_layout(record.kind)["configById"]["3D!replay"]
    assert fitted["cameraState"]["distance"] < 3


@pytest.mark.parametrize(
    ("vehicle", "extra", "key"),
    [
        ({}, {}, "vehicle.hardpoints"),
        ({"hardpoints": "nowhere.json"}, {}, "vehicle.hardpoints"),
        ({}, {"simulation": {"timestep": 0.001}}, "simulation.timestep"),
    ],
)
def test_bad_input_is_one_line_exit_2_nothing_written(vehicle, extra, key, tmp_path):
    data = mapping(FILES["double_wishbone"], **extra)
    data["vehicle"] = {"model": "quarter_car_linkage", "hardpoints": str(FILES["macpherson"])}
    data["vehicle"].update(vehicle)
    if not vehicle and not extra:
        del data["vehicle"]["hardpoints"]
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    log = tmp_path / "out.mcap"
    status, out, err = run_cli(["optimize", str(path), "--log", str(log)])
    assert status == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and key in err and "Traceback" not in err
    assert not log.exists()


def test_a_hardpoints_key_belongs_to_the_linkage_kind_only(tmp_path):
    data = mapping(FILES["double_wishbone"])
    data["vehicle"]["model"] = "quarter_car"
    with pytest.raises(InputError, match="hardpoints"):
        config.from_mapping(data)


@pytest.mark.parametrize("bump", ["linear", "table"])
def test_a_nonlinear_damper_and_stops_act_along_the_spring_line(bump, tmp_path):
    """A bilinear damper (knee 5 mm/s, well inside the motion) and bump and rebound
    stops (1 and 1.5 mm along the line; the bump stop linear or an elastomer's
    tabulated curve) on the HMMWV corner's spring line against the
    small-motion car written out by hand and integrated with scipy (DOP853, tight
    tolerances): the line's extension MR (z_b - z_w) and its rate, the damper's and
    stops' forces F along it, MR F at the wheel; the r.m.s. body acceleration, travel,
    tyre load, damper force and line velocity within 0.5 %, each stop's engaged time
    within 2 % and peak force within 1 %."""
    from scipy.integrate import solve_ivp

    from suspga.linkage import ride
    from suspga.vehicles.components import Fitted, corner_values

    data = mapping(FILES["double_wishbone"])
    data["vehicle"]["damper"] = {"kind": "bilinear", "bump_low": 6000.0, "bump_high": 2000.0,
                                 "rebound_low": 15000.0, "rebound_high": 5000.0,
                                 "knee": 0.005}  # fmt: skip
    data["vehicle"]["bump_stop"] = {  # on the line
        "linear": {"clearance": 0.001, "stiffness": 300000.0},
        "table": {"clearance": 0.001, "table": str(ROOT / "tests" / "data" / "elastomer_stop.csv")},
    }[bump]
    data["vehicle"]["rebound_stop"] = {"clearance": 0.0015, "stiffness": 200000.0}
    data["design"] = {"ks": [100000, 400000], "bump_low": [2000, 10000]}
    scen = config.from_mapping(data)
    design = {"ks": 200000.0, "bump_low": 6000.0}
    p = scen.parameters(design)
    assert p["cs"] == 0.0  # the damper replaces the line's linear damping
    got = simulated(scen, [design])
    h = load(FILES["double_wishbone"])
    corner, chosen = scen.kind.fitted()[0]
    fitted = Fitted(chosen, corner_values(corner, p))
    car = ride.LinkageCar(sprung_mass=p["ms"], unsprung_mass=p["mus"], spring_rate=p["ks"],
                          damping=0.0, tire_stiffness=p["kt"], tire_damping=p["ct"])  # fmt: skip
    built = ride.build(h, car)
    mr, _ = linkage.motion_ratio(h)
    rate = linkage.wheel_rate(h, p["ks"], built.preload_n)
    total, wheel, coupling = ride.masses(built)  # as reference.linkage.small_motion's
    mass = np.array([[total - 2 * coupling + wheel, coupling - wheel], [coupling - wheel, wheel]])
    inverse = np.linalg.inv(mass)
    road = scen.road
    speed = scen.speed_mps
    k = 2 * np.pi / road.wavelength_m

    def zg(t):
        return road.amplitude_m * np.sin(k * speed * t), road.amplitude_m * k * speed * np.cos(
            k * speed * t
        )

    def rhs(t, x):
        g, gdot = zg(t)
        line = mr * (x[2] - x[3])  # the line's extension rate
        force = mr * float(fitted.damper_force(np.array([line]))[0])
        bump, rebound = fitted.stop_force(np.array([mr * (x[0] - x[1])]))
        stop = mr * float(bump[0] - rebound[0])  # + pushes the line longer
        q = -np.array([[rate, -rate], [-rate, rate + p["kt"]]]) @ x[:2]
        q += np.array([stop - force, force - stop]) - np.array([0.0, p["ct"] * x[3]])
        q += np.array([0.0, p["kt"] * g + p["ct"] * gdot])
        return np.r_[x[2:], inverse @ q]

    t = got.time_s
    sol = solve_ivp(rhs, (0, t[-1]), np.zeros(4), method="DOP853", t_eval=t, rtol=1e-10,
                    atol=1e-13, max_step=1e-3)  # fmt: skip
    x = sol.y
    accel = np.array([rhs(ti, xi)[2] for ti, xi in zip(t, x.T, strict=True)])
    g, gdot = zg(t)
    tyre = p["kt"] * (g - x[1]) + p["ct"] * (gdot - x[3])
    line = mr * (x[2] - x[3])
    damper = fitted.damper_force(line)
    assert np.abs(line).max() > 4 * 0.005  # the knee is crossed
    extension = mr * (x[0] - x[1])
    assert extension.min() < -0.0015 and extension.max() > 0.0018  # both stops engaged
    metrics = scen.kind.ride_metrics(got, [p])
    for stop in ("bump", "rebound"):
        b, r = fitted.stop_force(extension)
        engaged = (b if stop == "bump" else r) > 0
        assert metrics[f"{stop}_stop_time_s"][0] == pytest.approx(
            np.count_nonzero(engaged) * got.timestep_s, rel=0.02
        ), stop
        assert metrics[f"max_{stop}_stop_force"][0] == pytest.approx(
            np.max(b if stop == "bump" else r), rel=0.01
        ), stop
    for name, mine, theirs in (
        ("accel", got.body_accel_mps2[0], accel),
        ("travel", got.susp_travel_m[0], x[0] - x[1]),
        ("tyre", got.tire_force_n[0], tyre),
        ("damper", got.damper_force_n[0], damper),
        ("line velocity", got.susp_velocity_mps[0], line),
    ):
        assert rms(mine) == pytest.approx(rms(theirs), rel=0.005), name


def test_a_linkage_corner_refuses_what_its_line_does_not_carry(tmp_path):
    for section in ({"spring": {"kind": "progressive", "k2": 1e5, "k3": 0.0}},
                    {"damper": {"kind": "bilinear", "motion_ratio": 0.5}},
                    {"control": {"law": "skyhook"}}):  # fmt: skip
        data = mapping(FILES["double_wishbone"])
        data["vehicle"].update(section)
        with pytest.raises(InputError, match="vehicle"):
            config.from_mapping(data)
