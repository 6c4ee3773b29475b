"""ISO 8608 road roughness: class boundaries and seeded profile synthesis.

Displacement PSD Gd(n) = Gd(n0) (n / n0)^-w, n0 = 0.1 cycle/m, w = 2. Class
centres Gd(n0) in 1e-6 m^3: A 16, B 64, C 256, D 1024, E 4096, F 16384,
G 65536, H 262144; each class spans a factor 2 either side of its centre.

Synthesis is a sum of cosines with amplitudes sqrt(2 Gd(n_i) dn) and phases drawn
from the given generator, at the harmonics n_i = i / L of the profile length,
evaluated by one inverse real FFT (identical to the explicit sum, in n log n).
"""

from __future__ import annotations

import numpy as np
from scipy import signal

from suspga.roads.profile import Profile, samples_within

N0 = 0.1  # cycle/m
CLASS_CENTRES = {c: 16e-6 * 4**i for i, c in enumerate("ABCDEFGH")}  # Gd(n0), m^3
BAND = (0.011, 2.83)  # cycle/m, the range ISO 8608 is fitted over


def class_bounds(name: str) -> tuple[float, float]:
    """Lower and upper Gd(n0) of an ISO 8608 class, m^3."""
    centre = CLASS_CENTRES[name]
    return centre / 2.0, centre * 2.0


def class_of(gd_n0: float) -> str:
    """The ISO 8608 class whose band holds ``gd_n0`` (m^3); beyond H is 'H'."""
    for name, centre in CLASS_CENTRES.items():
        if gd_n0 < 2.0 * centre:
            return name
    return "H"


def psd(n: np.ndarray, gd_n0: float, waviness: float = 2.0) -> np.ndarray:
    """Gd(n) in m^3 at spatial frequencies n (cycle/m)."""
    return gd_n0 * (n / N0) ** (-waviness)


def synthesize(
    *,
    gd_n0: float,
    length_m: float,
    spacing_m: float,
    rng: np.random.Generator,
    band: tuple[float, float] = BAND,
    waviness: float = 2.0,
) -> Profile:
    """A random profile whose displacement PSD follows Gd(n0) (n/n0)^-w.

    Args:
        gd_n0: Gd(n0), m^3 (e.g. 256e-6 for class C).
        length_m: profile length, m.
        spacing_m: sample spacing, m.
        rng: the random stream for the phases.
        band: (n_min, n_max) spatial frequencies kept, cycle/m; n_max is capped at
            the Nyquist frequency 1/(2 spacing).
        waviness: the exponent w.

    Returns:
        The profile, starting at distance 0, with zero mean.
    """
    n_samples = samples_within(length_m, spacing_m)
    period = n_samples * spacing_m
    harmonics = np.arange(n_samples // 2 + 1)
    freq = harmonics / period
    dn = 1.0 / period
    keep = (freq >= band[0]) & (freq <= min(band[1], 0.5 / spacing_m)) & (harmonics > 0)
    amplitude = np.zeros_like(freq)
    amplitude[keep] = np.sqrt(2.0 * psd(freq[keep], gd_n0, waviness) * dn)
    phase = rng.uniform(0.0, 2.0 * np.pi, size=freq.size)
    # sum_i A_i cos(2 pi n_i x + phi_i) = irfft of N/2 * A e^{j phi}
    spectrum = 0.5 * n_samples * amplitude * np.exp(1j * phase)
    elevation = np.fft.irfft(spectrum, n=n_samples)
    return Profile(distance_m=np.arange(n_samples) * spacing_m, elevation_m=elevation)


def estimate_psd(profile: Profile, *, segment_m: float = 200.0) -> tuple[np.ndarray, np.ndarray]:
    """Welch estimate of a profile's one-sided displacement PSD.

    Args:
        profile: constant-spacing profile.
        segment_m: Welch segment length, m (frequency resolution 1/segment_m).

    Returns:
        n (cycle/m), Gd(n) (m^3), shapes (m,).
    """
    dx = profile.spacing_m
    nperseg = min(len(profile.elevation_m), max(8, round(segment_m / dx)))
    n, gd = signal.welch(profile.elevation_m, fs=1.0 / dx, nperseg=nperseg, detrend="linear")
    return n[1:], gd[1:]
