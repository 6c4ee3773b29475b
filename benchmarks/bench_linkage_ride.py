"""Ride with a linkage corner against the slide-joint quarter car it replaces (a study,
not a test; docs/linkage.md).

For the HMMWV front double wishbone and Chrono's generic MacPherson strut (their
hardpoints, ``tests/data/suspensions``) under the same quarter car (``LinkageCar``'s
defaults: 400 kg body, 40 kg wheel, a 60 kN/m spring and a 3 kN.s/m damper along the
spring's line), the linkage car in MuJoCo (``suspga.linkage.ride``) against two linear
cars: the slide-joint car an engineer would plug in (wheel rate k MR^2, damping c MR^2,
the wheel's effective mass), and the linkage's own small-motion car (the preload's term
F dMR/dz in the wheel rate and the arms' inertia coupling, ``reference.linkage``).
First small motions (twelve sines, 0.5 mm r.m.s.): r.m.s. body acceleration, travel and
dynamic tyre load; then the shipped pothole study's pothole at ``--speed`` m/s with a
tyre that cannot pull, against suspga's own slide-joint quarter car (its MJCF, lift-off
on) with k MR^2 and with the preload's term: peaks, time in the air, and the camber
and scrub the slide joint cannot have.

Run: python benchmarks/bench_linkage_ride.py [--speed 8] [--plot out.png]
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import suspga  # noqa: E402
from suspga.linkage import ride  # noqa: E402
from suspga.linkage.hardpoints import load  # noqa: E402
from suspga.reference import linkage  # noqa: E402
from suspga.sim.evaluation import Evaluator  # noqa: E402
from suspga.vehicles.base import linear_run  # noqa: E402
from tests.linkage.test_ride import small_road  # noqa: E402

DATA = ROOT / "tests" / "data" / "suspensions"
FILES = {
    "HMMWV front double wishbone": DATA / "HMMWV_DoubleWishboneFront.json",
    "generic MacPherson strut": DATA / "Generic_MacPhersonStrut.json",
}
CAR = ride.LinkageCar()
LIFTING = replace(CAR, lift_off=True)


def linear(a, b, t, zg, vg) -> dict[str, np.ndarray]:
    """A linear car's responses over (zg, zg') at times t."""
    x, xdot = linear_run(a, b, np.column_stack([zg, vg]), t)
    tyre = CAR.tire_stiffness * (zg - x[:, 1]) + CAR.tire_damping * (vg - x[:, 3])
    return {"accel": xdot[:, 2], "travel": x[:, 0] - x[:, 1], "tyre": tyre}


def cars(h) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """The two linear cars of a corner: label -> (A, B)."""
    built = ride.build(h, CAR)
    ratio, _ = linkage.motion_ratio(h)
    total, wheel, coupling = ride.masses(built)
    damping = CAR.damping * ratio**2
    kt, ct = CAR.tire_stiffness, CAR.tire_damping
    plain = CAR.spring_rate * ratio**2
    full = linkage.wheel_rate(h, CAR.spring_rate, built.preload_n)
    print(f"  MR {ratio:.4f}, preload {built.preload_n:.0f} N, k MR^2 {plain / 1e3:.2f} kN/m, "
          f"with the preload's term {full / 1e3:.2f} kN/m; masses M {total:.2f}, "
          f"m_w {wheel:.2f}, m_c {coupling:.2f} kg")  # fmt: skip
    return {
        "slide joint, k MR^2": linkage.small_motion((total, wheel, wheel), plain, damping, kt, ct),
        "linkage's linear car": linkage.small_motion(
            (total, wheel, coupling), full, damping, kt, ct
        ),
    }


def mujoco(h, zg, vg, car: ride.LinkageCar = CAR) -> dict[str, np.ndarray]:
    r = ride.run(h, car, zg, vg)
    return {
        "time": r.time_s,
        "accel": r.body_accel_mps2,
        "travel": r.susp_travel_m,
        "tyre": r.tire_force_n,
        "camber": r.camber_deg,
        "scrub": r.wheel_lateral_m,
        "closure": np.array([r.closure_m]),
        "airborne": float(np.sum(r.tire_force_n <= -r.static_tire_force_n) * car.timestep),
    }


POTHOLE = "a cosine dip 0.8 m long and 6 cm deep, as scenarios/quarter_car_pothole.yaml's"


def pothole(h, speed: float) -> dict[str, dict]:
    """The pothole in MuJoCo's linkage car and in suspga's slide-joint quarter car
    (its MJCF, RK4 at the linkage's step, lift-off) with the wheel rate k MR^2, then
    with the preload's term: label -> responses."""
    built = ride.build(h, CAR)
    ratio, _ = linkage.motion_ratio(h)
    total, wheel, _ = ride.masses(built)
    rates = {
        "slide joint, k MR^2": CAR.spring_rate * ratio**2,
        "slide joint, + F dMR/dz": linkage.wheel_rate(h, CAR.spring_rate, built.preload_n),
    }
    damping = CAR.damping * ratio**2
    mapping = {
        "name": "linkage-pothole-slide-twin",
        "vehicle": {
            "model": "quarter_car", "sprung_mass": total - wheel, "unsprung_mass": wheel,
            "tire_stiffness": CAR.tire_stiffness, "tire_damping": CAR.tire_damping,
            "tire": {"lift_off": True},
        },
        "road": {"kind": "event", "length": 30.0, "background": "flat", "events": [
            {"shape": "cosine_dip", "start": 10.0, "length": 0.8, "depth": 0.06}]},
        "speed": speed,
        "simulation": {"timestep": CAR.timestep, "integrator": "rk4"},
        "design": {"ks": [1e3, 1e6], "cs": [10.0, 1e5]},
    }  # fmt: skip
    scen = suspga.load(mapping)
    road = scen.road_input()
    out = {"MuJoCo linkage": mujoco(h, road.elevation_m, road.velocity_mps, LIFTING)}
    with Evaluator(scen) as ev:
        for label, rate in rates.items():
            r = ev.responses([{"ks": rate, "cs": damping}])
            static = float(r.static_tire_force_n[0])
            out[label] = {
                "time": r.time_s, "accel": r.body_accel_mps2[0], "travel": r.susp_travel_m[0],
                "tyre": r.tire_force_n[0],
                "airborne": float(np.sum(r.tire_force_n[0] <= -static) * CAR.timestep),
            }  # fmt: skip
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--speed", type=float, default=8.0, help="m/s")
    parser.add_argument("--plot", type=Path, help="a PNG of the pothole's responses")
    args = parser.parse_args()
    curves = {}
    for name, path in FILES.items():
        h = load(path)
        print(name)
        linear_cars = cars(h)
        ts, zs, vs = small_road()
        got = mujoco(h, zs, vs)
        print("  small motions, r.m.s. against MuJoCo's linkage (body accel, travel, tyre load):")
        for label, (a, b) in linear_cars.items():
            ref = linear(a, b, ts, zs, vs)
            errors = [100 * (np.sqrt(np.mean(ref[k] ** 2) / np.mean(got[k] ** 2)) - 1)
                      for k in ("accel", "travel", "tyre")]  # fmt: skip
            print(f"    {label:<22} " + "  ".join(f"{e:+6.2f} %" for e in errors))
        print(f"  pothole ({POTHOLE}, at {args.speed:g} m/s, the tyre lifting off), peaks:")
        rows = pothole(h, args.speed)
        print(f"    {'':<26} {'accel m/s2':>10} {'bump mm':>8} {'rebound mm':>10} "
              f"{'tyre kN':>8} {'airborne s':>10}")  # fmt: skip
        for label, r in rows.items():
            print(f"    {label:<26} {np.abs(r['accel']).max():10.3f} "
                  f"{-r['travel'].min() * 1e3:8.2f} {r['travel'].max() * 1e3:10.2f} "
                  f"{r['tyre'].max() / 1e3:8.3f} {r['airborne']:10.4f}")  # fmt: skip
        got = rows["MuJoCo linkage"]
        print(f"    camber {got['camber'].min():+.3f} to {got['camber'].max():+.3f} deg, "
              f"scrub {got['scrub'].min() * 1e3:+.2f} to {got['scrub'].max() * 1e3:+.2f} mm, "
              f"loops closed to {got['closure'][0]:.1e} m")  # fmt: skip
        curves[name] = rows
    if args.plot:
        plot(args.plot, curves)


def plot(path: Path, curves: dict) -> None:
    """Travel and tyre load over the pothole, per corner, the three cars overlaid."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, len(curves), figsize=(11, 6), sharex=True)
    for col, (name, rows) in enumerate(curves.items()):
        for label, r in rows.items():
            axes[0, col].plot(r["time"], r["travel"] * 1e3, label=label)
            axes[1, col].plot(r["time"], r["tyre"] / 1e3, label=label)
        axes[0, col].set_title(name)
        axes[0, col].set_ylabel("travel, mm (+ extension)")
        axes[1, col].set_ylabel("dynamic tyre load, kN")
        axes[1, col].set_xlabel("time, s")
    axes[0, 0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
