"""Every shipped scenario loads, and MuJoCo agrees with its kind's exact reference on
it: the midpoint design over the scenario's first two seconds (a nonlinear one: over
its whole road, against the scipy reference, at every speed)."""

from __future__ import annotations

import dataclasses

import pytest

from suspga import config
from suspga.roads.profile import SineRoad
from suspga.roads.two_track import TwoTrackRoad
from tests.conftest import ROOT, worst_against_exact

SCENARIOS = sorted((ROOT / "scenarios").glob("*.yaml"))


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.name)
def test_shipped_scenario_agrees_with_the_exact_reference(path):
    scen = config.load(path)
    assert scen.genes
    assert (scen.algorithm == "nsga2") == (scen.pareto is not None)
    short = dataclasses.replace(
        scen, simulation=dataclasses.replace(scen.simulation, duration_s=2.0)
    )
    if scen.kind.components:  # its events lie further down its (short) road: all of it
        short = scen
    if scen.kind.linkage:  # exact for small motions: 0.5 mm at 2 Hz (the camber's second
        road = SineRoad(4.0, 0.0005, 16.0)  # order < 0.4 %); on two paths, rolling the body
        if isinstance(scen.road, TwoTrackRoad):
            road = TwoTrackRoad(road, SineRoad(3.0, 0.0003, 16.0))
        short = dataclasses.replace(short, road=road)
    if scen.kind.controls:  # a sampled law: its exact reference between samples
        worst = _worst_against_controlled(short)
    else:
        worst = worst_against_exact(short, [{}])  # {}: every gene at its midpoint
    if not scen.road_envelope_m:
        # a point follower on a sampled road has no converged jerk peak (docs/design.md)
        worst.pop("max_abs_body_jerk", None)
    if scen.kind.linkage:  # second order at design: held sample by sample to the
        worst.pop("max_abs_wheel_lateral_m", None)  # geometric solve instead (its tests)
    bad = {k: v for k, v in worst.items() if v > 0.005}
    assert not bad, f"relative errors above 0.5 %: {bad}"


def _worst_against_controlled(scen) -> dict[str, float]:
    """The midpoint design's errors against ``reference.controlled`` (as
    ``metric_errors`` measures them: shares of time as a fraction of the run, powers
    over the corner's power flow)."""
    import suspga
    from suspga.reference.controlled import metric_errors, scenario_metrics

    [sim] = suspga.simulate(scen, [{}])
    return metric_errors(sim.metrics, scenario_metrics(scen, {}))
