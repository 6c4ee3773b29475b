"""ISO 2631-1 frequency weighting Wk (vertical whole-body vibration).

Wk = Hh * Hl * Ht * Hs with s = j*omega (ISO 2631-1:1997, Annex A):

- Hh, Hl: 2nd-order Butterworth high-pass at f1 = 0.4 Hz, low-pass at f2 = 100 Hz;
- Ht: acceleration-velocity transition, f3 = f4 = 12.5 Hz, Q4 = 0.63;
- Hs: upward step, f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz, Q6 = 0.91.

The analogue filter is built as polynomials, then discretised by the bilinear
transform (scipy.signal) for a given sample rate and applied as second-order
sections along the time axis.
"""

from __future__ import annotations

import functools

import numpy as np
from scipy import signal

F1, F2, F3, F4, Q4, F5, Q5, F6, Q6 = 0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91


def wk_analog() -> tuple[np.ndarray, np.ndarray]:
    """Numerator and denominator polynomials of Wk(s), highest power first."""
    w1, w2, w3, w4, w5, w6 = (2 * np.pi * f for f in (F1, F2, F3, F4, F5, F6))
    sqrt2 = np.sqrt(2.0)
    hh = ([1.0, 0.0, 0.0], [1.0, sqrt2 * w1, w1**2])
    hl = ([w2**2], [1.0, sqrt2 * w2, w2**2])
    ht = ([1.0 / w3, 1.0], [1.0 / w4**2, 1.0 / (Q4 * w4), 1.0])
    hs = (
        np.array([1.0 / w5**2, 1.0 / (Q5 * w5), 1.0]) * w5**2 / w6**2,
        [1.0 / w6**2, 1.0 / (Q6 * w6), 1.0],
    )
    num, den = np.array([1.0]), np.array([1.0])
    for b, a in (hh, hl, ht, hs):
        num = np.polymul(num, b)
        den = np.polymul(den, a)
    return num, den


def wk_gain(freq_hz: np.ndarray) -> np.ndarray:
    """|Wk(j 2 pi f)| of the analogue weighting at ``freq_hz`` (any shape)."""
    num, den = wk_analog()
    _, h = signal.freqs(num, den, worN=2 * np.pi * np.atleast_1d(freq_hz))
    return np.abs(h).reshape(np.shape(freq_hz))


def wk_sos(sample_rate_hz: float) -> np.ndarray:
    """Digital Wk as second-order sections for a sample rate, (nsection, 6).

    Bilinear transform without pre-warping: against the analogue Wk the gain
    error is under 0.2% up to 20 Hz at 1 kHz, and about 1% at 16 Hz at 250 Hz.
    Designed once per sample rate (the design costs more than filtering two
    designs' runs).
    """
    return _wk_sos(float(sample_rate_hz)).copy()


@functools.lru_cache(maxsize=8)
def _wk_sos(sample_rate_hz: float) -> np.ndarray:
    num, den = wk_analog()
    z, p, k = signal.tf2zpk(num, den)
    zd, pd, kd = signal.bilinear_zpk(z, p, k, fs=sample_rate_hz)
    return signal.zpk2sos(zd, pd, kd)


def wk_filter(accel_mps2: np.ndarray, sample_rate_hz: float) -> np.ndarray:
    """Wk-weighted acceleration, filtered along the last axis from rest.

    Args:
        accel_mps2: (..., nstep) acceleration, m/s^2.
        sample_rate_hz: samples per second.

    Returns:
        (..., nstep) weighted acceleration a_w, m/s^2.
    """
    return signal.sosfilt(wk_sos(sample_rate_hz), accel_mps2, axis=-1)
