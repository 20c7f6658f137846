"""Wind models turned into the numbers the span loop advances (cable/_kernels.py, wind/_kernels.py).

* `wake_oscillator_forcing`: Facchinetti, de Langre & Biolley (2004) wake oscillator at every node,
  Omega = 2 pi St U / D, lift per unit length rho U^2 D C_L0 q / 4, coupling A / D. Published set
  (op. cit., section 4): St = 0.2, eps = 0.3, A = 12, C_L0 = 0.3; for stranded conductors the
  Strouhal number defaults to 0.185 (wind/shedding.py). The initial q is small and random, drawn
  from a seeded generator so that runs are reproducible.
* `power_curve_forcing`: F = c(|A|) x (velocity of the Strouhal-frequency component, wind/_kernels.py)
  with c(a) = 2 P(a) / (w^2 a^2) and P(a) = f^3 D^4 fnc(a/D) of a power curve (wind/power.py); below
  the curve's smallest amplitude the coefficient is held (the curves' finite power at zero amplitude
  would make it infinite).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cable.errors import InputError, check_positive

from ._kernels import WIND_POWER_CURVE, WIND_WAKE
from .power import PowerCurve
from .shedding import STROUHAL_STRANDED, shedding_frequency

#: Air density at 15 C, sea level [kg/m^3] (ISO 2533 standard atmosphere).
AIR_DENSITY = 1.225
#: Facchinetti et al. (2004) published parameters.
WAKE_EPSILON = 0.3
WAKE_A = 12.0
WAKE_CL0 = 0.3
#: Amplitude of the seeded initial wake variable [-].
WAKE_Q0_AMPLITUDE = 0.01
#: Samples of the power-curve coefficient table.
TABLE_POINTS = 512
#: Time constant of the power-curve forcing's phasor filter, in Strouhal periods.
PHASOR_PERIODS = 3.0
#: Smallest amplitude ratio at which the power-curve coefficient is evaluated [-].
MIN_AMPLITUDE_RATIO = 0.01


@dataclass(frozen=True, eq=False)
class NodeForcing:
    """Kernel numbers of a wind model (arrays have one value per grid node, supports included)."""

    model: int
    wake_omega: np.ndarray
    wake_lift: np.ndarray
    wake_q0: np.ndarray
    wake_eps: float = 0.0
    wake_coupling: float = 0.0
    pc_table: np.ndarray = None
    pc_step: float = 1.0
    pc_omega: float = 1.0
    pc_alpha: float = 0.0
    shedding_hz: float = 0.0


@dataclass(frozen=True)
class WakeParameters:
    """Wake-oscillator constants (Facchinetti et al. 2004; St for stranded conductors)."""

    strouhal: float = STROUHAL_STRANDED
    epsilon: float = WAKE_EPSILON
    a: float = WAKE_A
    cl0: float = WAKE_CL0
    air_density: float = AIR_DENSITY

    def __post_init__(self):
        for key in ("strouhal", "epsilon", "a", "cl0", "air_density"):
            check_positive(f"wind.{key}", getattr(self, key))


def _speeds(nodes: int, speed_m_s) -> np.ndarray:
    speeds = np.broadcast_to(np.asarray(speed_m_s, dtype=float), (nodes,)).copy()
    if np.any(~np.isfinite(speeds)) or np.any(speeds < 0):
        raise InputError("wind.speed_m_s: must be finite and >= 0")
    return speeds


def wake_oscillator_forcing(nodes: int, speed_m_s, diameter_m, params=WakeParameters(), seed=1):
    """NodeForcing of the wake oscillator; `speed_m_s` a number or one value per node [m/s]."""
    speeds = _speeds(nodes, speed_m_s)
    rng = np.random.default_rng(seed)
    q0 = WAKE_Q0_AMPLITUDE * rng.standard_normal(nodes)
    q0[[0, -1]] = 0.0
    omega = 2 * math.pi * params.strouhal * speeds / diameter_m
    lift = 0.25 * params.air_density * speeds**2 * diameter_m * params.cl0
    return NodeForcing(WIND_WAKE, omega, lift, q0, params.epsilon, params.a / diameter_m,
                       np.zeros(2), 1.0, 1.0, shedding_frequency(float(speeds.mean()), diameter_m, params.strouhal))


def power_curve_coefficients(curve: PowerCurve, frequency_hz, diameter_m, turbulence_intensity=0.0):
    """Uniform table of c(a) = 2 P(a) / (w^2 a^2) [N s/m^2] over the curve's range, and its step [m]."""
    lo, hi = curve.zero_to_peak_range()
    a_max = hi * diameter_m
    step = a_max / (TABLE_POINTS - 1)
    amplitude = np.maximum(np.arange(TABLE_POINTS) * step, max(lo, MIN_AMPLITUDE_RATIO) * diameter_m)
    power = curve.power_per_length(amplitude, frequency_hz, diameter_m, turbulence_intensity)
    omega = 2 * math.pi * frequency_hz
    return 2 * power / (omega**2 * amplitude**2), step


def power_curve_forcing(nodes: int, curve: PowerCurve, speed_m_s, diameter_m, dt_s, strouhal=STROUHAL_STRANDED,
                        turbulence_intensity=0.0):
    """NodeForcing of the power-curve force at the Strouhal frequency of `speed_m_s` (step dt_s [s])."""
    speed = float(np.mean(_speeds(nodes, speed_m_s)))
    if speed <= 0:
        raise InputError("wind.speed_m_s: power-curve forcing needs a wind speed > 0")
    f = shedding_frequency(speed, diameter_m, strouhal)
    table, step = power_curve_coefficients(curve, f, diameter_m, turbulence_intensity)
    zeros = np.zeros(nodes)
    return NodeForcing(WIND_POWER_CURVE, zeros, zeros, zeros, 0.0, 0.0, table, step, 2 * math.pi * f,
                       dt_s * f / PHASOR_PERIODS, f)
