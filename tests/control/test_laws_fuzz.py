"""The laws on any state a sensor can give (Hypothesis): a semi-active command stays
within [c_min, c_max] and its force dissipates; an active one stays within its force
limit; every command is finite, also at v_rel = 0 and v_body = 0."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from suspga import control

speeds = st.floats(-5.0, 5.0, allow_nan=False)  # m/s
accelerations = st.floats(-100.0, 100.0, allow_nan=False)  # m/s^2
small = st.floats(-0.2, 0.2, allow_nan=False)  # m
settings_pair = st.tuples(st.floats(0.0, 5e4), st.floats(0.0, 5e4)).map(sorted)


@settings(max_examples=300, deadline=None)
@given(
    law=st.sampled_from(control.LAWS),
    v_body=speeds,
    v_wheel=speeds,
    a_body=accelerations,
    travel=small,
    deflection=small,
    force=st.floats(-1e4, 1e4),
    bounds=settings_pair,
    gains=st.tuples(st.floats(0.0, 2e4), st.floats(0.0, 2e4), st.floats(0.0, 1.0)),
    crossover=st.floats(0.0, 20.0),
    limit=st.floats(1.0, 1e4),
    gain=st.lists(st.floats(-1e6, 1e6), min_size=5, max_size=5),
)
def test_a_command_stays_within_its_element(
    law, v_body, v_wheel, a_body, travel, deflection, force, bounds, gains, crossover, limit, gain
):
    c_min, c_max = bounds
    c_sky, c_ground, alpha = gains
    one = lambda x: np.array([float(x)])  # noqa: E731
    values = {
        "c_min": one(c_min), "c_max": one(c_max), "c_sky": one(c_sky),
        "c_ground": one(c_ground), "alpha": one(alpha), "crossover_hz": one(crossover),
        "force_limit": one(limit), "gain": np.array([gain]),
    }  # fmt: skip
    sensed = control.Sensed(
        v_body=one(v_body), v_wheel=one(v_wheel), a_body=one(a_body), travel=one(travel),
        tire_deflection=one(deflection), actuator_force=one(force),
    )  # fmt: skip
    command = control.command(law, values, sensed)
    assert command.shape == (1,) and np.all(np.isfinite(command))
    if law in control.ACTIVE:
        assert abs(command[0]) <= limit
    else:
        assert c_min <= command[0] <= c_max
        v_rel = one(v_body - v_wheel)
        assert control.force(law, command, v_rel)[0] * v_rel[0] <= 0.0  # it dissipates
