"""Road profiles and their replay on the simulation's time grid (pure numpy).

A road is either analytic (:class:`SineRoad`) or a sampled longitudinal profile
(:class:`ProfileRoad`, from a file or synthesised). Either way the vehicle
sees it as a :class:`RoadInput`: the elevation ``zg`` and its time derivative at
the simulation's sample times, for a vehicle at constant speed. Elevations are
relative to the road at the start of the run (the run starts at static
equilibrium on that point).

A real tyre does not follow the profile at a point: it envelops it over its contact
length. ``road_input(..., envelope_m=L)`` replays the profile averaged under a
triangular weight of base L (two moving averages of L/2; ASTM E1926 smooths with
one 250 mm average before the IRI filter for the same reason). A point follower on
a piecewise-linear profile sees a step in road velocity at every sample, which the
wheel's sub-millisecond mode turns into jerk spikes with no converged peak; the
enveloped input has continuous velocity and acceleration (docs/design.md).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

UNITS_TO_M = {"m": 1.0, "mm": 1e-3, "ft": 0.3048, "in": 0.0254}


@dataclass(frozen=True, eq=False)
class Profile:
    """A sampled longitudinal road profile.

    Attributes:
        distance_m: (n,) strictly increasing distance along the road, m.
        elevation_m: (n,) elevation at each distance, m.
    """

    distance_m: np.ndarray
    elevation_m: np.ndarray

    def __eq__(self, other: object) -> bool:
        """Equal samples, bit for bit (arrays compared whole)."""
        if not isinstance(other, Profile):
            return NotImplemented
        return np.array_equal(self.distance_m, other.distance_m) and np.array_equal(
            self.elevation_m, other.elevation_m
        )

    def __hash__(self) -> int:
        return hash((self.distance_m.tobytes(), self.elevation_m.tobytes()))

    @property
    def length_m(self) -> float:
        return float(self.distance_m[-1] - self.distance_m[0])

    @property
    def spacing_m(self) -> float:
        """Median sample spacing, m."""
        return float(np.median(np.diff(self.distance_m), overwrite_input=True))


@dataclass(frozen=True)
class SineRoad:
    """zg(x) = A sin(2 pi x / wavelength), or A (1 - cos(...)) to start with zero slope.

    Attributes:
        wavelength_m: wavelength, m.
        amplitude_m: amplitude A, m.
        length_m: road length, m.
        start: ``"sin"`` or ``"one_minus_cos"``.
    """

    wavelength_m: float
    amplitude_m: float
    length_m: float
    start: str = "sin"

    @property
    def sampling_m(self) -> float:
        """Spacing that samples it as a profile (wavelength/100, at most 5 cm), m."""
        return min(0.05, self.wavelength_m / 100.0)

    @property
    def finest_m(self) -> float:
        """The shortest length it has (its wavelength), m."""
        return self.wavelength_m

    def elevation(self, x_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Elevation (m) and slope dzg/dx (-) at distances ``x_m`` (any shape)."""
        k = 2.0 * np.pi / self.wavelength_m
        if self.start == "sin":
            return self.amplitude_m * np.sin(k * x_m), self.amplitude_m * k * np.cos(k * x_m)
        return (
            self.amplitude_m * (1.0 - np.cos(k * x_m)),
            self.amplitude_m * k * np.sin(k * x_m),
        )


@dataclass(frozen=True)
class ProfileRoad:
    """A road given as a sampled profile, replayed by linear interpolation.

    Attributes:
        profile: the samples.
        source: where they came from (a file path, or a synthesis description).
    """

    profile: Profile = field(repr=False)
    source: str = ""

    @property
    def length_m(self) -> float:
        return self.profile.length_m

    def elevation(self, x_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Elevation (m) and slope (-) of the piecewise-linear profile at ``x_m``.

        ``x_m`` is measured from the first sample. The slope is the derivative of
        the same interpolant, so the two are consistent.
        """
        d = self.profile.distance_m - self.profile.distance_m[0]
        z = self.profile.elevation_m
        zg = np.interp(x_m, d, z)
        seg = np.clip(np.searchsorted(d, x_m, side="right") - 1, 0, len(d) - 2)
        slope = (z[seg + 1] - z[seg]) / (d[seg + 1] - d[seg])
        return zg, slope


class Road(Protocol):
    """What any road is (:class:`SineRoad`, :class:`ProfileRoad`,
    ``roads.events.EventRoad``): a length and an elevation with its slope."""

    @property
    def length_m(self) -> float: ...

    def elevation(self, x_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]: ...


@dataclass(frozen=True)
class RoadInput:
    """What the tyre sees, at the simulation's sample times.

    Attributes:
        time_s: (nstep,) sample times k*dt, s.
        distance_m: (nstep,) distance travelled, m.
        elevation_m: (nstep,) road elevation zg relative to the start, m.
        velocity_mps: (nstep,) d(zg)/dt, m/s.
        timestep_s: the grid's spacing dt, s.
    """

    time_s: np.ndarray
    distance_m: np.ndarray
    elevation_m: np.ndarray
    velocity_mps: np.ndarray
    timestep_s: float

    @property
    def nstep(self) -> int:
        return len(self.time_s)


def road_input(
    road: Road,
    *,
    speed_mps: float,
    timestep_s: float,
    nstep: int,
    delay_m: float = 0.0,
    envelope_m: float = 0.0,
) -> RoadInput:
    """Replays ``road`` at constant speed on the grid t_k = k*timestep_s, k < nstep.

    Args:
        road: the road.
        speed_mps: vehicle speed, m/s.
        timestep_s: simulation timestep, s.
        nstep: number of samples.
        delay_m: how far behind the leading wheel this wheel runs, m (a half car's
            rear wheel: the wheelbase). It stands on a flat approach at the start's
            elevation until it reaches the start of the road.
        envelope_m: the tyre's contact length L, m; 0 for a point follower. The
            tyre sees :func:`envelope` of the profile, and its contact patch starts
            wholly on the flat approach (its centre L/2 before the road), so the
            input starts from rest with zero velocity and acceleration.

    Returns:
        The road input; elevations relative to the road at x = 0.
    """
    t = np.arange(nstep) * timestep_s
    if envelope_m > 0.0:
        x = speed_mps * t - delay_m - envelope_m / 2.0
        zg, slope = envelope(
            as_profile(road, spacing_m=_fine_spacing(road, envelope_m)), envelope_m, x
        )
        z0 = road.elevation(np.zeros(1))[0][0]
        return RoadInput(
            time_s=t,
            distance_m=x,
            elevation_m=zg - z0,
            velocity_mps=slope * speed_mps,
            timestep_s=timestep_s,
        )
    x = speed_mps * t - delay_m
    on_road = x >= 0.0
    zg, slope = road.elevation(np.maximum(x, 0.0))
    z0, _ = road.elevation(np.zeros(1))
    zg = np.where(on_road, zg, z0[0])
    slope = np.where(on_road, slope, 0.0)
    return RoadInput(
        time_s=t,
        distance_m=x,
        elevation_m=zg - z0[0],
        velocity_mps=slope * speed_mps,
        timestep_s=timestep_s,
    )


ENVELOPE_BLOCK_M = 25.0  # integrals restart every block: rounding stays ~1e-12 m on any road


def envelope(profile: Profile, base_m: float, x_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The piecewise-linear profile averaged under a triangle of base ``base_m``.

    zbar(x) = integral of w(s) z(x + s) ds with w(s) = (h - |s|)/h^2, h = base_m/2,
    computed exactly as (G(x+h) - 2G(x) + G(x-h))/h^2 with G the piecewise-cubic second
    antiderivative of z; the slope is the same second difference of the first
    antiderivative. The road is flat at its end elevations beyond either end.

    Args:
        profile: the samples (distances from the first sample).
        base_m: contact length L, m (> 0).
        x_m: (nstep,) increasing distances from the first sample, m.

    Returns:
        (elevation (nstep,), m; slope (nstep,), -).
    """
    h = base_m / 2.0
    d = profile.distance_m - profile.distance_m[0]
    z = profile.elevation_m
    pad = 2.0 * h + 1.0
    d = np.concatenate([[min(d[0], x_m[0]) - pad], d, [max(d[-1], x_m[-1]) + pad]])
    z = np.concatenate([[z[0]], z, [z[-1]]])
    zbar = np.empty(len(x_m))
    slope = np.empty(len(x_m))
    edges = np.searchsorted(x_m, np.arange(x_m[0], x_m[-1], ENVELOPE_BLOCK_M)[1:])
    for q in np.split(np.arange(len(x_m)), edges):
        if not len(q):
            continue
        x = x_m[q]
        i0 = int(np.searchsorted(d, x[0] - h, side="right")) - 1
        i1 = int(np.searchsorted(d, x[-1] + h, side="left")) + 1
        dl, zl = d[i0 : i1 + 1] - d[i0], z[i0 : i1 + 1] - z[i0]
        step = np.diff(dl)
        s = np.diff(zl) / step
        f_knot = np.concatenate([[0.0], np.cumsum((zl[:-1] + 0.5 * s * step) * step)])
        g_knot = np.concatenate(
            [[0.0], np.cumsum((f_knot[:-1] + (zl[:-1] / 2.0 + s * step / 6.0) * step) * step)]
        )

        # the first (f) and second (g) antiderivatives at x + h, x, x - h: (3, m)
        y = (x - d[i0])[None, :] + np.array([[h], [0.0], [-h]])
        k = np.clip(np.searchsorted(dl, y, side="right") - 1, 0, len(dl) - 2)
        u = y - dl[k]
        f = f_knot[k] + (zl[k] + 0.5 * s[k] * u) * u
        g = g_knot[k] + (f_knot[k] + (zl[k] / 2.0 + s[k] * u / 6.0) * u) * u
        zbar[q] = z[i0] + (g[0] - 2.0 * g[1] + g[2]) / (h * h)
        slope[q] = (f[0] - 2.0 * f[1] + f[2]) / (h * h)
    return zbar, slope


def _fine_spacing(road: Road, envelope_m: float) -> float | None:
    """Sampling of an analytic road before enveloping (a profile keeps its samples)."""
    if isinstance(road, ProfileRoad):
        return None
    return min(envelope_m / 50.0, road.finest_m / 1000.0)


def samples_within(span: float, step: float) -> int:
    """Number of grid points k*step (k = 0, 1, ...) within [0, span], rounding-tolerant.

    The one count used for time grids (a run's steps), profile grids and resampling."""
    return int(np.floor(span / step + 1e-9)) + 1


def steps_for(length_m: float, *, speed_mps: float, timestep_s: float) -> int:
    """Number of samples k*dt that stay on a road of ``length_m`` at ``speed_mps``."""
    return samples_within(length_m / speed_mps, timestep_s)


def as_profile(road: Road, *, spacing_m: float | None = None) -> Profile:
    """The road as a sampled profile (an analytic road at its ``sampling_m``: a sine
    road's wavelength/100, at most 5 cm).

    Args:
        road: the road.
        spacing_m: sample spacing for analytic roads, m.

    Returns:
        The profile; a profile road's own samples, unchanged.
    """
    if isinstance(road, ProfileRoad):
        return road.profile
    dx = spacing_m or road.sampling_m
    x = np.arange(samples_within(road.length_m, dx)) * dx
    return Profile(distance_m=x, elevation_m=road.elevation(x)[0])
