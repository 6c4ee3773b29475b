"""Objective constraints: the single objective's static penalty."""

from __future__ import annotations

import numpy as np

from suspga.ride.objectives import PENALTY, Constraint, ObjectiveSpec, objective


def test_constraints_add_the_static_penalty_by_definition():
    metrics = {
        "wk_rms_body_accel": np.array([1.0, 2.0, 3.0]),
        "airborne_time_s": np.array([0.01, 0.06, 0.05]),
        "min_tire_load_ratio": np.array([0.2, 0.0, 0.05]),
    }
    spec = ObjectiveSpec(
        kind="metric",
        metric="wk_rms_body_accel",
        constraints=(
            Constraint("airborne_time_s", high=0.05),
            Constraint("min_tire_load_ratio", low=0.1),
        ),
    )
    expected = np.array([1.0, 2.0 + PENALTY * (0.2 + 1.0), 3.0 + PENALTY * 0.5])
    np.testing.assert_allclose(objective(metrics, spec), expected, rtol=1e-12)
