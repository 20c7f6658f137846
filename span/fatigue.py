"""Fatigue of the conductor at the clamps: rainflow counting, S-N curves, Miner's rule, life.

Cycle counting: ASTM E1049 rainflow with the `rainflow` package (iamlikeme/rainflow). Half-cycle
policy: the residue left after the four-point reduction is counted as half cycles (ASTM E1049
section 5.4.4), so a record that is a whole number of steady cycles counts them exactly and no
range is lost at the ends of a finite record.

Stress: sigma_a = E_a eps_a, zero-to-peak, with eps_a the rainflow half-range of the recorded
strain: at the last point of contact from the bending strain; at 89 mm the Poffenberger-Swart
strain of the run file already is sigma_a / E_a (sigma_a = K Y_b, Y_b peak-to-peak).

CIGRE Safe Border Line (EPRI Orange Book 2009, ch. 3; CIGRE WG 22.04), sigma_a in MPa zero-to-peak:
    several aluminium layers:  450 N^-0.2 for N < 1.56e7,  263 N^-0.17 above
    one aluminium layer:       730 N^-0.2 for N < 2e7,     430 N^-0.17 above
The two branches do not meet at the knee (multi-layer: 16.39 MPa and 15.74 MPa at 1.56e7). The line
is taken as written, with a vertical step at the knee: a stress between the two branch values gets
exactly N_knee cycles; above the upper value the first branch applies, below the lower the second.
EPRI endurance limits (often quoted): 22.5 MPa one layer, 8.5 MPa several layers.

Miner's rule: D = sum n_i / N_i; life = 1 / (damage per year).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import rainflow

from cable.errors import InputError, check_positive

#: Seconds per year (365.25 days).
YEAR_S = 365.25 * 86400
#: EPRI endurance limits [MPa] (EPRI Orange Book 2009).
EPRI_ENDURANCE_MPA = {"single": 22.5, "multi": 8.5}


@dataclass(frozen=True)
class SNCurve:
    """Two-branch power-law S-N curve sigma = a1 N^-b1 below the knee, a2 N^-b2 above [MPa]."""

    name: str
    a1: float
    b1: float
    a2: float
    b2: float
    knee_cycles: float

    def __post_init__(self):
        for key in ("a1", "b1", "a2", "b2", "knee_cycles"):
            check_positive(f"--sn {key}", getattr(self, key))

    def stress_mpa(self, cycles):
        """Allowed stress amplitude [MPa] at N cycles."""
        n = np.asarray(cycles, dtype=float)
        return np.where(n < self.knee_cycles, self.a1 * n ** -self.b1, self.a2 * n ** -self.b2)

    def cycles(self, stress_mpa):
        """Allowed cycles N at stress amplitude sigma [MPa] (inverse, vertical step at the knee)."""
        s = np.asarray(stress_mpa, dtype=float)
        upper = self.a1 * self.knee_cycles ** -self.b1
        lower = self.a2 * self.knee_cycles ** -self.b2
        with np.errstate(divide="ignore"):
            n1 = (self.a1 / s) ** (1 / self.b1)
            n2 = (self.a2 / s) ** (1 / self.b2)
        n = np.where(s >= upper, n1, np.where(s <= lower, n2, self.knee_cycles))
        return np.where(s > 0, n, np.inf)


def safe_border_line(layers: int) -> SNCurve:
    """CIGRE Safe Border Line for a conductor with `layers` aluminium layers (module docstring)."""
    if layers <= 1:
        return SNCurve("CIGRE SBL, one layer", 730.0, 0.2, 430.0, 0.17, 2e7)
    return SNCurve("CIGRE SBL, several layers", 450.0, 0.2, 263.0, 0.17, 1.56e7)


def parse_sn(text: str) -> SNCurve:
    """User S-N curve "a1=...,b1=...,a2=...,b2=...,knee=..." (MPa, cycles); one branch: a2/b2 omitted."""
    try:
        values = dict(item.split("=") for item in text.split(","))
        values = {k.strip(): float(v) for k, v in values.items()}
        a1, b1 = values.pop("a1"), values.pop("b1")
        a2, b2 = values.pop("a2", a1), values.pop("b2", b1)
        knee = values.pop("knee", 1e300 if (a2, b2) == (a1, b1) else None)
        if values or knee is None:
            raise ValueError
    except (ValueError, KeyError):
        raise InputError(f"--sn: {text!r} is not a1=..,b1=..[,a2=..,b2=..,knee=..] (MPa, cycles)") from None
    return SNCurve("user", a1, b1, a2, b2, knee)


def rainflow_cycles(series) -> tuple[np.ndarray, np.ndarray]:
    """Rainflow ranges and counts (0.5 for half cycles) of a time series (module docstring)."""
    values = np.asarray(series, dtype=float)
    if values.size < 3 or not np.any(values != values[0]):
        return np.zeros(0), np.zeros(0)
    ranges, counts = [], []
    for rng, _mean, count, _start, _end in rainflow.extract_cycles(values):
        ranges.append(rng)
        counts.append(count)
    return np.asarray(ranges), np.asarray(counts)


def miner_damage(stress_amplitudes_mpa, counts, curve: SNCurve) -> float:
    """Miner's sum D = sum n_i / N_i."""
    if len(counts) == 0:
        return 0.0
    return float(np.sum(np.asarray(counts) / curve.cycles(stress_amplitudes_mpa)))


def check_strain_limit(max_amplitude_microstrain, limit_microstrain, convention):
    """Compare a strain amplitude (zero-to-peak) with a limit given in its stated convention."""
    if convention not in ("zero-to-peak", "peak-to-peak"):
        raise InputError(f"--strain-convention: {convention!r} is not zero-to-peak or peak-to-peak")
    if not (math.isfinite(limit_microstrain) and limit_microstrain > 0):
        raise InputError(f"--strain-limit: must be a number > 0, got {limit_microstrain!r}")
    value = max_amplitude_microstrain * (2 if convention == "peak-to-peak" else 1)
    return {"limit_microstrain": limit_microstrain, "convention": convention, "value_microstrain": value,
            "within": bool(value <= limit_microstrain)}


def constant_amplitude_life(speeds_m_s, frequencies_hz, strain_microstrain, modulus_pa, curve: SNCurve,
                            fractions) -> dict:
    """Yearly damage and life from one steady strain amplitude per wind speed (EBM tables, sweeps).

    damage/year = sum_speeds fraction x f x YEAR_S / N(E_a eps_a): each speed vibrates at its
    frequency with a constant zero-to-peak amplitude for its fraction of the year. Speeds with no
    sustained vibration (nan or 0 strain) add nothing.
    """
    f = np.asarray(frequencies_hz, dtype=float)
    stress = modulus_pa * np.nan_to_num(np.asarray(strain_microstrain, dtype=float)) * 1e-6 / 1e6
    yearly_by_speed = np.asarray(fractions) * f * YEAR_S / curve.cycles(stress)
    yearly = float(np.sum(yearly_by_speed))
    return {"speeds_m_s": np.asarray(speeds_m_s, dtype=float).tolist(), "stress_amplitude_mpa": stress.tolist(),
            "damage_per_year_by_speed": yearly_by_speed.tolist(), "damage_per_year": yearly,
            "life_years": (1 / yearly) if yearly > 0 else math.inf}
