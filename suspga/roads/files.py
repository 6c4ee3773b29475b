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
import warnings
from collections.abc import Iterator
from pathlib import Path

import numpy as np

from suspga.errors import InputError
from suspga.roads.profile import UNITS_TO_M, Profile

MAX_FILE_BYTES = 512 * 1024 * 1024
MAX_ABS_ELEVATION_M = 1.0e4
_SPLIT = re.compile(r"[,;\t ]+")
_EDGES = re.compile(r"^[,;\t ]+|[,;\t ]+$|\r", re.MULTILINE)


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
    if fmt == "erd" or (fmt == "auto" and _starts_erd(path)):
        text = _read_text(path)
        return _parse_erd(text, str(path), distance_units, elevation_units, channel)
    return _parse_column_file(path, distance_units or "m", elevation_units or "m", channel=channel)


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
    return _parse_column_file(path, distance_units, elevation_units)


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


BLOCK_BYTES = 1024 * 1024  # a column file is read this much at a time


def _open_regular(path: Path) -> tuple[int, str]:
    """The file's size; refuses what is no regular file or too large to be a profile."""
    name = str(path)
    try:
        info = path.stat()
    except (OSError, ValueError) as exc:
        raise InputError(f"cannot read road file ({getattr(exc, 'strerror', None) or exc})",
                         file=name) from None  # fmt: skip
    if not stat.S_ISREG(info.st_mode):  # devices, FIFOs, folders: never read
        raise InputError("not a regular file", file=name)
    if info.st_size > MAX_FILE_BYTES:
        raise InputError(f"file is {info.st_size} bytes, more than {MAX_FILE_BYTES}", file=name)
    return info.st_size, name


def _blocks(path: Path, name: str) -> Iterator[tuple[int, str]]:
    """The file's text in blocks of whole lines: (the first line's number, the text),
    UTF-8 with an optional byte-order mark; binary data is refused."""
    lineno, carry, first = 1, b"", True
    try:
        with path.open("rb") as handle:
            while True:
                block = handle.read(BLOCK_BYTES)
                if first:
                    block = block.removeprefix(b"\xef\xbb\xbf")
                    first = False
                if b"\x00" in block:
                    raise InputError("binary data, not a text profile", file=name)
                data = carry + block
                cut = data.rfind(b"\n") + 1 if block else len(data)
                whole, carry = data[:cut], data[cut:]
                if whole:
                    try:
                        text = whole.decode("utf-8")
                    except UnicodeDecodeError:
                        raise InputError("not UTF-8 text", file=name) from None
                    yield lineno, text
                    lineno += whole.count(b"\n")
                if not block:
                    return
    except OSError as exc:
        raise InputError(f"cannot read road file ({exc.strerror or exc})", file=name) from None


def _count_rows(path: Path, name: str) -> int:
    """An upper bound on the data rows (the file's lines), counted in one pass."""
    lines = 0
    for _, text in _blocks(path, name):
        lines += text.count("\n") + 1
    return lines


def _parse_column_file(
    path: Path, distance_units: str, elevation_units: str, *, channel: int = 1
) -> Profile:
    """A column file read in blocks into two float64 arrays sized once (a first pass
    counts the lines), so that memory stays near the two columns' own size whatever the
    file's; each block is parsed in one vectorised pass, and line by line (for the
    error's line number) only when that pass finds a problem."""
    _, name = _open_regular(path)
    capacity = _count_rows(path, name)
    distance = np.empty(capacity)
    elevation = np.empty(capacity)
    rows = 0
    columns: int | None = None  # fields per data row, from the first one
    for lineno, text in _blocks(path, name):
        if columns is None:
            # header lines before the first numeric row: parse this block line by line
            rows = _parse_lines(text, lineno, name, channel, distance, elevation, rows,
                                elevation_units)  # fmt: skip
            if rows:
                columns = -1  # known from here: the vectorised pass checks the count
            continue
        fast = _parse_block(text, channel, elevation_units)
        if fast is None or (rows and fast[0].size and fast[0][0] <= distance[rows - 1]):
            rows = _parse_lines(text, lineno, name, channel, distance, elevation, rows,
                                elevation_units)  # fmt: skip
            continue
        d, e = fast
        distance[rows : rows + d.size] = d
        elevation[rows : rows + d.size] = e
        rows += d.size
    if rows < 2:
        raise InputError(f"needs at least two samples, found {rows}", file=name)
    distance, elevation = distance[:rows], elevation[:rows]
    distance *= UNITS_TO_M[distance_units]
    elevation *= UNITS_TO_M[elevation_units]
    return Profile(distance_m=distance, elevation_m=elevation)


def _parse_block(
    text: str, channel: int, elevation_units: str
) -> tuple[np.ndarray, np.ndarray] | None:
    """A block of data rows in one pass: (distance, elevation) in file units, or None
    when any row is unusual (a comment, another column count, a bad or falling value),
    for the line-by-line pass to name it."""
    if "#" in text:
        return None
    # one space between fields, none at a line's ends, blank lines gone: every row then
    # has width - 1 spaces, counted in bytes without a Python object per field
    normal = text.encode("ascii", "replace")
    if any(c in normal for c in (b",", b";", b"\t", b"\r", b"  ", b"\n ", b" \n", b"\n\n")):
        normal = _SPLIT.sub(" ", _EDGES.sub("", text)).encode("ascii", "replace")
        normal = re.sub(rb"\n+", b"\n", normal)
    normal = normal.strip(b"\n ")
    if not normal:
        return None
    raw = np.frombuffer(normal, dtype=np.uint8)
    ends = np.flatnonzero(raw == 10)
    spaces = np.cumsum(raw == 32, dtype=np.int32)
    per_line = np.diff(spaces[ends], prepend=0, append=spaces[-1])
    width = int(per_line[0]) + 1
    if np.any(per_line != width - 1):
        return None
    del raw, spaces
    with warnings.catch_warnings():  # a bad token ends the parse early: counted below
        warnings.simplefilter("ignore")
        values = np.fromstring(normal.replace(b"\n", b" "), sep=" ")
    if values.size != (ends.size + 1) * width:
        return None
    table = values.reshape(-1, width)
    if table.shape[1] < 1 + channel:
        return None
    d, e = table[:, 0].copy(), table[:, channel].copy()
    if not (np.isfinite(d).all() and np.isfinite(e).all()):
        return None
    if np.max(np.abs(e)) * UNITS_TO_M[elevation_units] > MAX_ABS_ELEVATION_M:
        return None
    if d.size > 1 and np.any(np.diff(d) <= 0):
        return None
    return d, e


def _parse_lines(
    text: str,
    lineno: int,
    name: str,
    channel: int,
    distance: np.ndarray,
    elevation: np.ndarray,
    rows: int,
    elevation_units: str,
) -> int:
    """Parses a block line by line into the arrays from row ``rows``; returns the rows
    now held. Header lines are skipped before the first numeric row."""
    for number, line in enumerate(text.splitlines(), start=lineno):
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            continue
        values = _numbers([f for f in _SPLIT.split(stripped) if f])
        if values is None:
            if not rows:  # header lines before the data
                continue
            raise InputError(
                f"non-numeric value in {stripped[:40]!r}", file=name, key=f"line {number}"
            )
        if len(values) < 1 + channel:
            wanted = (
                "two columns (distance, elevation)"
                if channel == 1
                else (f"{1 + channel} columns (distance and {channel} elevations)")
            )
            raise InputError(f"expected {wanted}", file=name, key=f"line {number}")
        dist, elev = values[0], values[channel]
        if not (math.isfinite(dist) and math.isfinite(elev)):
            raise InputError("non-finite value (NaN or inf)", file=name, key=f"line {number}")
        if abs(elev * UNITS_TO_M[elevation_units]) > MAX_ABS_ELEVATION_M:
            raise InputError(
                f"elevation {elev!r} is beyond {MAX_ABS_ELEVATION_M:g} m",
                file=name,
                key=f"line {number}",
            )
        if rows and dist <= distance[rows - 1]:
            raise InputError(
                f"distance {dist!r} does not increase (previous {distance[rows - 1]!r})",
                file=name,
                key=f"line {number}",
            )
        distance[rows], elevation[rows] = dist, elev
        rows += 1
    return rows


def _starts_erd(path: Path) -> bool:
    """Line 1 says ERD (the first bytes are enough to tell)."""
    _open_regular(path)
    try:
        with path.open("rb") as handle:
            head = handle.read(64)
    except OSError as exc:
        raise InputError(f"cannot read road file ({exc.strerror or exc})", file=str(path)) from None
    return head.removeprefix(b"\xef\xbb\xbf").lstrip().startswith(ERD_MAGIC.encode())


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
