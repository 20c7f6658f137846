"""Wind statistics for fatigue: time fraction of each wind-speed bin, and turbulence intensity.

Weibull distribution of the mean wind speed (e.g. Eurocode EN 1991-1-4 practice, IEC 61400-1):
P(V <= v) = 1 - exp(-(v / C)^k), shape k [-], scale C [m/s]. A bin [v_lo, v_hi] takes the fraction
exp(-(v_lo/C)^k) - exp(-(v_hi/C)^k) of the time. Measured histograms are normalised to fractions.
Bins are centred on the given speeds, with edges midway between neighbours.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cable.errors import InputError, check_positive


def bin_edges(speeds_m_s) -> np.ndarray:
    """Edges midway between increasing bin centres; the outer bins are symmetric about their centre."""
    v = np.asarray(speeds_m_s, dtype=float)
    if v.ndim != 1 or len(v) < 1 or np.any(np.diff(v) <= 0) or v[0] < 0:
        raise InputError("wind speeds: need increasing speeds >= 0")
    if len(v) == 1:
        return np.array([0.0, 2 * v[0]])
    mid = 0.5 * (v[1:] + v[:-1])
    return np.concatenate([[max(0.0, v[0] - (mid[0] - v[0]))], mid, [v[-1] + (v[-1] - mid[-1])]])


@dataclass(frozen=True)
class Weibull:
    """Weibull wind-speed distribution: shape k [-], scale C [m/s]."""

    shape: float
    scale: float

    def __post_init__(self):
        for key in ("shape", "scale"):
            check_positive(f"--wind weibull:{key}", getattr(self, key))

    def cdf(self, speed_m_s):
        return 1.0 - np.exp(-((np.asarray(speed_m_s, dtype=float) / self.scale) ** self.shape))

    def time_fractions(self, speeds_m_s) -> np.ndarray:
        """Fraction of the time [-] in the bin around each speed."""
        edges = bin_edges(speeds_m_s)
        return np.diff(self.cdf(edges))


def histogram_fractions(path) -> tuple[np.ndarray, np.ndarray]:
    """Speeds [m/s] and time fractions from a CSV file with columns speed_m_s, fraction (or hours)."""
    try:
        with Path(path).open(newline="", encoding="utf-8") as handle:
            rows = list(csv.DictReader(handle))
    except OSError as error:
        raise InputError(f"--wind-histogram: cannot read {path} ({error.strerror})") from None
    if not rows or "speed_m_s" not in rows[0] or not ({"fraction", "hours"} & set(rows[0])):
        raise InputError("--wind-histogram: need a CSV header speed_m_s and fraction (or hours)")
    column = "fraction" if "fraction" in rows[0] else "hours"
    try:
        speeds = np.array([float(r["speed_m_s"]) for r in rows])
        weights = np.array([float(r[column]) for r in rows])
    except ValueError as error:
        raise InputError(f"--wind-histogram: not a number ({error})") from None
    if np.any(weights < 0) or weights.sum() <= 0:
        raise InputError("--wind-histogram: weights must be >= 0 with a positive sum")
    bin_edges(speeds)
    return speeds, weights / weights.sum()


def check_turbulence_intensity(value) -> float:
    """Turbulence intensity Iv = sigma_u / U [-], which must lie in [0, 1)."""
    if not (isinstance(value, (int, float)) and not isinstance(value, bool) and 0 <= value < 1):
        raise InputError(f"wind.turbulence_intensity: must be in [0, 1), got {value!r}")
    return float(value)
