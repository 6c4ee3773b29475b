"""Independent references the simulated numbers and the optimisers are held to.

- :mod:`~suspga.reference.nonlinear`: the nonlinear components' equations written by
  hand and integrated by scipy with events at every kink (the MuJoCo models' check);
- :mod:`~suspga.reference.landscape`: the ground truth of a two-gene problem, a grid
  polished to its optimum (the optimisers' check, and ``suspga landscape``).

The exact linear solution of each kind (matrix exponential of its state-space model)
lives with the kind, in ``suspga.vehicles.<kind>``.
"""
