"""The force laws of one design's corner (:class:`Fitted`): damper, spring and stop
forces, the static ride height they settle at, and the affine pieces the MJCF is built
from. The tests and the scipy reference (``suspga.reference.nonlinear``) evaluate the
same laws."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from suspga.vehicles.components.corner import BILINEAR, CornerSpec
from suspga.vehicles.components.curves import DamperCurve, bilinear, stop_curve


@dataclass(frozen=True)
class Fitted:
    """One corner with its components, for one design: the forces as functions
    (numpy), shared by the model writer, the metrics and the reference.

    Attributes:
        spec: the chosen components.
        values: the design's parameters for this corner (prefix removed).
    """

    spec: CornerSpec
    values: Mapping[str, float]

    def damper(self) -> DamperCurve | None:
        """The wheel-frame damper curve, or None for the linear damper."""
        return self._curve

    @cached_property
    def _curve(self) -> DamperCurve | None:
        v = self.values
        if self.spec.damper == "bilinear":
            curve = bilinear(*(v[k] for k in BILINEAR))
        elif self.spec.damper == "table":
            curve = DamperCurve(*(np.array(a, dtype=float) for a in self.spec.table))
        else:
            return None
        return curve.at_wheel(v.get("motion_ratio", 1.0))

    def damper_force(self, velocity_mps: np.ndarray) -> np.ndarray:
        """Damper force (N, + = resisting extension) at suspension velocities."""
        curve = self.damper()
        if curve is None:
            return self.values["cs"] * np.asarray(velocity_mps)
        return curve.force(velocity_mps)

    def spring_force(self, compression_m: np.ndarray) -> np.ndarray:
        """Spring force (N, + = pushing the body up) at compressions from its unloaded
        length."""
        d = np.asarray(compression_m)
        if self.spec.spring == "table":
            return np.where(d > 0.0, stop_curve(self.spec.spring_table).force(d), 0.0)
        f = self.values["ks"] * d
        if self.spec.spring == "progressive":
            f = f + self.values["spring_k2"] * d**2 + self.values["spring_k3"] * d**3
        return f

    def static_compression(self, load_n: float) -> float:
        """The spring's compression (m) under its static load."""
        if self.spec.spring == "table":
            x, f = (np.array(a, dtype=float) for a in self.spec.spring_table)
            if load_n <= f[-1]:
                return float(np.interp(load_n, f, x))
            return float(x[-1] + (load_n - f[-1]) * (x[-1] - x[-2]) / (f[-1] - f[-2]))
        ks = self.values["ks"]
        if self.spec.spring == "linear":
            return load_n / ks
        k2, k3 = self.values["spring_k2"], self.values["spring_k3"]
        roots = np.roots([k3, k2, ks, -load_n] if k3 else [k2, ks, -load_n])
        real = sorted(r.real for r in roots if abs(r.imag) < 1e-9 * abs(r) and r.real > 0)
        if not real:
            raise ValueError("the progressive spring carries no static load")
        return float(real[0])

    def max_damping(self) -> float:
        """The steepest slope of its damper curve, N.s/m (``cs`` when linear)."""
        curve = self.damper()
        if curve is None:
            return self.values["cs"]
        return float(np.max(np.diff(curve.force_n) / np.diff(curve.velocity_mps)))

    def stop_rate(self) -> float:
        """The stiffer engaged stop's rate, N/m (0 without stops; a table's steepest
        slope): what a stop adds to the spring once it touches."""
        rates = []
        for stop in ("bump", "rebound"):
            if not getattr(self.spec, f"{stop}_stop"):
                continue
            table = getattr(self.spec, f"{stop}_table")
            if table is None:
                rates.append(self.values[f"{stop}_stop_stiffness"])
            else:
                c = stop_curve(table)
                rates.append(float(np.max(np.diff(c.force_n) / np.diff(c.velocity_mps))))
        return max(rates, default=0.0)

    def stop_law(self, stop: str, deflection_m: np.ndarray) -> np.ndarray:
        """A fitted stop's force (N, >= 0) at deflections beyond contact (m, >= 0)."""
        table = getattr(self.spec, f"{stop}_table")
        d = np.asarray(deflection_m, dtype=float)
        if table is None:
            return self.values[f"{stop}_stop_stiffness"] * d
        return np.where(d > 0.0, stop_curve(table).force(d), 0.0)

    def stop_force(self, travel_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(bump, rebound) stop forces (N, >= 0, magnitudes) at travels from ride
        height (m, + = extension)."""
        t = np.asarray(travel_m)
        v = self.values
        bump = np.zeros_like(t, dtype=float)
        rebound = np.zeros_like(t, dtype=float)
        if self.spec.bump_stop:
            bump = self.stop_law("bump", np.maximum(-v["bump_stop_clearance"] - t, 0.0))
        if self.spec.rebound_stop:
            rebound = self.stop_law("rebound", np.maximum(t - v["rebound_stop_clearance"], 0.0))
        return bump, rebound

    def spring_rate(self, compression_m: float) -> float:
        """The tabulated spring's rate (N/m) at a compression: its segment's slope."""
        curve = stop_curve(self.spec.spring_table)
        x = curve.velocity_mps
        i = int(np.clip(np.searchsorted(x, compression_m, side="right") - 1, 0, len(x) - 2))
        return float((curve.force_n[i + 1] - curve.force_n[i]) / (x[i + 1] - x[i]))

    def spring_terms(self, ref: float, sign: float) -> list[tuple[float, ...]]:
        """A tabulated spring as clamped affine actuators on its joint: (b0, b1, lo,
        hi) per segment, force ``clip(b0 + b1 q, lo, hi)`` at joint coordinate q, for a
        joint whose unloaded length is at q = ``ref`` and whose extension is ``sign``
        q: the joint force is sign S(d), d = sign (ref - q)."""
        x, f = (np.array(a, dtype=float) for a in self.spec.spring_table)
        # H(u) = -sign S(-sign u), u = q - ref: rising through 0 at the free length,
        # flat beyond it (the spring unseated)
        if sign > 0:
            u, h = np.concatenate([-x[::-1], [1.0]]), np.concatenate([-f[::-1], [0.0]])
        else:
            u, h = np.concatenate([[-1.0], x]), np.concatenate([[0.0], f])
        return [(b0 - b2 * ref, b2, lo, hi) for b0, b2, lo, hi in DamperCurve(u, h).terms()]

    def stop_terms(self, stop: str, ride: float, sign: float) -> list[tuple[float, ...]]:
        """A tabulated stop as clamped affine actuators on its joint: per segment
        (b0, b1, lo, hi), force ``clip(b0 + b1 q, lo, hi)`` at joint coordinate q,
        for a corner whose extension is ``sign`` q and is ``ride`` at ride height."""
        c = self.values[f"{stop}_stop_clearance"]
        curve = stop_curve(getattr(self.spec, f"{stop}_table"))
        if stop == "bump":  # engaged below x = 0, x = e - ride + c; pushes +e
            x, h = -curve.velocity_mps[::-1], -curve.force_n[::-1]
            offset = c - ride
        else:  # engaged above x = 0, x = e - ride - c; pushes -e
            x, h = curve.velocity_mps, curve.force_n
            offset = -c - ride
        out = []
        for b0, b2, lo, hi in DamperCurve(x, h).terms():
            # the force along e is clip(b0 + b2 x); along q it is sign times that
            low, high = sorted((sign * lo, sign * hi))
            out.append((sign * (b0 + b2 * offset), b2, low, high))
        return out
