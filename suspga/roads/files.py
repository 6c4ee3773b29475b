"""Reading measured road profiles from files (the I/O edge of :mod:`suspga.roads`).

Two formats:

- column text or CSV: distance and elevation, one sample per line (a profiler's
  file with both wheel paths: distance, left, right; ``channel`` picks the
  elevation column, counted from 1 after the distance). The
  delimiter (comma, semicolon, tab or spaces) is detected; header lines before
  the first numeric row and lines starting with ``#`` are skipped.
- UMTRI's ERD text format: line 1 ``ERDFILEV2.00``; line 2 numbers whose first
  two are the channel count and the samples per channel and whose sixth is the
  sample spacing; keyword lines (``TITLE``, ``UNITSNAM``, ``XUNITS``, ...; the
  keyword is the first 8 characters); ``END``; then the data, one sample of every
  channel per row. The channel and the units come from the file unless given.

Every problem raises :class:`~suspga.errors.InputError` naming the file and the
line.
"""

from __future__ import annotations

import math
import re
import stat
from pathlib import Path

import numpy as np

from suspga.errors import InputError
from suspga.roads.profile import UNITS_TO_M, Profile

MAX_FILE_BYTES = 512 * 1024 * 1024
MAX_ABS_ELEVATION_M = 1.0e4
_SPLIT = re.compile(r"[,;\t ]+")


FORMATS = ("auto", "columns", "erd")
ERD_MAGIC = "ERDFILEV2"
_UNIT_NAMES = {
    "m": "m", "meter": "m", "meters": "m", "metre": "m", "metres": "m",
    "mm": "mm", "millimeter": "mm", "millimeters": "mm",
    "ft": "ft", "feet": "ft", "foot": "ft",
    "in": "in", "inch": "in", "inches": "in",
}  # fmt: skip


def read_road_file(
    path: Path,
    *,
    fmt: str = "auto",
    distance_units: str | None = None,
    elevation_units: str | None = None,
    channel: int = 1,
) -> Profile:
    """Reads a profile file in either format.

    Args:
        path: the file.
        fmt: ``auto`` (ERD if line 1 says so), ``columns`` or ``erd``.
        distance_units: units of distance (``m``, ``mm``, ``ft``, ``in``); default
            metres, or the ERD file's ``XUNITS``.
        elevation_units: units of elevation; default metres, or the ERD channel's unit.
        channel: ERD channel, or elevation column of a text file, to use, counted
            from 1 (a text file's first elevation column is its second column).

    Returns:
        The profile in metres.
    """
    text = _read_text(path)
    if fmt == "erd" or (fmt == "auto" and text.lstrip().startswith(ERD_MAGIC)):
        return _parse_erd(text, str(path), distance_units, elevation_units, channel)
    return _parse_columns(
        text, str(path), distance_units or "m", elevation_units or "m", channel=channel
    )


def read_profile(path: Path, *, distance_units: str = "m", elevation_units: str = "m") -> Profile:
    """Reads a two-column profile file.

    Args:
        path: the file.
        distance_units: units of the first column (``m``, ``mm``, ``ft``, ``in``).
        elevation_units: units of the second column.

    Returns:
        The profile in metres.

    Raises:
        InputError: unreadable file, non-numeric or non-finite values, fewer than two
            samples, distances not strictly increasing, absurd magnitudes.
    """
    return _parse_columns(_read_text(path), str(path), distance_units, elevation_units)


def _read_text(path: Path) -> str:
    name = str(path)
    try:
        info = path.stat()
        if not stat.S_ISREG(info.st_mode):  # devices, FIFOs, folders: never read
            raise InputError("not a regular file", file=name)
        if info.st_size > MAX_FILE_BYTES:
            raise InputError(f"file is {info.st_size} bytes, more than {MAX_FILE_BYTES}", file=name)
        with path.open("rb") as handle:
            raw = handle.read(MAX_FILE_BYTES + 1)
    except OSError as exc:
        raise InputError(f"cannot read road file ({exc.strerror or exc})", file=name) from None
    if b"\x00" in raw:
        raise InputError("binary data, not a text profile", file=name)
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise InputError("not UTF-8 text", file=name) from None


def _parse_columns(
    text: str, name: str, distance_units: str, elevation_units: str, *, channel: int = 1
) -> Profile:
    rows: list[tuple[float, float]] = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            continue
        fields = [f for f in _SPLIT.split(stripped) if f]
        values = _numbers(fields)
        if values is None:
            if not rows:  # header lines before the data
                continue
            raise InputError(
                f"non-numeric value in {stripped[:40]!r}", file=name, key=f"line {lineno}"
            )
        if len(values) < 1 + channel:
            wanted = (
                "two columns (distance, elevation)"
                if channel == 1
                else (f"{1 + channel} columns (distance and {channel} elevations)")
            )
            raise InputError(f"expected {wanted}", file=name, key=f"line {lineno}")
        dist, elev = values[0], values[channel]
        if not (math.isfinite(dist) and math.isfinite(elev)):
            raise InputError("non-finite value (NaN or inf)", file=name, key=f"line {lineno}")
        elev_m = elev * UNITS_TO_M[elevation_units]
        if abs(elev_m) > MAX_ABS_ELEVATION_M:
            raise InputError(
                f"elevation {elev!r} is beyond {MAX_ABS_ELEVATION_M:g} m",
                file=name,
                key=f"line {lineno}",
            )
        if rows and dist <= rows[-1][0]:
            raise InputError(
                f"distance {dist!r} does not increase (previous {rows[-1][0]!r})",
                file=name,
                key=f"line {lineno}",
            )
        rows.append((dist, elev))
    if len(rows) < 2:
        raise InputError(f"needs at least two samples, found {len(rows)}", file=name)
    data = np.asarray(rows, dtype=float)
    return Profile(
        distance_m=data[:, 0] * UNITS_TO_M[distance_units],
        elevation_m=data[:, 1] * UNITS_TO_M[elevation_units],
    )


def _unit(text: str, name: str, key: str) -> str:
    unit = _UNIT_NAMES.get(text.strip().lower())
    if unit is None:
        raise InputError(f"unknown unit {text.strip()!r} (use m, mm, ft or in)", file=name, key=key)
    return unit


def _parse_erd(
    text: str, name: str, distance_units: str | None, elevation_units: str | None, channel: int
) -> Profile:
    lines = text.splitlines()
    if not lines or not lines[0].strip().startswith(ERD_MAGIC):
        raise InputError(f"not an ERD file: line 1 must be {ERD_MAGIC}.00", file=name, key="line 1")
    if len(lines) < 3:
        raise InputError("ERD header needs a format line and END", file=name)
    fields = [f for f in _SPLIT.split(lines[1].strip()) if f]
    values = _numbers(fields)
    if values is None or len(values) < 6:
        raise InputError(
            "ERD format line needs at least 6 numbers (channels, samples, ..., spacing)",
            file=name,
            key="line 2",
        )
    nchan, npts, dx = values[0], values[1], values[5]
    if nchan != int(nchan) or nchan < 1 or npts != int(npts) or npts < 2:
        raise InputError(
            f"ERD channel count {values[0]:g} and sample count {values[1]:g} must be whole, "
            "at least 1 and 2",
            file=name,
            key="line 2",
        )
    nchan, npts = int(nchan), int(npts)
    if not (math.isfinite(dx) and dx > 0):
        raise InputError(f"ERD sample spacing {dx!r} must be positive", file=name, key="line 2")
    if npts > 50_000_000:
        raise InputError(f"ERD sample count {npts} is beyond 50 million", file=name, key="line 2")
    if not 1 <= channel <= nchan:
        raise InputError(
            f"channel {channel} does not exist (the file has {nchan})", file=name, key="channel"
        )
    keywords: dict[str, str] = {}
    end = None
    for i, line in enumerate(lines[2:], start=3):
        if line.strip().upper() == "END":
            end = i
            break
        keywords[line[:8].strip().upper()] = line[8:]
    if end is None:
        raise InputError("ERD header has no END line", file=name)
    x_units = distance_units or (
        _unit(keywords["XUNITS"], name, "XUNITS") if keywords.get("XUNITS", "").strip() else "m"
    )
    if elevation_units is None:
        units = keywords.get("UNITSNAM", "")
        cols = [units[j : j + 8] for j in range(0, len(units), 8)]
        label = cols[channel - 1] if channel - 1 < len(cols) else ""
        elevation_units = _unit(label, name, "UNITSNAM") if label.strip() else "m"
    data: list[float] = []
    for lineno, line in enumerate(lines[end:], start=end + 1):
        stripped = line.strip()
        if not stripped:
            continue
        row = _numbers([f for f in _SPLIT.split(stripped) if f])
        if row is None:
            raise InputError(
                f"non-numeric value in {stripped[:40]!r}", file=name, key=f"line {lineno}"
            )
        if not all(math.isfinite(v) for v in row):
            raise InputError("non-finite value (NaN or inf)", file=name, key=f"line {lineno}")
        data.extend(row)
    if len(data) < nchan * npts:
        raise InputError(
            f"ERD header promises {npts} samples of {nchan} channel(s), "
            f"the data hold {len(data)} numbers",
            file=name,
        )
    table = np.asarray(data[: nchan * npts], dtype=float).reshape(npts, nchan)
    elevation = table[:, channel - 1] * UNITS_TO_M[elevation_units]
    if np.max(np.abs(elevation)) > MAX_ABS_ELEVATION_M:
        raise InputError(f"elevations beyond {MAX_ABS_ELEVATION_M:g} m", file=name)
    return Profile(distance_m=np.arange(npts) * dx * UNITS_TO_M[x_units], elevation_m=elevation)


def _numbers(fields: list[str]) -> list[float] | None:
    try:
        return [float(f) for f in fields]
    except ValueError:
        return None
