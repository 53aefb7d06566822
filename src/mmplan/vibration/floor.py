"""Seeded random floor profiles: the height under a contact as a function of distance.

Spectrum (ISO 8608's shape, scaled to an indoor floor): the one-sided displacement PSD

    G_d(n) = G_d(n0) (n / n0)^(-w)    for 1/wavelength_max <= n <= 1/wavelength_min,

0 outside, ``n`` the spatial frequency [cycles/m], ``n0 = 0.1`` cycles/m. ISO 8608's
class A road has ``G_d(n0) = 16e-6 m^3`` (geometric mean); the default ``1e-6 m^3`` over
wavelengths 1 cm to 10 m gives an RMS height of ``sqrt(G_d(n0) n0^2 (1/n_min - 1/n_max))``
= 0.3 mm, an indoor floor's. A profile is a sum of cosines of random phase, one per
frequency ``k / length``, with amplitudes ``sqrt(2 G_d(n_k) / length)`` (so its variance
is the integral of ``G_d``), evaluated by one inverse FFT on a grid of step
``wavelength_min / 4`` and periodic with period ``length``. Between grid points it is
interpolated linearly. Contact ``i`` reads profile ``i`` of seed ``(seed, i)``, the same
for every run of a comparison.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class FloorSpectrum:
    """Parameters of :func:`floor_profiles` (``vibration.floor`` of a task file)."""

    roughness: float = 1e-6  # G_d(n0) [m^3]
    reference_wavenumber: float = 0.1  # n0 [cycles/m]
    waviness: float = 2.0  # w
    wavelength_min: float = 0.01  # [m]
    wavelength_max: float = 10.0  # [m]
    length: float = 200.0  # period [m]

    def psd(self, n: np.ndarray) -> np.ndarray:
        """``G_d(n)`` [m^3] at spatial frequencies ``n`` [cycles/m], 0 outside the band."""
        n = np.asarray(n, dtype=float)
        inside = (n >= 1.0 / self.wavelength_max) & (n <= 1.0 / self.wavelength_min)
        safe = np.where(n > 0, n, 1.0)
        return np.where(
            inside, self.roughness * (safe / self.reference_wavenumber) ** -self.waviness, 0.0
        )

    def rms(self) -> float:
        """RMS height [m] of the band-limited spectrum (the integral of ``G_d``)."""
        n = np.geomspace(1.0 / self.wavelength_max, 1.0 / self.wavelength_min, 20001)
        g = self.psd(n)
        return float(np.sqrt(np.sum(0.5 * (g[1:] + g[:-1]) * np.diff(n))))


class FloorProfile:
    """Height ``z(s)`` [m] of one periodic profile on a grid of step ``ds`` [m].

    Args:
        heights: (G,) heights at ``s = 0, ds, ..., (G-1) ds``; the period is ``G ds``.
        ds: Grid step [m].
    """

    def __init__(self, heights: np.ndarray, ds: float):
        self.heights = np.asarray(heights, dtype=float)
        self.ds = float(ds)
        self.period = self.ds * len(self.heights)
        self._closed = np.append(self.heights, self.heights[0])
        self._slopes = np.diff(self._closed) / self.ds

    def evaluate(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Height [m] and slope ``dz/ds`` [1] at distances ``s`` [m] (any shape, any
        sign: the profile is periodic), linear between grid points."""
        u = np.mod(np.asarray(s, dtype=float), self.period) / self.ds
        k = np.minimum(np.floor(u).astype(int), len(self.heights) - 1)
        frac = u - k
        slope = self._slopes[k]
        return self._closed[k] + frac * (self._closed[k + 1] - self._closed[k]), slope


def floor_profiles(spectrum: FloorSpectrum, seed: int, count: int) -> list[FloorProfile]:
    """``count`` independent profiles of ``spectrum``, profile ``i`` from the random
    generator seeded ``(seed, i)`` (the same numbers for the same seed)."""
    ds = spectrum.wavelength_min / 4.0
    grid = int(np.ceil(spectrum.length / ds))
    grid += grid % 2
    ds = spectrum.length / grid
    n = np.fft.rfftfreq(grid, ds)  # cycles/m, step 1/length
    amplitude = np.sqrt(2.0 * spectrum.psd(n) / spectrum.length)
    profiles = []
    for i in range(count):
        rng = np.random.default_rng([int(seed), i])
        phase = rng.uniform(0.0, 2.0 * np.pi, len(n))
        spectrum_k = 0.5 * grid * amplitude * np.exp(1j * phase)
        profiles.append(FloorProfile(np.fft.irfft(spectrum_k, grid), ds))
    return profiles
