"""Simulation: designs in, time histories and metrics out (the only MuJoCo code).

- :mod:`~suspga.sim.model`: the one model builder and the named parameter writes;
- :mod:`~suspga.sim.equilibrium`: each design's static equilibrium, where its run starts;
- :mod:`~suspga.sim.rollout`: batched, threaded ``mujoco.rollout`` over a road;
- :mod:`~suspga.sim.evaluation`: designs -> rollouts -> the kind's metrics -> objective;
- :mod:`~suspga.sim.executors`: where a population is evaluated (local threads, Dask).
"""
