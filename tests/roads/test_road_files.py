"""Profile files: two-column text/CSV and UMTRI ERD, and every malformed case."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pytest

from suspga.cli import main
from suspga.errors import InputError
from suspga.roads import files as road_files

ERD = """ERDFILEV2.00
      2,      5,     -1,      1,      5,       0.1520,     -1,
TITLE   Test section 420001: Run 1
SHORTNAMLeft    Right
UNITSNAMin      mm
XUNITS  ft
END
 0.10  2.0
 0.20  4.0
 0.30  6.0
 0.20  8.0
 0.10 10.0
"""


def write(tmp_path: Path, text: str, name: str = "road.erd") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_erd_units_and_spacing_come_from_the_header(tmp_path):
    profile = road_files.read_road_file(write(tmp_path, ERD))
    np.testing.assert_allclose(profile.distance_m, np.arange(5) * 0.152 * 0.3048)
    np.testing.assert_allclose(profile.elevation_m, [0.00254, 0.00508, 0.00762, 0.00508, 0.00254])


def test_erd_channel_selection_and_unit_override(tmp_path):
    path = write(tmp_path, ERD)
    right = road_files.read_road_file(path, channel=2)
    np.testing.assert_allclose(right.elevation_m, [0.002, 0.004, 0.006, 0.008, 0.010])
    metres = road_files.read_road_file(path, channel=2, distance_units="m", elevation_units="m")
    np.testing.assert_allclose(metres.distance_m, np.arange(5) * 0.152)
    np.testing.assert_allclose(metres.elevation_m, [2, 4, 6, 8, 10])


def test_erd_is_detected_whatever_the_extension(tmp_path):
    profile = road_files.read_road_file(write(tmp_path, ERD, "profile.txt"))
    assert len(profile.distance_m) == 5


BAD_FILES = {
    "erd bad format line": (ERD.replace("      2,      5,", "  two, five,"), "line 2"),
    "erd short format line": (
        ERD.replace("     -1,      1,      5,       0.1520,     -1,", ""),
        "line 2",
    ),
    "erd zero spacing": (ERD.replace("0.1520", "0.0"), "spacing"),
    "erd fractional channels": (ERD.replace("      2,      5,", "    2.5,      5,"), "whole"),
    "erd no END": (ERD.replace("END\n", ""), "no END"),
    "erd too few data": (ERD.replace(" 0.10 10.0\n", ""), "promises 5 samples"),
    "erd non-numeric data": (ERD.replace("0.30  6.0", "0.30  six"), "line 10"),
    "erd NaN data": (ERD.replace("0.30  6.0", "0.30  nan"), "non-finite"),
    "erd unknown unit": (ERD.replace("UNITSNAMin      mm", "UNITSNAMcubits  mm"), "cubits"),
    "csv non-numeric": ("0,0\n1,0.1\n2,x\n", "line 3"),
    "csv NaN": ("0,0\n1,nan\n2,0\n", "non-finite"),
    "csv decreasing": ("0,0\n2,0.1\n1,0\n", "does not increase"),
    "csv repeated distance": ("0,0\n1,0.1\n1,0\n", "does not increase"),
    "csv one sample": ("0,0\n", "at least two samples"),
    "csv empty": ("", "at least two samples"),
    "csv header only": ("distance,elevation\n", "at least two samples"),
    "csv gigantic elevation": ("0,0\n1,1e300\n", "beyond"),
    "csv one column": ("0,0\n1\n", "two columns"),
}


@pytest.mark.parametrize("case", sorted(BAD_FILES))
def test_malformed_profile_files(case, tmp_path):
    text, words = BAD_FILES[case]
    path = write(tmp_path, text, "road.erd" if case.startswith("erd") else "road.csv")
    with pytest.raises(InputError) as exc:
        road_files.read_road_file(path)
    assert str(path) in exc.value.message and words in exc.value.message
    # and through the CLI: one line, status 2, nothing on stdout
    out, err = io.StringIO(), io.StringIO()
    assert main(["iri", str(path)], out=out, err=err) == 2
    assert out.getvalue() == "" and err.getvalue().count("\n") == 1
    assert words in err.getvalue()


def test_erd_channel_out_of_range(tmp_path):
    out, err = io.StringIO(), io.StringIO()
    assert main(["iri", str(write(tmp_path, ERD)), "--channel", "3"], out=out, err=err) == 2
    assert "channel 3 does not exist" in err.getvalue()


def test_binary_garbage_and_missing_file(tmp_path):
    garbage = tmp_path / "noise.bin"
    garbage.write_bytes(bytes(range(256)) * 4)
    for path, words in ((garbage, "binary"), (tmp_path / "absent.txt", "cannot read")):
        err = io.StringIO()
        assert main(["iri", str(path)], out=io.StringIO(), err=err) == 2
        assert words in err.getvalue()


def test_profile_too_short_for_iri(tmp_path):
    path = write(tmp_path, "0 0\n0.25 0.001\n", "short.txt")
    err = io.StringIO()
    assert main(["iri", str(path)], out=io.StringIO(), err=err) == 2
    assert "too short" in err.getvalue()


def test_a_long_profile_is_read_and_rated_in_bounded_memory(tmp_path):
    """Reading a long column file and its IRI allocate at most twice the two float64
    columns (traced allocations, numpy's included): the file is read in blocks into
    arrays sized once, and the IRI filters in chunks."""
    import tracemalloc

    from suspga.roads import iri

    rows = 1_500_000
    path = tmp_path / "long.txt"
    rng = np.random.default_rng(2)
    np.savetxt(
        path,
        np.column_stack([np.arange(rows) * 0.1, np.cumsum(rng.normal(0, 1e-4, rows))]),
        fmt=["%.3f", "%.6f"],
    )
    tracemalloc.start()
    try:
        profile = road_files.read_road_file(path)
        result = iri.iri(iri.resample(profile), segment_m=100.0)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert len(profile.distance_m) == rows and profile.distance_m[-1] == (rows - 1) * 0.1
    assert np.isfinite(result.iri_m_per_km) and len(result.segments) == 1500
    assert peak <= 2 * rows * 16, peak / (rows * 16)
