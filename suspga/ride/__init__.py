"""Ride: from time histories to numbers (pure numpy/scipy).

- :mod:`~suspga.ride.comfort`: the ISO 2631-1 Wk weighting;
- :mod:`~suspga.ride.statistics`: r.m.s., peaks, Wk r.m.s./VDV/crest factor, shared
  by every vehicle kind's metrics;
- :mod:`~suspga.ride.objectives`: scalar objectives (the report's penalised one,
  one metric, a weighted sum) built from a kind's metrics.
"""
