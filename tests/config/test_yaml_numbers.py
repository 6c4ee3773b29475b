"""Numbers as engineers write them: YAML 1.2 floats (1e4, 1.0e-6) are numbers, not the
strings PyYAML's YAML 1.1 makes of them."""

from __future__ import annotations

import pytest

from suspga.config.yaml_reader import safe_load


@pytest.mark.parametrize(
    ("text", "value"),
    [("1e4", 1e4), ("1.0e4", 1e4), ("1.0e-6", 1e-6), ("-2.5E+3", -2500.0), (".5", 0.5),
     ("3", 3), ("1_000.5", 1000.5)],
)  # fmt: skip
def test_exponent_forms_read_as_numbers(text, value):
    got = safe_load(f"x: {text}")["x"]
    assert isinstance(got, int | float) and got == value


@pytest.mark.parametrize("text", ["1e4x", "e4", "1.2.3", "0x1p3"])
def test_other_words_stay_strings(text):
    assert isinstance(safe_load(f"x: {text}")["x"], str)
