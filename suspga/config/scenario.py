"""The scenario record: a checked, frozen, passive description of one study.

Built only by :mod:`suspga.config.loader` (from YAML); read by everything
downstream. It holds values, never compiled objects: the simulator compiles its
MJCF text (``suspga.sim.model``), so a scenario pickles to any worker.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from suspga.control import ControlSpec
from suspga.control import compose as control
from suspga.optim.driver import STOP_DEFAULTS, StopRules
from suspga.optim.ga import GAParams
from suspga.optim.pareto_spec import ParetoSpec
from suspga.ride.objectives import ObjectiveSpec
from suspga.roads.profile import Road, RoadInput, road_input, samples_within, steps_for
from suspga.roads.two_track import track_of
from suspga.vehicles import KINDS
from suspga.vehicles.base import Kind
from suspga.vehicles.components import CornerSpec, compose

MAX_POPULATION = 100_000
MAX_GENERATIONS = 100_000


@dataclass(frozen=True)
class Gene:
    """A design variable: a model parameter and its bounds (equal bounds pin it).

    Attributes:
        name: parameter name (the kind's ``parameters``).
        low: lower bound, SI units.
        high: upper bound, SI units.
    """

    name: str
    low: float
    high: float

    @property
    def pinned(self) -> bool:
        return self.low == self.high

    @property
    def midpoint(self) -> float:
        return 0.5 * (self.low + self.high)


@dataclass(frozen=True)
class SimulationSpec:
    """How to simulate.

    Attributes:
        timestep_s: MuJoCo timestep, s.
        integrator: ``implicitfast``, ``implicit``, ``euler`` or ``rk4``.
        duration_s: run length, s; ``None`` drives the whole road.
    """

    timestep_s: float = 0.001
    integrator: str = "implicitfast"
    duration_s: float | None = None


@dataclass(frozen=True)
class GASpec:
    """The ``ga:`` section: GA settings, seed and stopping rules.

    Attributes:
        params: operator and population settings.
        seed: seed of the run's random stream.
        stop: stopping rules besides the generation limit.
    """

    params: GAParams = field(default_factory=GAParams)
    seed: int = 0
    stop: StopRules = field(default_factory=lambda: STOP_DEFAULTS["suspga"])


@dataclass(frozen=True)
class Scenario:
    """A resolved, checked scenario.

    Attributes:
        name: scenario name.
        source: the YAML file, or ``"<memory>"``.
        model_path: the MJCF file it was read from.
        vehicle: base parameter values, name -> SI value (``ms``, ``mus``, ``kt``, ``ct``,
            and ``ks``/``cs`` where the vehicle section gives them).
        road: the road.
        speed_mps: vehicle speed, m/s (the first of ``speeds_mps``: the speed of the
            run's logged responses and replay).
        speeds_mps: every speed the study drives the road at, m/s, when it drives
            several (empty: ``speed_mps`` alone; :attr:`speeds` has them all).
        speed_combine: how a design's results at several speeds combine: ``max``
            (its worst: the highest objective, the worst value of each metric) or
            ``mean``.
        simulation: simulation settings.
        design: the genes, in file order.
        objective: the objective.
        body_freq: method for ``body_freq_hz``.
        ga: the GA settings.
        algorithm: ``ga`` (one objective) or ``nsga2`` (a Pareto front).
        pareto: for ``nsga2``, the objectives, constraints and NSGA-II settings.
        road_envelope_m: the tyres' contact length, m, over which they envelop the
            road (``road.envelope``; 0: point followers, as in the report).
        kind_name: the vehicle kind its MJCF declares (``vehicles.KINDS``).
        components: the nonlinear components chosen per corner, (corner prefix,
            :class:`~suspga.vehicles.components.CornerSpec`); empty: a linear car.
        controls: the controlled corners, (corner prefix,
            :class:`~suspga.control.ControlSpec`); empty: passive.
        hardpoints: a linkage corner's hardpoints (``vehicle.hardpoints``,
            ``linkage.hardpoints.Hardpoints``) for a kind that carries one, else None.
        mjcf_xml: the MJCF's text, read once: a pickled scenario (a Dask worker's)
            needs no file.
        raw: the YAML mapping as read.
        base_dir: the folder its relative paths were resolved against (the YAML's).
    """

    name: str
    source: str
    model_path: Path
    vehicle: Mapping[str, float]
    road: Road
    speed_mps: float
    simulation: SimulationSpec
    design: tuple[Gene, ...]
    objective: ObjectiveSpec
    body_freq: str = "spring"
    ga: GASpec = field(default_factory=GASpec)
    algorithm: str = "ga"
    pareto: ParetoSpec | None = None
    road_envelope_m: float = 0.0
    speeds_mps: tuple[float, ...] = ()
    speed_combine: str = "max"
    kind_name: str = "quarter_car"
    components: tuple[tuple[str, CornerSpec], ...] = ()
    controls: tuple[tuple[str, ControlSpec], ...] = ()
    hardpoints: Any = field(default=None, repr=False, compare=False)
    mjcf_xml: str = field(default="", repr=False)
    raw: Mapping[str, Any] = field(default_factory=dict, repr=False, compare=False)
    base_dir: Path = field(default=Path(), repr=False, compare=False)

    @property
    def kind(self) -> Kind:
        """The vehicle kind (its MJCF's declaration, read once when loading), with the
        scenario's nonlinear components (``vehicles.components.compose``)."""
        kind = control.compose(compose(KINDS[self.kind_name], self.components), self.controls)
        return kind if self.hardpoints is None else kind.geometry(kind, self.hardpoints)

    def at_speed(self, speed_mps: float) -> Scenario:
        """The same study driven at one speed only."""
        return replace(self, speed_mps=speed_mps, speeds_mps=())

    @property
    def speeds(self) -> tuple[float, ...]:
        """Every speed driven, m/s (the first is :attr:`speed_mps`)."""
        return self.speeds_mps or (self.speed_mps,)

    @property
    def nstep(self) -> int:
        """Samples per run (t_0 = 0 ... t_{nstep-1})."""
        dt = self.simulation.timestep_s
        if self.simulation.duration_s is not None:
            return samples_within(self.simulation.duration_s, dt)
        return steps_for(self.road.length_m, speed_mps=self.speed_mps, timestep_s=dt)

    @property
    def genes(self) -> tuple[Gene, ...]:
        """The free (not pinned) genes."""
        return tuple(g for g in self.design if not g.pinned)

    def parameters(self, design: Mapping[str, float] | None = None) -> dict[str, float]:
        """Full parameter set of a design: vehicle values, pinned genes, then ``design``."""
        values = dict(self.vehicle)
        values.update({g.name: g.low for g in self.design if g.pinned})
        values.update({g.name: g.midpoint for g in self.genes})
        values.update(design or {})
        return values

    def road_input(self, delay_m: float = 0.0, track: str | None = None) -> RoadInput:
        """The road on the simulation's time grid, for a wheel ``delay_m`` behind the
        front on wheel path ``track`` (``left``/``right``; None: the centreline, the
        mean of a two-track road's paths; a one-track road is both paths)."""
        return road_input(
            track_of(self.road, track),
            speed_mps=self.speed_mps,
            timestep_s=self.simulation.timestep_s,
            nstep=self.nstep,
            delay_m=delay_m,
            envelope_m=self.road_envelope_m,
        )
