"""Passive studies are left alone by the controlled path: the shipped passive studies,
cut short, give the same designs, counts and metrics to the bit as the record written
before controllers came in (``tests/sim/passive_runs.py``), on the floating-point path
``make test`` pins (the Makefile's ``PINNED_FP``)."""

from __future__ import annotations

import json

import pytest

from tests.sim.passive_runs import RECORD, SCENARIOS, run

RECORDED = json.loads(RECORD.read_text())


@pytest.mark.parametrize("name", SCENARIOS)
def test_a_shipped_passive_study_gives_its_recorded_result_to_the_bit(name):
    got, want = run(name), RECORDED[name]
    for key in want:
        assert got[key] == want[key], (name, key, "run as make test runs it (PINNED_FP)")
    assert got == want
