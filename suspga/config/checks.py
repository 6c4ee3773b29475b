"""The checks of a whole scenario: its run length against the road and the memory limit,
and the integrator's stability for the stiffest design of the bounds."""

from __future__ import annotations

import math

import numpy as np

from suspga.config.scenario import (
    Scenario,
)
from suspga.config.yaml_reader import Reader
from suspga.vehicles.components import Fitted, corner_values

MAX_STEPS = 5_000_000  # one design's run (about 0.6 GB of trajectory); beyond, a typo


def check_run(scenario: Scenario, top: Reader, sim: Reader) -> None:
    """Run length against the road, memory, and integrator stability, at every speed."""
    for speed in scenario.speeds:
        _check_speed(scenario.at_speed(speed), top, sim)


def _check_speed(scenario: Scenario, top: Reader, sim: Reader) -> None:
    dt = scenario.simulation.timestep_s
    road_time = scenario.road.length_m / scenario.speed_mps
    if (
        scenario.simulation.duration_s is not None
        and scenario.simulation.duration_s > road_time + 1e-9
    ):
        raise sim.error(
            "duration",
            f"{scenario.simulation.duration_s:g} s is longer than the road "
            f"({scenario.road.length_m:g} m at {scenario.speed_mps:g} m/s = {road_time:.4g} s)",
        )
    if scenario.nstep < 3:
        raise top.error(
            "road",
            f"road is {scenario.road.length_m:g} m: fewer than 3 samples at this speed "
            "and timestep",
        )
    if scenario.nstep > MAX_STEPS:
        raise sim.error("timestep", f"{scenario.nstep} steps per run exceed the limit {MAX_STEPS}")
    limit = max_stable_timestep(scenario)
    if limit == 0.0:
        raise top.error("vehicle", "a rate beyond any number: no timestep is stable")
    if dt >= limit:
        raise sim.error(
            "timestep",
            f"{dt:g} s is too large to be stable with {scenario.simulation.integrator} "
            f"(limit {limit:.3g} s for the stiffest design)",
        )


def max_stable_timestep(scenario: Scenario) -> float:
    """Largest timestep (s) at which the integrator stays stable over the design space.

    Uses the kind's linear model at every corner of the design bounds. MuJoCo's
    ``euler``/``implicit*`` integrators treat joint damping implicitly, so the
    limit is the symplectic-Euler bound 2/omega_max on the undamped
    frequencies; ``rk4`` is explicit in everything: |lambda|_max dt < 2.78. A corner
    with nonlinear components is taken at its stiffest: its damper's steepest slope
    as the damping, its stiffer stop's rate added to the spring.
    """
    corners = [{}]
    for g in scenario.design:
        corners = [{**c, g.name: v} for c in corners for v in {g.low, g.high}]
    kind = scenario.kind
    dampers = [n for n, p in kind.parameters.items() if p.unit == "N.s/m"]
    limit = math.inf
    for corner in corners:
        p = scenario.parameters(corner)
        for place, chosen in kind.fitted():
            fitted = Fitted(chosen, corner_values(place, p))
            p[place.cs] = fitted.max_damping()
            p[place.ks] = p[place.ks] + fitted.stop_rate()
        explicit = scenario.simulation.integrator == "rk4"
        a, _ = kind.matrices(p if explicit else {**p, **dict.fromkeys(dampers, 0.0)})
        if not np.all(np.isfinite(a)):
            return 0.0  # rates beyond any number: no timestep is stable
        rate = float(np.max(np.abs(np.linalg.eigvals(a))))
        limit = min(limit, (2.78 if explicit else 2.0) / rate)
    return limit
