"""The multi-objective study's settings (the scenario's ``objectives``, ``constraints`` and
``nsga2`` sections), apart from the optimiser so that reading a scenario needs no pymoo."""

from __future__ import annotations

from dataclasses import dataclass

from suspga.ride.objectives import Constraint


@dataclass(frozen=True)
class ParetoSpec:
    """The multi-objective study: what to minimise, under which constraints, how.

    Attributes:
        objectives: metric names, all minimised.
        constraints: metric bounds.
        population: NSGA-II population.
        generations: generations (the initial population is generation 0).
        seed: seed of the run's random stream.
        eta_crossover: SBX distribution index.
        eta_mutation: polynomial-mutation distribution index.
        reference: hypervolume reference point, one value per objective (SI units);
            None: 1.1 x the worst feasible value of each objective in generation 0.
    """

    objectives: tuple[str, ...]
    constraints: tuple[Constraint, ...] = ()
    population: int = 40
    generations: int = 25
    seed: int = 0
    eta_crossover: float = 15.0
    eta_mutation: float = 20.0
    reference: tuple[float, ...] | None = None
