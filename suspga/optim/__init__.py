"""Optimisers over the evaluator: the report's GA (GAOT operators), baselines, NSGA-II.

- :mod:`~suspga.optim.operators`: GAOT's float selection, crossover and mutation
  operators as pure array functions;
- :mod:`~suspga.optim.ga`: the ask/tell genetic algorithm built from them;
- :mod:`~suspga.optim.termination`: stopping rules;
- :mod:`~suspga.optim.problem`: the design space and the cached objective;
- :mod:`~suspga.optim.baselines`: local optimiser, random search (and, in the
  benchmarks, CMA-ES and pymoo's GA);
- :mod:`~suspga.optim.polish`: the bound-aware compass search that polishes the GA's best;
- :mod:`~suspga.optim.pareto`: NSGA-II (pymoo) over the same cached problem, its
  settings in :mod:`~suspga.optim.pareto_spec`.

The ground truth they are measured against is :mod:`suspga.reference.landscape`.
"""
