"""Conductor self-damping: published power laws and their equivalent viscous damping.

Power dissipated per unit length by a conductor vibrating in a standing wave of antinode amplitude
y_max (zero-to-peak) at frequency f under tension T (EPRI Orange Book, 2009, ch. 3):

    P / L = k y_max^l f^m / T_kN^n        [W/m],  y_max in m, f in Hz, T_kN = T / 1000 in kN

Exponents (l, m, n) as published (shared/reference/physics.md, section 2). The constant k is
conductor-specific; when not given it follows Lilien's normalisation k = D_mm / sqrt(m RTS_kN)
(D in mm, m in kg/m, RTS in kN), the convention of RTE's pallas-dohl, so that laws from different
laboratories can be compared on one conductor.

Time-domain form. A viscous damping c [N s/m^2] dissipates, in a standing wave y = y_max sin kx
sin wt averaged over the span, P / L = c w^2 y_max^2 / 4. Matching the power law at a reference
amplitude and frequency gives

    c_eq = 4 k y_ref^(l-2) f_ref^m / (T_kN^n (2 pi f_ref)^2).

Limits of this approximation: it is exact only at (y_ref, f_ref). Since l ~ 2.4 > 2 and m ~ 5.5 > 2,
it over-damps smaller and lower-frequency motion and under-damps larger and higher-frequency
motion; use a reference close to the expected response (the Strouhal frequency of the wind, an
amplitude of the order of D / 3 at lock-in).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .errors import InputError

#: Published exponents (l, m, n) of P/L = k y^l f^m / T^n.
POWER_LAWS = {
    "noiseux-1991": (2.44, 5.63, 2.76),        # Noiseux 1991
    "kraus-hagedorn-1991": (2.47, 5.38, 2.80),  # Kraus & Hagedorn 1991
    "moecks-schmidt-1989": (2.45, 5.38, 2.4),   # Moecks & Schmidt 1989
    "polimi-2000": (2.43, 5.5, 2.0),            # Politecnico di Milano 2000
    "seppa-1971": (2.5, 5.75, 2.8),             # Seppa 1971
}
LAWS = ("none", "viscous", *POWER_LAWS)


def lilien_constant(diameter_m: float, mass_kg_per_m: float, rts_n: float) -> float:
    """Lilien's normalisation k = D_mm / sqrt(m RTS_kN) of the power-law constant [-]."""
    return diameter_m * 1000.0 / math.sqrt(mass_kg_per_m * rts_n / 1000.0)


@dataclass(frozen=True)
class SelfDamping:
    """Self-damping model of the conductor.

    Parameters
    ----------
    law : str
        "none", "viscous" (then `c_ns_per_m2`), or a power law of `POWER_LAWS`.
    frequency_hz : float
        Reference frequency f_ref of the equivalent damping [Hz] (power laws).
    amplitude_m : float
        Reference antinode amplitude y_ref, zero-to-peak [m] (power laws).
    k : float or None
        Power-law constant in the units of the module docstring; None: Lilien's normalisation.
    c_ns_per_m2 : float
        Viscous damping per unit length [N s/m^2] (law "viscous").
    """

    law: str = "noiseux-1991"
    frequency_hz: float | None = None
    amplitude_m: float | None = None
    k: float | None = None
    c_ns_per_m2: float | None = None

    def __post_init__(self):
        if self.law not in LAWS:
            raise InputError(f"self_damping.law: {self.law!r} is not one of {', '.join(LAWS)}")
        for key in ("frequency_hz", "amplitude_m", "k"):
            value = getattr(self, key)
            if value is not None and not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise InputError(f"self_damping.{key}: must be a number > 0, got {value!r}")
        if self.law == "viscous":
            c = self.c_ns_per_m2
            if c is None or isinstance(c, bool) or not isinstance(c, (int, float)) or not math.isfinite(c) or c < 0:
                raise InputError("self_damping.c_ns_per_m2: law 'viscous' needs a number >= 0 (N s/m^2)")
        elif self.c_ns_per_m2 is not None:
            raise InputError("self_damping.c_ns_per_m2: only allowed with law = 'viscous'")

    def power_per_length(self, amplitude_m, frequency_hz, tension_n, conductor) -> float:
        """P / L [W/m] of the power law at antinode amplitude [m] and frequency [Hz]."""
        l, m, n = POWER_LAWS[self.law]
        k = self.k if self.k is not None else lilien_constant(
            conductor.diameter_m, conductor.mass_kg_per_m, conductor.rts_n)
        return k * amplitude_m**l * frequency_hz**m / (tension_n / 1000.0) ** n

    def equivalent_viscous(self, tension_n, conductor, default_frequency_hz) -> float:
        """Equivalent viscous damping c_eq [N s/m^2] (module docstring)."""
        if self.law == "none":
            return 0.0
        if self.law == "viscous":
            return float(self.c_ns_per_m2)
        f_ref = self.frequency_hz or default_frequency_hz
        y_ref = self.amplitude_m or conductor.diameter_m / 3.0
        power = self.power_per_length(y_ref, f_ref, tension_n, conductor)
        return 4.0 * power / ((2 * math.pi * f_ref) ** 2 * y_ref**2)
