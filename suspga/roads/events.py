"""Road events: a speed hump, a pothole, a kerb, a bump, placed on a flat or a
synthesised road (pure numpy).

Each event is analytic in the distance s from its start, so the road has an exact
elevation and slope everywhere and the kinks of its slope are known (where an
event's edges meet the road): the nonlinear reference integrates up to each of them
(``reference.nonlinear``). Shapes (all lengths and heights in m):

- ``cosine_dip``: -depth (1 - cos(2 pi s / L)) / 2, a pothole with smooth edges;
- ``half_sine``: height sin(pi s / L), a bump;
- ``hump``: a circular arc of chord L and height h (a round speed hump);
- ``flat_top``: a speed table, linear ramps of length ``ramp`` up to a plateau;
- ``pothole``: a flat-bottomed hole of depth d with linear edges of length ``ramp``;
- ``step``: a kerb of height h (a vertical edge: only with ``road.envelope``).
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from suspga.roads.profile import ProfileRoad

SHAPES = ("cosine_dip", "half_sine", "hump", "flat_top", "pothole", "step")


@dataclass(frozen=True)
class Event:
    """One event on the road.

    Attributes:
        shape: one of :data:`SHAPES`.
        start_m: where it starts, m along the road.
        length_m: its length, m (0 for a step).
        height_m: its height, m (a dip's or pothole's depth is negative).
        ramp_m: the edge length of ``flat_top`` and ``pothole``, m.
    """

    shape: str
    start_m: float
    length_m: float
    height_m: float
    ramp_m: float = 0.0

    @property
    def end_m(self) -> float:
        return self.start_m + self.length_m

    def elevation(self, x_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Its elevation (m) and slope (-) at distances ``x_m`` (any shape)."""
        s = np.asarray(x_m, dtype=float) - self.start_m
        length, h = self.length_m, self.height_m
        if self.shape == "step":
            return np.where(s >= 0.0, h, 0.0), np.zeros_like(s)
        inside = (s >= 0.0) & (s <= length)
        u = np.clip(s, 0.0, length)
        if self.shape == "cosine_dip":
            k = 2.0 * np.pi / length
            z = -abs(h) * (1.0 - np.cos(k * u)) / 2.0
            slope = -abs(h) * k * np.sin(k * u) / 2.0
        elif self.shape == "half_sine":
            k = np.pi / length
            z, slope = h * np.sin(k * u), h * k * np.cos(k * u)
        elif self.shape == "hump":
            radius = (length**2 / 4.0 + h**2) / (2.0 * h)
            c = u - length / 2.0
            root = np.sqrt(radius**2 - c**2)
            z, slope = root - (radius - h), -c / root
        else:  # flat_top, pothole: trapezoids
            r = self.ramp_m
            up = np.clip(u / r, 0.0, 1.0)
            down = np.clip((length - u) / r, 0.0, 1.0)
            z = h * np.minimum(up, down)
            slope = np.where(u < r, h / r, np.where(u > length - r, -h / r, 0.0))
        return np.where(inside, z, 0.0), np.where(inside, slope, 0.0)

    def at(self, x_m: float) -> tuple[float, float]:
        """Its elevation (m) and slope (-) at one distance: :meth:`elevation` for a
        scalar, in plain floats (the nonlinear reference calls it per step)."""
        s = x_m - self.start_m
        length, h = self.length_m, self.height_m
        if self.shape == "step":
            return (h if s >= 0.0 else 0.0), 0.0
        if s < 0.0 or s > length:
            return 0.0, 0.0
        if self.shape == "cosine_dip":
            k = 2.0 * math.pi / length
            return -abs(h) * (1.0 - math.cos(k * s)) / 2.0, -abs(h) * k * math.sin(k * s) / 2.0
        if self.shape == "half_sine":
            k = math.pi / length
            return h * math.sin(k * s), h * k * math.cos(k * s)
        if self.shape == "hump":
            radius = (length**2 / 4.0 + h**2) / (2.0 * h)
            c = s - length / 2.0
            root = math.sqrt(radius**2 - c**2)
            return root - (radius - h), -c / root
        r = self.ramp_m
        z = h * min(min(s / r, 1.0), min((length - s) / r, 1.0))
        slope = h / r if s < r else (-h / r if s > length - r else 0.0)
        return z, slope

    def kinks_m(self) -> list[float]:
        """Distances where its slope jumps."""
        if self.shape == "step":
            return [self.start_m]
        if self.shape in ("flat_top", "pothole"):
            r = self.ramp_m
            return [self.start_m, self.start_m + r, self.end_m - r, self.end_m]
        if self.shape == "cosine_dip":
            return []
        return [self.start_m, self.end_m]


@dataclass(frozen=True)
class EventRoad:
    """Events on a flat road or on a sampled one (an ISO 8608 synthesis).

    Attributes:
        length_m: road length, m.
        events: the events, in order along the road, not overlapping.
        background: the road under them, or None for a flat one.
        source: a description.
    """

    length_m: float
    events: tuple[Event, ...]
    background: ProfileRoad | None = None
    source: str = ""

    def elevation(self, x_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Elevation (m) and slope (-) at distances ``x_m`` (any shape)."""
        x = np.asarray(x_m, dtype=float)
        if self.background is None:
            z, slope = np.zeros_like(x), np.zeros_like(x)
        else:
            z, slope = self.background.elevation(x)
        for event in self.events:
            dz, ds = event.elevation(x)
            z, slope = z + dz, slope + ds
        return z, slope

    def at(self, x_m: float) -> tuple[float, float]:
        """Elevation (m) and slope (-) at one distance, in plain floats."""
        z, slope = 0.0, 0.0
        if self.background is not None:
            d, e = self._background_lists
            i = min(max(bisect.bisect_right(d, x_m) - 1, 0), len(d) - 2)
            slope = (e[i + 1] - e[i]) / (d[i + 1] - d[i])
            z = e[i] + (min(max(x_m, d[0]), d[-1]) - d[i]) * slope
        for event in self.events:
            dz, ds = event.at(x_m)
            z, slope = z + dz, slope + ds
        return z, slope

    @cached_property
    def _background_lists(self) -> tuple[list[float], list[float]]:
        p = self.background.profile
        return (p.distance_m - p.distance_m[0]).tolist(), p.elevation_m.tolist()

    def kinks_m(self) -> np.ndarray:
        """Distances where the slope jumps: the events' edges and the background's
        samples."""
        points = [k for e in self.events for k in e.kinks_m()]
        if self.background is not None:
            d = self.background.profile.distance_m
            points += list(d - d[0])
        return np.unique(np.array(points, dtype=float))

    @property
    def finest_m(self) -> float:
        """The shortest feature of its events (a ramp, a length), m: what sampling it
        must resolve."""
        sizes = [e.length_m for e in self.events if e.length_m > 0]
        sizes += [e.ramp_m for e in self.events if e.ramp_m > 0]
        return min(sizes, default=1.0)

    @property
    def sampling_m(self) -> float:
        """Spacing that samples it as a profile, m: finer than its events and its
        background."""
        spacing = min(0.05, self.finest_m / 100.0)
        if self.background is not None:
            spacing = min(spacing, self.background.profile.spacing_m)
        return spacing

    @property
    def needs_envelope(self) -> bool:
        """Whether a point follower would meet a vertical edge (a step)."""
        return any(e.shape == "step" for e in self.events)
