"""ISO 8608 road roughness: class boundaries and seeded profile synthesis.

Displacement PSD Gd(n) = Gd(n0) (n / n0)^-w, n0 = 0.1 cycle/m, w = 2. Class
centres Gd(n0) in 1e-6 m^3: A 16, B 64, C 256, D 1024, E 4096, F 16384,
G 65536, H 262144; each class spans a factor 2 either side of its centre.

Synthesis is a sum of cosines with amplitudes sqrt(2 Gd(n_i) dn) and phases drawn
from the given generator, at the harmonics n_i = i / L of the profile length,
evaluated by one inverse real FFT (identical to the explicit sum, in n log n).

Two wheel paths a track width B apart (:func:`synthesize_pair`) follow the isotropic
road model (Dodds & Robson 1973; Robson 1979; Cebon, *Handbook of Vehicle-Road
Interaction*, 1999, ch. 2): a surface whose roughness has no preferred direction, seen
along parallel tracks with the same PSD Gd(n). Its 2D spectrum is then
proportional to |k|^-(w+1), and the cross-spectrum of the two tracks over their PSD,
their coherence function, is real:

    rho(n) = 2^(1-nu) / Gamma(nu) (2 pi n B)^nu K_nu(2 pi n B),  nu = w / 2

(K_nu the modified Bessel function of the second kind; for w = 2, rho = x K_1(x) with
x = 2 pi n B). rho -> 1 for wavelengths much longer than B and -> 0 for short ones;
the coherence estimated from the two profiles is rho^2.
"""

from __future__ import annotations

import numpy as np
from scipy import signal, special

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


def isotropic_coherence(n: np.ndarray, track_width_m: float, waviness: float = 2.0) -> np.ndarray:
    """rho(n) of the isotropic model (module docstring) for tracks ``track_width_m``
    apart, at spatial frequencies ``n`` (cycle/m, any shape); 1 at n = 0."""
    nu = waviness / 2.0
    x = 2.0 * np.pi * np.abs(np.asarray(n, dtype=float)) * track_width_m
    with np.errstate(invalid="ignore", over="ignore"):
        rho = 2.0 ** (1.0 - nu) / special.gamma(nu) * x**nu * special.kv(nu, x)
    return np.where(x > 0, np.nan_to_num(rho, nan=0.0), 1.0)


COHERENCE_MODELS = ("isotropic", "identical", "independent")


def synthesize_pair(
    *,
    gd_n0: float,
    length_m: float,
    spacing_m: float,
    rng: np.random.Generator,
    track_width_m: float,
    coherence: str = "isotropic",
    band: tuple[float, float] = BAND,
    waviness: float = 2.0,
) -> tuple[Profile, Profile]:
    """Left and right wheel paths with PSD Gd(n0) (n/n0)^-w each and cross-spectrum
    rho(n) Gd(n) between them.

    The left path is :func:`synthesize` with the same generator (the same seed gives
    the same left path as a one-track road); the right one adds, harmonic by
    harmonic, rho times the left's component and sqrt(1 - rho^2) times a component of
    independent phase drawn next from ``rng``.

    Args:
        track_width_m: lateral spacing of the paths B, m.
        coherence: ``isotropic`` (rho from :func:`isotropic_coherence`),
            ``identical`` (rho = 1: both paths alike) or ``independent`` (rho = 0).
        Others: as :func:`synthesize`.

    Returns:
        (left, right) profiles on the same distances.
    """
    if coherence not in COHERENCE_MODELS:
        raise ValueError(f"unknown coherence model {coherence!r}")
    freq, amplitude, n_samples = _spectrum(gd_n0, length_m, spacing_m, band, waviness)
    phase = rng.uniform(0.0, 2.0 * np.pi, size=freq.size)
    other = rng.uniform(0.0, 2.0 * np.pi, size=freq.size)
    rho = {
        "isotropic": isotropic_coherence(freq, track_width_m, waviness),
        "identical": np.ones_like(freq),
        "independent": np.zeros_like(freq),
    }[coherence]
    left = 0.5 * n_samples * amplitude * np.exp(1j * phase)
    right = (
        0.5
        * n_samples
        * amplitude
        * (rho * np.exp(1j * phase) + np.sqrt(np.clip(1.0 - rho**2, 0.0, 1.0)) * np.exp(1j * other))
    )
    x = np.arange(n_samples) * spacing_m
    return (
        Profile(distance_m=x, elevation_m=np.fft.irfft(left, n=n_samples)),
        Profile(distance_m=x.copy(), elevation_m=np.fft.irfft(right, n=n_samples)),
    )


def _spectrum(
    gd_n0: float, length_m: float, spacing_m: float, band: tuple[float, float], waviness: float
) -> tuple[np.ndarray, np.ndarray, int]:
    """The harmonics n_i (cycle/m), their cosine amplitudes sqrt(2 Gd(n_i) dn) (m, zero
    outside the band) and the sample count."""
    n_samples = samples_within(length_m, spacing_m)
    period = n_samples * spacing_m
    harmonics = np.arange(n_samples // 2 + 1)
    freq = harmonics / period
    dn = 1.0 / period
    keep = (freq >= band[0]) & (freq <= min(band[1], 0.5 / spacing_m)) & (harmonics > 0)
    amplitude = np.zeros_like(freq)
    amplitude[keep] = np.sqrt(2.0 * psd(freq[keep], gd_n0, waviness) * dn)
    return freq, amplitude, n_samples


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
    freq, amplitude, n_samples = _spectrum(gd_n0, length_m, spacing_m, band, waviness)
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


def estimate_coherence(
    left: Profile, right: Profile, *, segment_m: float = 50.0
) -> tuple[np.ndarray, np.ndarray]:
    """Welch estimate of the magnitude-squared coherence of two paths
    (``scipy.signal.coherence``).

    Returns:
        n (cycle/m), gamma^2 (-), shapes (m,).
    """
    dx = left.spacing_m
    nperseg = min(len(left.elevation_m), max(8, round(segment_m / dx)))
    n, c = signal.coherence(
        left.elevation_m, right.elevation_m, fs=1.0 / dx, nperseg=nperseg, detrend="linear"
    )
    return n[1:], c[1:]
