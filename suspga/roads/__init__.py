"""Roads: what the tyres roll over, before any vehicle is involved (pure numpy/scipy).

- :mod:`~suspga.roads.profile`: analytic and sampled roads, and their replay on the
  simulation's time grid (``RoadInput``), with an enveloping tyre;
- :mod:`~suspga.roads.files`: measured profiles from two-column text or UMTRI ERD files;
- :mod:`~suspga.roads.iso8608`: seeded synthetic roads of an ISO 8608 class;
- :mod:`~suspga.roads.iri`: the International Roughness Index (ASTM E1926).
"""
