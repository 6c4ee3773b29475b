"""ISO 2631-1 frequency weightings: Wk (vertical whole-body vibration) and We
(rotational vibration at the seat: roll, pitch, yaw).

W = Hh * Hl * Ht * Hs with s = j*omega (ISO 2631-1:1997, Annex A, Table A.2):

- Hh, Hl: 2nd-order Butterworth high-pass at f1 = 0.4 Hz, low-pass at f2 = 100 Hz;
- Ht: acceleration-velocity transition (1 + s/w3)/(1 + s/(Q4 w4) + (s/w4)^2);
- Hs: upward step (Wk only).

Wk: f3 = f4 = 12.5 Hz, Q4 = 0.63; Hs with f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz,
Q6 = 0.91. We: f3 = f4 = 1 Hz, Q4 = 0.63, no upward step.

The analogue filter is built as polynomials, then discretised by the bilinear
transform (scipy.signal) for a given sample rate and applied as second-order
sections along the time axis.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from scipy import signal


@dataclass(frozen=True)
class Weighting:
    """One ISO 2631-1 weighting's corner frequencies (Hz) and quality factors; no
    upward step when ``f5`` is None."""

    name: str
    f1: float
    f2: float
    f3: float
    f4: float
    q4: float
    f5: float | None = None
    q5: float = 0.0
    f6: float | None = None
    q6: float = 0.0


WK = Weighting("Wk", 0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91)
WE = Weighting("We", 0.4, 100.0, 1.0, 1.0, 0.63)


def analog(w: Weighting = WK) -> tuple[np.ndarray, np.ndarray]:
    """Numerator and denominator polynomials of W(s), highest power first."""
    w1, w2, w3, w4 = (2 * np.pi * f for f in (w.f1, w.f2, w.f3, w.f4))
    sqrt2 = np.sqrt(2.0)
    stages = [
        ([1.0, 0.0, 0.0], [1.0, sqrt2 * w1, w1**2]),
        ([w2**2], [1.0, sqrt2 * w2, w2**2]),
        ([1.0 / w3, 1.0], [1.0 / w4**2, 1.0 / (w.q4 * w4), 1.0]),
    ]
    if w.f5 is not None and w.f6 is not None:
        w5, w6 = 2 * np.pi * w.f5, 2 * np.pi * w.f6
        stages.append(
            (
                np.array([1.0 / w5**2, 1.0 / (w.q5 * w5), 1.0]) * w5**2 / w6**2,
                [1.0 / w6**2, 1.0 / (w.q6 * w6), 1.0],
            )
        )
    num, den = np.array([1.0]), np.array([1.0])
    for b, a in stages:
        num = np.polymul(num, b)
        den = np.polymul(den, a)
    return num, den


def gain(freq_hz: np.ndarray, w: Weighting = WK) -> np.ndarray:
    """|W(j 2 pi f)| of the analogue weighting at ``freq_hz`` (any shape)."""
    num, den = analog(w)
    _, h = signal.freqs(num, den, worN=2 * np.pi * np.atleast_1d(freq_hz))
    return np.abs(h).reshape(np.shape(freq_hz))


def sos(sample_rate_hz: float, w: Weighting = WK) -> np.ndarray:
    """The digital weighting as second-order sections for a sample rate, (nsection, 6).

    Bilinear transform without pre-warping: against the analogue Wk the gain
    error is under 0.2% up to 20 Hz at 1 kHz, and about 1% at 16 Hz at 250 Hz.
    Designed once per sample rate (the design costs more than filtering two
    designs' runs).
    """
    return _sos(float(sample_rate_hz), w).copy()


@functools.lru_cache(maxsize=16)
def _sos(sample_rate_hz: float, w: Weighting) -> np.ndarray:
    num, den = analog(w)
    z, p, k = signal.tf2zpk(num, den)
    zd, pd, kd = signal.bilinear_zpk(z, p, k, fs=sample_rate_hz)
    return signal.zpk2sos(zd, pd, kd)


def weight(accel: np.ndarray, sample_rate_hz: float, w: Weighting = WK) -> np.ndarray:
    """Weighted acceleration, filtered along the last axis from rest.

    Args:
        accel: (..., nstep) acceleration, m/s^2 (rad/s^2 for We).
        sample_rate_hz: samples per second.
        w: the weighting.

    Returns:
        (..., nstep) weighted acceleration a_w, same unit.
    """
    return signal.sosfilt(_sos(float(sample_rate_hz), w), accel, axis=-1)


def wk_analog() -> tuple[np.ndarray, np.ndarray]:
    """Wk's numerator and denominator polynomials (:func:`analog`)."""
    return analog(WK)


def wk_gain(freq_hz: np.ndarray) -> np.ndarray:
    """|Wk(j 2 pi f)| (:func:`gain`)."""
    return gain(freq_hz, WK)


def wk_sos(sample_rate_hz: float) -> np.ndarray:
    """Digital Wk as second-order sections (:func:`sos`)."""
    return sos(sample_rate_hz, WK)


def wk_filter(accel_mps2: np.ndarray, sample_rate_hz: float) -> np.ndarray:
    """Wk-weighted acceleration, m/s^2, (..., nstep) (:func:`weight`)."""
    return weight(accel_mps2, sample_rate_hz, WK)
