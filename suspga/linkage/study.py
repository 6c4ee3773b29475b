"""Hardpoints as genes: a kinematic design study of one linkage corner.

A study file (YAML) names the corner's hardpoint file, the hardpoint coordinates that
are genes (``tierod_chassis.z: [low, high]``, m), the kinematic targets and windows,
and the GA's settings::

    hardpoints: ../tests/data/suspensions/HMMWV_DoubleWishboneFront.json
    tyre_radius: 0.47                      # m, for the roll centre (optional)
    design:
      tierod_chassis.z: [0.05, 0.11]
    objective:
      targets:                             # ((metric - value) / scale)^2, summed
        bump_steer_deg_per_m: {value: 0.0, scale: 1.0}
      constraints:                         # windows, as a ride objective's
        roll_centre_height_design_m: {min: 0.25, max: 0.40}
    ga: {seed: 1}

Each design is the corner with those coordinates moved, swept in MuJoCo at its design
position (``kinematics.sweep``: the design pose and the two 5 mm either side), and
scored by the ride objectives' machinery (``ride.objectives``: each target a weighted
term, each window a bound with its static penalty, so the GA's edge search sees
them); a design whose linkage cannot reach the sweep's travel fails. The metrics,
:data:`METRICS`, are the sweep's values at the design position.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import numpy as np

from suspga.config.yaml_reader import Reader, safe_load
from suspga.errors import InputError
from suspga.linkage import hardpoints as hp
from suspga.linkage import kinematics
from suspga.optim.problem import DesignSpace
from suspga.ride.objectives import Constraint, ObjectiveSpec, objective

# a study's metrics: the sweep's values at the design position
METRICS = {
    "camber_gain_deg_per_m": "deg/m",
    "bump_steer_deg_per_m": "deg/m",
    "motion_ratio_design": "-",
    "roll_centre_height_design_m": "m",
    "caster_deg": "deg",
    "kingpin_deg": "deg",
}
GROUND = ("roll_centre_height_design_m",)  # need the tyre's radius
MAX_GENE_SPAN_M = 0.2  # a gene may move its coordinate at most this far either way


@dataclass(frozen=True)
class Study:
    """A resolved hardpoint study.

    Attributes:
        name: the study's name.
        source: its file.
        corner: the hardpoints as the file gives them.
        space: the genes (``point.axis``, m) and their bounds.
        spec: the objective: a weighted sum of the targets' squared deviations
            (``<metric>_deviation``) under the windows' bounds.
        targets: metric -> (value, scale).
        tyre_radius_m: for the ground metrics, or None.
        ga: the GA's settings (``config.optimisers.read_ga``).
        pareto: for ``algorithm: nsga2``, the NSGA-II study (``optim.pareto_spec``);
            None for the GA.
    """

    name: str
    source: str
    corner: hp.Hardpoints
    space: DesignSpace
    spec: ObjectiveSpec
    targets: Mapping[str, tuple[float, float]]
    tyre_radius_m: float | None
    ga: Any
    pareto: Any = None


def file_genes(study: Study) -> np.ndarray:
    """(d,) the genes at the file's hardpoints, m."""
    coordinates = _coordinates(study.corner)
    return np.array([coordinates[name] for name in study.space.names])


def metrics_of(corner: hp.Hardpoints, tyre_radius_m: float | None) -> dict[str, float]:
    """The corner's :data:`METRICS` at its design position, in MuJoCo.

    Raises:
        kinematics.Locked: the linkage cannot reach the 5 mm either side.
    """
    k = kinematics.sweep(corner, 0.0, 0.0, 1, tyre_radius_m)
    out = {
        "camber_gain_deg_per_m": k.camber_gain_deg_per_m,
        "bump_steer_deg_per_m": k.bump_steer_deg_per_m,
        "motion_ratio_design": k.motion_ratio_design,
        "caster_deg": float(k.caster_deg[0]),
        "kingpin_deg": float(k.kingpin_deg[0]),
    }
    if tyre_radius_m is not None:
        out["roll_centre_height_design_m"] = float(k.roll_centre_height_design_m)
    return out


class Evaluator:
    """A study's designs -> metrics and objective (what ``CachedObjective`` calls),
    one MuJoCo sweep each."""

    def __init__(self, study: Study):
        self.study = study

    def evaluate(self, designs: Sequence[Mapping[str, float]]) -> SimpleNamespace:
        """(``metrics``: name -> (n,), ``objective`` included; ``failure``: per
        design None or why it has no metrics)."""
        rows, failure = [], []
        names = [*self.names(), *(f"{m}_deviation" for m in self.study.targets)]
        for design in designs:
            try:
                row = metrics_of(self.study.corner.moved(design), self.study.tyre_radius_m)
                failure.append(None)
            except kinematics.Locked as exc:
                row = {}
                failure.append(str(exc))
            for metric, (value, scale) in self.study.targets.items():
                row[f"{metric}_deviation"] = ((row.get(metric, np.nan) - value) / scale) ** 2
            rows.append([row.get(n, np.nan) for n in names])
        table = np.array(rows, dtype=float).reshape(len(designs), len(names))
        metrics = {n: table[:, j] for j, n in enumerate(names)}
        metrics["objective"] = objective(metrics, self.study.spec)
        return SimpleNamespace(metrics=metrics, failure=tuple(failure))

    def names(self) -> list[str]:
        """The metrics a design has."""
        ground = self.study.tyre_radius_m is not None
        return [m for m in METRICS if ground or m not in GROUND]


TOP_KEYS = {"name", "hardpoints", "tyre_radius", "design", "objective", "ga", "algorithm",
            "objectives", "constraints", "nsga2"}  # fmt: skip


def load(path: str | Path) -> Study:
    """A study file, checked: every problem one :class:`InputError` naming the file
    and key. ``algorithm: nsga2`` takes ``objectives`` (two or more metrics, a target's
    ``<metric>_deviation`` among them), ``constraints`` (windows) and ``nsga2`` as a
    scenario's NSGA-II study does; targets are then optional."""
    from suspga.config.optimisers import ALGORITHMS, read_ga, read_pareto

    path = Path(path)
    source = str(path)
    try:
        data = safe_load(path.read_text())
    except OSError as exc:
        raise InputError(f"cannot read ({exc.strerror or exc})", file=source) from None
    r = Reader(data, source, "", TOP_KEYS)
    corner = hp.load(path.parent / r.string("hardpoints"))
    radius = corner.tyre_radius_m
    if r.has("tyre_radius"):
        radius = hp.check_tyre_radius(r.raw("tyre_radius"), source, "tyre_radius")
    space = _genes(r.raw("design"), source, corner)
    objective_r = Reader(r.raw("objective", {}), source, "objective", {"targets", "constraints"})
    available = {m for m in METRICS if radius is not None or m not in GROUND}
    targets = _targets(objective_r.raw("targets", {}), source, available)
    constraints = _windows(objective_r.raw("constraints", {}), source, available)
    pareto = None
    if r.choice("algorithm", ALGORITHMS, "ga") == "nsga2":
        metrics = (*sorted(available), *(f"{m}_deviation" for m in targets))
        pareto = read_pareto(r, source, SimpleNamespace(name="hardpoint study", metrics=metrics))
    elif not targets:
        raise InputError("needs at least one target", file=source, key="objective.targets")
    if targets:
        spec = ObjectiveSpec(kind="weighted", weights={f"{m}_deviation": 1.0 for m in targets},
                             constraints=constraints)  # fmt: skip
    else:
        spec = ObjectiveSpec(kind="metric", metric=pareto.objectives[0], constraints=constraints)
    ga = read_ga(r.raw("ga", {}), source, space.dim)
    name = r.string("name", path.stem)
    return Study(name, source, corner, space, spec, targets, radius, ga, pareto)


def _genes(raw: Any, source: str, corner: hp.Hardpoints) -> DesignSpace:
    r = Reader(raw if raw is not None else {}, source, "design", set(_coordinates(corner)))
    names, low, high = [], [], []
    for name, bounds in r.data.items():
        key = r.sub(name)
        if not (isinstance(bounds, list) and len(bounds) == 2):
            raise InputError("must be [low, high] in m", file=source, key=key)
        lo, hi = (Reader({"v": b}, source, key, {"v"}).number("v") for b in bounds)
        at = _coordinates(corner)[name]
        if not lo < hi:
            raise InputError(f"low {lo:g} must be below high {hi:g}", file=source, key=key)
        if lo < at - MAX_GENE_SPAN_M or hi > at + MAX_GENE_SPAN_M:
            raise InputError(
                f"must stay within {MAX_GENE_SPAN_M:g} m of the file's {at:g}", file=source, key=key
            )
        names.append(name)
        low.append(lo)
        high.append(hi)
    if not names:
        raise InputError("needs at least one hardpoint coordinate as a gene", file=source,
                         key="design")  # fmt: skip
    return DesignSpace(tuple(names), np.array(low), np.array(high))


def _coordinates(corner: hp.Hardpoints) -> dict[str, float]:
    """Every hardpoint coordinate a gene may be: ``point.axis`` -> its value (m)."""
    return {
        f"{name}.{axis}": float(v[i])
        for name, v in corner.points.items()
        for i, axis in enumerate("xyz")
    }


def _targets(raw: Any, source: str, available: set[str]) -> dict[str, tuple[float, float]]:
    r = Reader(raw, source, "objective.targets", available)
    out = {}
    for metric in r.data:
        t = Reader(r.data[metric], source, r.sub(metric), {"value", "scale"})
        out[metric] = (t.number("value"), t.number("scale", 1.0, positive=True))
    return out


def _windows(raw: Any, source: str, available: set[str]) -> tuple[Constraint, ...]:
    r = Reader(raw, source, "objective.constraints", available)
    out = []
    for metric in r.data:
        w = Reader(r.data[metric], source, r.sub(metric), {"min", "max"})
        low = w.number("min") if w.has("min") else None
        high = w.number("max") if w.has("max") else None
        if low is None and high is None:
            raise w.error("max", "give min, max or both")
        if low is not None and high is not None and not low < high:
            raise w.error("max", f"must be above min {low:g}")
        out.append(Constraint(metric, low=low, high=high))
    return tuple(out)


@dataclass(frozen=True)
class StudyResult:
    """A hardpoint study's outcome.

    Attributes:
        design: gene -> value (m), the best design.
        metrics: its metrics (and objective).
        result: the GA's result (``optim.driver.GAResult``).
    """

    design: dict[str, float]
    metrics: dict[str, float]
    result: Any


def problem_of(study: Study) -> Any:
    """The study as the optimisers' cached, counted problem (``CachedObjective``, its
    constraint parts for the edge search)."""
    from suspga.optim.problem import CachedObjective
    from suspga.ride.objectives import design_parts

    return CachedObjective(Evaluator(study).evaluate, study.space, parts=design_parts(study.spec))


def met(study: Study, metrics: Mapping[str, float]) -> bool:
    """Whether a design meets the study: every target within its scale, every window."""
    from suspga.ride.objectives import violations

    within = all(metrics[f"{m}_deviation"] <= 1.0 for m in study.targets)
    bounds = violations({k: np.array([v]) for k, v in metrics.items()}, study.spec.constraints, 1)
    return bool(within and np.all(bounds <= 0.0))


def run(study: Study, seed: int | None = None, problem: Any = None) -> StudyResult:
    """The GA on a study, as ``suspga optimize`` runs a scenario's: its settings and
    stop rules, its final polish (edge search included for the windows), one design
    per MuJoCo sweep; the random stream from ``seed`` (None: the study's); ``problem``:
    the study's :func:`problem_of` (to listen to it), else a new one."""
    from suspga.optim.driver import run_ga

    problem = problem_of(study) if problem is None else problem
    params = study.ga.params
    if not params.batch:
        from dataclasses import replace

        params = replace(params, batch=1)
    rng = np.random.default_rng(study.ga.seed if seed is None else seed)
    result = run_ga(problem, params, rng, stop=study.ga.stop)
    _, metrics, _ = problem.lookup(result.best)
    return StudyResult(study.space.design(result.best), dict(metrics), result)


def run_pareto(study: Study, seed: int | None = None, problem: Any = None) -> Any:
    """NSGA-II on a study with ``algorithm: nsga2`` (``optim.pareto.run_nsga2``: the
    front of every feasible design no other dominates); ``seed`` as :func:`run`'s,
    None for the ``nsga2`` section's."""
    from suspga.optim.pareto import run_nsga2

    problem = problem_of(study) if problem is None else problem
    spec = study.pareto
    rng = np.random.default_rng(spec.seed if seed is None else seed)
    return run_nsga2(problem, spec, rng)
