"""What ``mmplan vibration`` reports of a dynamic run: RMS, peak, spectrum.

The end-effector vibration is ``u(t) = p_compliant(t) - p_rigid(t) - u_0`` (3,) [m],
``u_0`` the sag of the compliant model's static equilibrium at the start (a platform at
rest sags; that is not vibration). Over a window ``[t0, t1]``:
``rms = sqrt(mean ||u||^2)``, ``peak = max ||u||``, ``std`` the RMS of ``u`` less its
window mean (the oscillating part alone). Spectrum: Welch's PSD (scipy.signal.welch,
Hann segments of ``min(4 s, window)``, mean removed) of each axis, summed
[m^2/Hz]; the dominant frequency is its largest bin above 0.5 Hz.
"""

from __future__ import annotations

import math

import numpy as np

#: Lowest frequency [Hz] the dominant frequency is searched from (the drift below it is
#: the plan's own time scale, not a vibration).
MIN_DOMINANT_HZ = 0.5
#: Welch segment length [s].
SEGMENT_S = 4.0


def window_mask(t: np.ndarray, window: tuple[float, float]) -> np.ndarray:
    """Samples with ``t0 <= t <= t1``."""
    return (t >= window[0] - 1e-9) & (t <= window[1] + 1e-9)


def spectrum(deviation: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Welch PSD summed over the axes: frequencies (F,) [Hz] and PSD (F,) [m^2/Hz]."""
    from scipy.signal import welch

    if len(deviation) < 8:
        return np.zeros(0), np.zeros(0)
    nperseg = int(min(len(deviation), round(SEGMENT_S / dt)))
    f, p = welch(deviation, fs=1.0 / dt, nperseg=nperseg, detrend="constant", axis=0)
    return f, p.sum(axis=1)


def dominant_frequency(f: np.ndarray, psd: np.ndarray) -> float | None:
    """Frequency [Hz] of the largest PSD bin above :data:`MIN_DOMINANT_HZ`, or None."""
    above = f > MIN_DOMINANT_HZ
    if not np.any(above) or not np.any(psd[above] > 0):
        return None
    return float(f[above][np.argmax(psd[above])])


def vibration_metrics(
    t: np.ndarray, deviation: np.ndarray, window: tuple[float, float], dt: float
) -> dict[str, float | None]:
    """RMS / peak / std over ``window`` and over the whole run, and the dominant
    frequency of the window's spectrum [m, Hz]; None where a window holds no sample."""
    norm = np.linalg.norm(deviation, axis=1)
    inside = window_mask(t, window)

    def stats(mask: np.ndarray) -> tuple[float | None, float | None, float | None]:
        if not np.any(mask):
            return None, None, None
        u = deviation[mask]
        centred = u - u.mean(axis=0)
        return (
            float(math.sqrt(np.mean(norm[mask] ** 2))),
            float(norm[mask].max()),
            float(math.sqrt(np.mean(np.sum(centred**2, axis=1)))),
        )

    rms, peak, std = stats(inside)
    rms_all, peak_all, std_all = stats(np.ones(len(t), dtype=bool))
    f, psd = spectrum(deviation[inside], dt) if np.any(inside) else (np.zeros(0), np.zeros(0))
    return {
        "ee_vibration_rms_m": rms,
        "ee_vibration_peak_m": peak,
        "ee_vibration_std_m": std,
        "ee_vibration_rms_whole_m": rms_all,
        "ee_vibration_peak_whole_m": peak_all,
        "ee_vibration_std_whole_m": std_all,
        "dominant_frequency_hz": dominant_frequency(f, psd),
    }
