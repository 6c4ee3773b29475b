"""International Roughness Index (ASTM E1926; Sayers 1995), vectorised.

The Golden Car (per unit sprung mass: k1 = kt/ms = 653 s^-2, k2 = ks/ms = 63.3 s^-2,
c = cs/ms = 6.0 s^-1, mu = mu/ms = 0.15) runs at 80 km/h over the profile's slope,
smoothed by a 250 mm moving average. Its states are discretised exactly per
sample, S = expm(A dx / v), P = A^-1 (S - I) B, and start at the average slope of
the first 11 m. IRI is the mean |Z1 - Z3| (the relative slope) in m/km.

Because the start state is the steady state for a constant slope Y0, the
response equals that of the slope minus Y0 from rest; the recursion therefore
runs as one ``scipy.signal.sosfilt`` call instead of a Python loop.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
from scipy import linalg, signal

from suspga.roads.profile import Profile, samples_within

K1, K2, C, MU = 653.0, 63.3, 6.0, 0.15
SPEED_MPS = 80.0 / 3.6
BASE_LENGTH_M = 0.25
INIT_LENGTH_M = 11.0
IN_PER_MI_PER_M_PER_KM = 63.36


@dataclass(frozen=True)
class IriSegment:
    """IRI of one stretch [start_m, end_m), stations in the profile's own chainage, m."""

    start_m: float
    end_m: float
    iri_m_per_km: float


@dataclass(frozen=True)
class IriResult:
    """IRI of a profile, whole and per segment.

    Attributes:
        iri_m_per_km: the whole profile, m/km.
        segments: per segment (empty unless asked for).
    """

    iri_m_per_km: float
    segments: tuple[IriSegment, ...] = ()

    @property
    def iri_in_per_mi(self) -> float:
        return self.iri_m_per_km * IN_PER_MI_PER_M_PER_KM


def golden_car() -> tuple[np.ndarray, np.ndarray]:
    """Continuous Golden Car: A (4, 4), B (4,) for states [zs, zs', zu, zu'], input y."""
    a = np.array(
        [
            [0.0, 1.0, 0.0, 0.0],
            [-K2, -C, K2, C],
            [0.0, 0.0, 0.0, 1.0],
            [K2 / MU, C / MU, -(K1 + K2) / MU, -C / MU],
        ]
    )
    b = np.array([0.0, 0.0, 0.0, K1 / MU])
    return a, b


def transition(dx_m: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact per-sample transition S (4, 4) and input vector P (4,) for spacing dx_m."""
    a, b = golden_car()
    s = linalg.expm(a * dx_m / SPEED_MPS)
    p = np.linalg.solve(a, (s - np.eye(4)) @ b)
    return s, p


def _golden_filter(dx_m: float) -> np.ndarray:
    """The Golden Car's relative-slope response as second-order sections, per sample of
    smoothed slope at spacing dx_m: output after each update, Z1 - Z3 = c (S x + P u)."""
    s, p = transition(dx_m)
    c = np.array([1.0, 0.0, -1.0, 0.0])
    z, poles, gain = signal.ss2zpk(s, p[:, None], (c @ s)[None, :], np.array([[c @ p]]))
    return signal.zpk2sos(z, poles, gain)


def _slope_setup(elevation_m: np.ndarray, dx_m: float) -> tuple[int, float]:
    """The smoothing base k (samples in 250 mm) and the start slope Y0 (first 11 m)."""
    k = max(1, round(BASE_LENGTH_M / dx_m))
    i11 = min(round(INIT_LENGTH_M / dx_m), len(elevation_m) - 1)
    return k, (elevation_m[i11] - elevation_m[0]) / (i11 * dx_m)


def _relative_slopes(elevation_m: np.ndarray, dx_m: float) -> Iterator[tuple[int, np.ndarray]]:
    """The relative slope in chunks of CHUNK samples, (first index, (m,) slopes): the
    filter's state carried from chunk to chunk, so that a long profile needs no array
    beyond its own (the same numbers as one call over the whole profile)."""
    k, y0 = _slope_setup(elevation_m, dx_m)
    sos = _golden_filter(dx_m)
    state = np.zeros((sos.shape[0], 2))
    n = len(elevation_m) - k
    for first in range(0, n, CHUNK):
        last = min(first + CHUNK, n)
        slope = elevation_m[first + k : last + k] - elevation_m[first:last]
        slope /= k * dx_m
        slope -= y0
        out, state = signal.sosfilt(sos, slope, zi=state)
        yield first, out


def relative_slope(elevation_m: np.ndarray, dx_m: float) -> np.ndarray:
    """Golden Car relative slope |Z1 - Z3| after each smoothed-slope sample.

    Args:
        elevation_m: (n,) elevations at constant spacing, m.
        dx_m: spacing, m.

    Returns:
        (n - k,) relative slopes, m/m, for the samples k..n-1 (k = 250 mm in samples).
    """
    parts = [out for _, out in _relative_slopes(elevation_m, dx_m)]
    return np.concatenate(parts) if parts else np.empty(0)


def iri(profile: Profile, *, segment_m: float | None = None) -> IriResult:
    """IRI of a profile at constant spacing, whole and optionally per segment.

    Args:
        profile: the profile (resample irregular spacing first, see :func:`resample`).
        segment_m: segment length, m; segments start at the first sample and the
            last one may be shorter. Their stations are in the profile's own
            chainage (a profile starting at 478 m gives 478-578, 578-678, ...), as
            road engineers' tools report them.

    Returns:
        The IRI in m/km.

    Raises:
        ValueError: fewer than 2 smoothed-slope samples, or irregular spacing.
    """
    dx = profile.spacing_m
    if not _constant_spacing(profile.distance_m, dx):
        raise ValueError("IRI needs constant spacing; resample the profile first")
    k, _ = _slope_setup(profile.elevation_m, dx)
    size = len(profile.elevation_m) - k
    if size < 2:
        raise ValueError("profile too short for IRI")
    starts = np.arange(0.0, profile.length_m + 1e-9, segment_m or np.inf)
    ends = np.minimum(starts + (segment_m or np.inf), profile.length_m)
    sums, counts = np.zeros(len(starts)), np.zeros(len(starts), dtype=np.int64)
    total = 0.0
    for first, rs in _relative_slopes(profile.elevation_m, dx):
        np.abs(rs, out=rs)
        total += float(np.sum(rs))
        if segment_m is not None:
            # slope sample j ends at distance (j + k) * dx from the first sample; it
            # belongs to the segment (start, end] that holds it (the first: [0, end])
            at = (np.arange(first, first + rs.size) + k) * dx
            index = np.maximum(np.searchsorted(starts, at, side="left") - 1, 0)
            inside = at <= ends[index]
            sums += np.bincount(index[inside], weights=rs[inside], minlength=len(starts))
            counts += np.bincount(index[inside], minlength=len(starts))
    whole = 1000.0 * total / size
    segments: list[IriSegment] = []
    if segment_m is not None:
        station0 = float(profile.distance_m[0])
        for start, end, part, count in zip(starts, ends, sums, counts, strict=True):
            if end > start and count:
                segments.append(
                    IriSegment(station0 + float(start), station0 + float(end),
                               1000.0 * float(part / count))
                )  # fmt: skip
    return IriResult(iri_m_per_km=whole, segments=tuple(segments))


CHUNK = 1 << 18  # samples filtered and binned at a time: a long profile's memory is its own


def _constant_spacing(distance_m: np.ndarray, dx: float) -> bool:
    """Every step within 1e-6 of ``dx`` (checked in chunks: no copy of a long profile)."""
    for first in range(0, distance_m.size - 1, CHUNK):
        steps = np.diff(distance_m[first : first + CHUNK + 1])
        if np.max(np.abs(steps - dx)) > 1e-6 * dx + 1e-9:
            return False
    return True


def resample(profile: Profile, spacing_m: float | None = None) -> Profile:
    """The profile linearly interpolated onto a constant spacing (default: its median);
    a profile already at that spacing is returned as it is (no copy)."""
    dx = spacing_m or profile.spacing_m
    if _constant_spacing(profile.distance_m, dx):
        return profile
    n = samples_within(profile.length_m, dx)
    x = profile.distance_m[0] + np.arange(n) * dx
    return Profile(distance_m=x, elevation_m=np.interp(x, profile.distance_m, profile.elevation_m))
