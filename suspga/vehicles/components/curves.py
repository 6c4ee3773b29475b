"""Piecewise-linear force curves: a damper's force against its velocity (dyno tables,
the bilinear damper with a knee) and a stop's force against its deflection."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

BAND_M = 1e3  # the far edge of a one-sided stop's dead band: never reached
DAMPER_KINDS = ("linear", "bilinear", "table")
SPRING_KINDS = ("linear", "progressive", "table")


@dataclass(frozen=True, eq=False)
class DamperCurve:
    """A damper's force against its velocity, piecewise linear, extended linearly
    beyond its end points.

    Attributes:
        velocity_mps: (n,) strictly increasing velocities with 0 among them, m/s
            (+ = extension).
        force_n: (n,) forces, N, with the sign of the velocity (0 at 0).
    """

    velocity_mps: np.ndarray
    force_n: np.ndarray

    def __eq__(self, other: object) -> bool:
        """Equal samples, bit for bit (arrays compared whole)."""
        if not isinstance(other, DamperCurve):
            return NotImplemented
        return np.array_equal(self.velocity_mps, other.velocity_mps) and np.array_equal(
            self.force_n, other.force_n
        )

    def __hash__(self) -> int:
        return hash((self.velocity_mps.tobytes(), self.force_n.tobytes()))

    def force(self, v: np.ndarray) -> np.ndarray:
        """Force (N) at velocities ``v`` (m/s, any shape)."""
        x, f = self.velocity_mps, self.force_n
        v = np.asarray(v, dtype=float)
        inner = np.interp(v, x, f)
        low = f[0] + (v - x[0]) * (f[1] - f[0]) / (x[1] - x[0])
        high = f[-1] + (v - x[-1]) * (f[-1] - f[-2]) / (x[-1] - x[-2])
        return np.where(v < x[0], low, np.where(v > x[-1], high, inner))

    def at_wheel(self, motion_ratio: float) -> DamperCurve:
        """The curve seen at the wheel for a damper moving ``motion_ratio`` times the
        wheel: v_damper = r v_wheel, F_wheel = r F_damper."""
        if motion_ratio == 1.0:
            return self
        return DamperCurve(self.velocity_mps / motion_ratio, self.force_n * motion_ratio)

    def terms(self) -> list[tuple[float, float, float, float]]:
        """The clamped affine actuators whose sum is the joint force -F(v): per segment
        (b0, b2, lo, hi) with force ``clip(b0 + b2*v, lo, hi)`` and b2 <= 0."""
        x, f = self.velocity_mps, self.force_n
        zero = int(np.flatnonzero(x == 0.0)[0])
        out = []
        for i in range(len(x) - 1):
            slope = (f[i + 1] - f[i]) / (x[i + 1] - x[i])  # >= 0 for a damper
            if i >= zero:  # extension side: 0 below x[i], saturating at x[i+1]
                lo = -np.inf if i == len(x) - 2 else -slope * (x[i + 1] - x[i])
                out.append((slope * x[i], -slope, lo, 0.0))
            else:  # compression side: 0 above x[i+1], saturating below x[i]
                hi = np.inf if i == 0 else slope * (x[i + 1] - x[i])
                out.append((slope * x[i + 1], -slope, 0.0, hi))
        return out


def bilinear(
    bump_low: float, bump_high: float, rebound_low: float, rebound_high: float, knee: float
) -> DamperCurve:
    """The asymmetric two-slope damper: |F| = c_low |v| up to the knee, c_low knee +
    c_high (|v| - knee) beyond, bump (compression) and rebound slopes apart (N.s/m;
    knee in m/s)."""
    v = np.array([-2 * knee, -knee, 0.0, knee, 2 * knee])
    f = np.array(
        [
            -(bump_low + bump_high) * knee,
            -bump_low * knee,
            0.0,
            rebound_low * knee,
            (rebound_low + rebound_high) * knee,
        ]
    )
    return DamperCurve(v, f)


def stop_curve(table: tuple[tuple[float, ...], tuple[float, ...]]) -> DamperCurve:
    """An elastomer stop's table as a curve of its deflection beyond contact (m ->
    N), zero before contact (its first point is (0, 0)), continued with its last
    slope."""
    x, f = (np.array(a, dtype=float) for a in table)
    return DamperCurve(np.concatenate([[-1.0], x]), np.concatenate([[0.0], f]))
