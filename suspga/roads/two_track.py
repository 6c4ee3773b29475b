"""Two-track roads: the left and right wheel paths of a four-wheeled vehicle
(pure numpy/scipy).

A :class:`TwoTrackRoad` holds one road per wheel path. Road profilers record both
paths (an ERD file with two channels, a text file with a column per path); synthetic
pairs come from :func:`~suspga.roads.iso8608.synthesize_pair` with the isotropic
coherence model. A vehicle with one track (the quarter and half cars) drives its
centreline, the mean of the two paths: what an axle whose two wheels are lumped feels.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from suspga.roads import iso8608
from suspga.roads.profile import Profile, ProfileRoad, Road

TRACKS = ("left", "right")


@dataclass(frozen=True)
class FlatRoad:
    """A level road of a given length (the other path of a one-sided event)."""

    length_m: float
    source: str = "flat"

    @property
    def sampling_m(self) -> float:
        return 0.05

    @property
    def finest_m(self) -> float:
        return self.length_m

    def elevation(self, x_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        x = np.asarray(x_m, dtype=float)
        return np.zeros_like(x), np.zeros_like(x)

    def at(self, x_m: float) -> tuple[float, float]:
        return 0.0, 0.0

    def kinks_m(self) -> np.ndarray:
        return np.zeros(0)


def _sampling(road: Road) -> float:
    if isinstance(road, ProfileRoad):
        return road.profile.spacing_m
    return float(road.sampling_m)


@dataclass(frozen=True)
class TwoTrackRoad:
    """A road with a left and a right wheel path.

    Attributes:
        left, right: the two paths' roads (distance from the same start line).
        track_width_m: the lateral spacing the synthesis used, m; None for measured
            paths.
        coherence: the coherence model of a synthesised pair (``isotropic``,
            ``identical``, ``independent``), or ``measured``.
        source: where the paths come from.
    """

    left: Road
    right: Road
    track_width_m: float | None = None
    coherence: str = "measured"
    source: str = ""

    @property
    def length_m(self) -> float:
        return min(self.left.length_m, self.right.length_m)

    def track(self, side: str) -> Road:
        """One wheel path, ``left`` or ``right``."""
        if side not in TRACKS:
            raise ValueError(f"no track {side!r} (left or right)")
        return self.left if side == "left" else self.right

    def elevation(self, x_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The centreline: elevation (m) and slope (-), the mean of the two paths."""
        zl, sl = self.left.elevation(x_m)
        zr, sr = self.right.elevation(x_m)
        return 0.5 * (zl + zr), 0.5 * (sl + sr)

    @property
    def sampling_m(self) -> float:
        """Spacing that samples both paths as profiles, m."""
        return min(_sampling(self.left), _sampling(self.right))

    @property
    def finest_m(self) -> float:
        return min(getattr(t, "finest_m", _sampling(t) * 100.0) for t in (self.left, self.right))

    @property
    def needs_envelope(self) -> bool:
        return any(getattr(t, "needs_envelope", False) for t in (self.left, self.right))


def track_of(road: Road, side: str | None) -> Road:
    """The road under one wheel path: a two-track road's ``side``, any other road
    itself (both paths alike); ``side`` None: the road as it is (its centreline)."""
    if side is None or not isinstance(road, TwoTrackRoad):
        return road
    return road.track(side)


COHERENCE_BANDS = (0.02, 0.04, 0.08, 0.16, 0.32, 0.64, 1.28)  # octave band edges, cycle/m


@dataclass(frozen=True)
class Coherence:
    """Two paths' coherence, estimated and (for a synthesised pair) modelled.

    Attributes:
        n: (m,) spatial frequencies of the estimate, cycle/m.
        estimate: (m,) Welch magnitude-squared coherence gamma^2 (-).
        model: (m,) the synthesis model's rho^2, or None for measured paths.
        bands: (k, 2) octave band edges, cycle/m.
        band_estimate, band_model: (k,) their band means (model: None if none).
    """

    n: np.ndarray
    estimate: np.ndarray
    model: np.ndarray | None
    bands: np.ndarray
    band_estimate: np.ndarray
    band_model: np.ndarray | None


def coherence(road: TwoTrackRoad, left: Profile, right: Profile) -> Coherence:
    """The coherence of a two-track road's paths (sampled as ``left``, ``right``; the
    right one is read on the left one's grid), in octave bands; Welch segments of at
    most 50 m, eight at least."""
    x = left.distance_m[left.distance_m <= right.distance_m[-1]]
    left = Profile(x, left.elevation_m[: len(x)])
    right = Profile(x, np.interp(x, right.distance_m, right.elevation_m))
    segment = min(50.0, left.length_m / 8.0)
    n, est = iso8608.estimate_coherence(left, right, segment_m=segment)
    model = None
    if road.coherence == "isotropic" and road.track_width_m is not None:
        model = iso8608.isotropic_coherence(n, road.track_width_m) ** 2
    elif road.coherence in ("identical", "independent"):
        model = np.full_like(n, 1.0 if road.coherence == "identical" else 0.0)
    edges = np.array(COHERENCE_BANDS)
    bands = np.column_stack([edges[:-1], edges[1:]])
    keep = [(n >= lo) & (n < hi) for lo, hi in bands]
    usable = [k for k, m in enumerate(keep) if m.any()]
    bands = bands[usable]
    band_est = np.array([est[keep[k]].mean() for k in usable])
    band_model = None if model is None else np.array([model[keep[k]].mean() for k in usable])
    return Coherence(n, est, model, bands, band_est, band_model)
