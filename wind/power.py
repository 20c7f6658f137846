"""Wind power input curves for the energy balance method: P/L = f^3 D^4 fnc(Y/D).

P/L [W/m] is the power the wind feeds into a conductor vibrating at frequency f [Hz] with diameter
D [m]; fnc [W / (m Hz^3 m^4)] is the reduced power. Each curve takes the amplitude ratio in ITS OWN
convention (shared/reference/physics.md, section 3):

* "cigre" (CIGRE / Foti & Martinelli 2018, antinode zero-to-peak y0/D):
  fnc = -99.73 x^3 + 101.62 x^2 + 0.1627 x + 0.2256, used on 0 <= x <= 1.02 (it turns negative at
  1.023); turbulence factor 1 / sqrt(1 + (Iv / 0.09)^2).
* "iec" (IEC 61897 Annex C, peak-to-peak Y_pp/D): fnc = 10^z, z = sum a_n X^n, X = log10(Y_pp/D),
  used on 0.005 <= Y_pp/D <= 1.5 (the fit decays to ~1e-5 there).
* EPRI Orange Book (2009) tables A2.1-1/2, antinode zero-to-peak A/D, linearly interpolated between
  the published points and refused outside them: "rawlins-1983", "diana-falco", "brika-laneville",
  "carroll", "farquharson-mchugh", "pon".
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cable.errors import InputError

IEC_COEFFICIENTS = (-0.491949, -11.8029, -43.5532, -78.5876, -86.1199, -58.1808, -23.6082, -5.26705,
                    -0.495885)
CIGRE_COEFFICIENTS = (0.2256, 0.1627, 101.62, -99.73)  # ascending powers of y0/D
#: Turbulence length of the CIGRE reduction factor 1 / sqrt(1 + (Iv / 0.09)^2) [-].
CIGRE_TURBULENCE_SCALE = 0.09

EPRI_TABLES = {
    "rawlins-1983": ("Rawlins 1983", [(0.03, 0.18), (0.06, 0.60), (0.10, 1.6), (0.20, 4.0), (0.30, 6.5),
                                      (0.40, 9.0), (0.50, 10.1), (0.60, 10.7), (0.70, 10.8)]),
    "diana-falco": ("Diana & Falco 1971", [(0.03, 0.23), (0.06, 0.70), (0.10, 1.8), (0.20, 5.0),
                                           (0.30, 9.0), (0.40, 14), (0.50, 18), (0.60, 20), (0.70, 21),
                                           (0.80, 20)]),
    "brika-laneville": ("Brika & Laneville 1995", [(0.01, 0.03), (0.03, 0.17), (0.06, 0.49), (0.10, 1.10),
                                                   (0.20, 3.2), (0.30, 5.5), (0.40, 6.0)]),
    "carroll": ("Carroll 1936", [(0.03, 0.11), (0.06, 0.40), (0.10, 0.85)]),
    "farquharson-mchugh": ("Farquharson & McHugh 1956", [(0.01, 0.02), (0.03, 0.11), (0.06, 0.40),
                                                         (0.10, 0.84)]),
    "pon": ("Pon et al. 1989", [(0.01, 0.04), (0.03, 0.20), (0.06, 0.60), (0.10, 1.5), (0.20, 3.0),
                                (0.30, 4.5)]),
}


@dataclass(frozen=True)
class PowerCurve:
    """One reduced wind power curve (module docstring).

    Attributes
    ----------
    name, label : str
    convention : {"zero-to-peak", "peak-to-peak"}
        Amplitude convention of the ratio the curve takes (antinode amplitude / D).
    range : (float, float)
        Amplitude ratios, in the curve's own convention, where it is used.
    """

    name: str
    label: str
    convention: str
    range: tuple[float, float]

    def reduced_power(self, ratio, turbulence_intensity=0.0):
        """fnc [W / (m Hz^3 m^4)] at amplitude ratio(s) in the curve's convention."""
        x = np.asarray(ratio, dtype=float)
        lo, hi = self.range
        if np.any(~np.isfinite(x)) or np.any(x < lo * (1 - 1e-12)) or np.any(x > hi * (1 + 1e-12)):
            raise InputError(f"--amplitude-ratio: curve {self.name!r} is defined for {self.convention} "
                             f"Y/D in [{lo:g}, {hi:g}], got {np.ravel(x).tolist()}")
        if not (0 <= turbulence_intensity < 1):
            raise InputError(f"turbulence_intensity: must be in [0, 1), got {turbulence_intensity!r}")
        return self._fnc(x) * self.turbulence_multiplier(turbulence_intensity)

    def turbulence_multiplier(self, intensity) -> float:
        """Reduction of the power by turbulence: the CIGRE factor for "cigre", 1 for the others
        (their sources give none)."""
        return turbulence_factor(intensity) if self.name == "cigre" else 1.0

    def _fnc(self, x):
        if self.name == "cigre":
            return np.polynomial.polynomial.polyval(x, CIGRE_COEFFICIENTS)
        if self.name == "iec":
            return 10.0 ** np.polynomial.polynomial.polyval(np.log10(x), IEC_COEFFICIENTS)
        points = np.array(EPRI_TABLES[self.name][1])
        return np.interp(x, points[:, 0], points[:, 1])

    def zero_to_peak_range(self) -> tuple[float, float]:
        """The range as antinode zero-to-peak y0/D."""
        factor = 0.5 if self.convention == "peak-to-peak" else 1.0
        return self.range[0] * factor, self.range[1] * factor

    def reduced_power_zero_to_peak(self, y0_over_d, turbulence_intensity=0.0):
        """fnc at antinode zero-to-peak ratio y0/D, converted to this curve's convention."""
        factor = 2.0 if self.convention == "peak-to-peak" else 1.0
        return self.reduced_power(np.asarray(y0_over_d) * factor, turbulence_intensity)

    def power_per_length(self, y0_m, frequency_hz, diameter_m, turbulence_intensity=0.0):
        """P/L = f^3 D^4 fnc [W/m] at antinode zero-to-peak amplitude y0 [m]."""
        return frequency_hz**3 * diameter_m**4 * self.reduced_power_zero_to_peak(
            np.asarray(y0_m) / diameter_m, turbulence_intensity)


def turbulence_factor(intensity) -> float:
    """CIGRE reduction of wind power by turbulence, 1 / sqrt(1 + (Iv / 0.09)^2) [-]."""
    return 1.0 / math.sqrt(1.0 + (intensity / CIGRE_TURBULENCE_SCALE) ** 2)


CURVES = {
    "cigre": PowerCurve("cigre", "CIGRE (Foti & Martinelli 2018)", "zero-to-peak", (0.0, 1.02)),
    "iec": PowerCurve("iec", "IEC 61897 Annex C", "peak-to-peak", (0.005, 1.5)),
    **{key: PowerCurve(key, label, "zero-to-peak", (points[0][0], points[-1][0]))
       for key, (label, points) in EPRI_TABLES.items()},
}


def find_curve(name: str) -> PowerCurve:
    """A power curve by its command-line name."""
    try:
        return CURVES[name.strip().lower()]
    except KeyError:
        raise InputError(f"--curve: unknown curve {name!r}; known: {', '.join(CURVES)}") from None
