"""Exact natural frequencies of the uniform tensioned beam (beam-string), for checking the grid.

    m w^2 = T k^2 + EI k^4 on travelling waves; on a span of length L:

* pinned ends: k_n = n pi / L, f_n = (n / 2L) sqrt(T/m) sqrt(1 + (n pi / L)^2 EI / T);
* clamped ends: with alpha (oscillatory) and beta (evanescent) wavenumbers of one frequency,
  beta^2 = alpha^2 + T / EI, m w^2 = EI alpha^4 + T alpha^2, the determinant of the four clamped
  conditions on y = A cos ax + B sin ax + C cosh bx + D sinh bx is

      2 alpha beta (1 - cos aL cosh bL) + (beta^2 - alpha^2) sin aL sinh bL = 0,

  divided here by cosh bL to stay finite on long spans. Mode n has alpha_n L in (n pi, (n + 3/4) pi) (near n pi for a string, just above
(n + 1/2) pi for a beam).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq


def pinned_frequencies(count, length_m, tension_n, mass_kg_per_m, ei_nm2) -> np.ndarray:
    """f_n [Hz], n = 1..count, of the pinned-pinned beam-string."""
    n = np.arange(1, count + 1)
    return (n / (2 * length_m) * math.sqrt(tension_n / mass_kg_per_m)
            * np.sqrt(1 + (n * np.pi / length_m) ** 2 * ei_nm2 / tension_n))


def _clamped_determinant(alpha, length_m, p2):
    beta = math.sqrt(alpha * alpha + p2)
    bl = beta * length_m
    decay = math.exp(-2 * bl)
    sech = 2 * math.exp(-bl) / (1 + decay)
    tanh = (1 - decay) / (1 + decay)
    al = alpha * length_m
    return 2 * alpha * beta * (sech - math.cos(al)) + p2 * math.sin(al) * tanh


def clamped_frequencies(count, length_m, tension_n, mass_kg_per_m, ei_nm2) -> np.ndarray:
    """f_n [Hz], n = 1..count, of the clamped-clamped beam-string (module docstring)."""
    p2 = tension_n / ei_nm2
    freqs = np.empty(count)
    for n in range(1, count + 1):
        lo = n * math.pi / length_m
        hi = (n + 0.75) * math.pi / length_m
        alpha = brentq(_clamped_determinant, lo * (1 + 1e-14), hi, args=(length_m, p2), xtol=1e-15,
                       rtol=1e-14)
        omega = math.sqrt((ei_nm2 * alpha**4 + tension_n * alpha**2) / mass_kg_per_m)
        freqs[n - 1] = omega / (2 * math.pi)
    return freqs
