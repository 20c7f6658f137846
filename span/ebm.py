"""Energy balance method (EBM): the steady aeolian amplitude at which wind power equals dissipation.

For a wind speed V the conductor vibrates at the Strouhal frequency f = St V / D in a standing wave
of antinode amplitude y0 (zero-to-peak). The amplitude solves

    P_wind(y0) = P_self(y0) + P_dampers(y0)

* Wind (wind/power.py), two conventions:
  "local" (default): each element takes the curve at its own amplitude, P_wind = L f^3 D^4 <fnc(y0
  |sin| / D)> averaged over a loop -- the convention of the time-domain power-curve forcing
  (wind/forcing.py), so that the two methods are compared on the same input;
  "antinode": the industry shortcut P_wind = L f^3 D^4 fnc(y0 / D).
  Below the curve's smallest amplitude the power falls as a^2 (the forcing's constant coefficient).
* Self-damping (cable/damping.py): the power law at y0 (span-average convention), or for law
  "viscous" exactly c w^2 y0^2 L / 4.
* Dampers: the end of the span is solved as a beam-string wave problem with each damper a point
  impedance Z (absorbers/stockbridge.py), so the phase at the damper and the wave it reflects are
  right. With e^{i w t}, near a clamp at x = 0 and dampers at x_1 < ... < x_n:
      region between supports/dampers: y = a e^{ikx} + b e^{-ikx} + c e^{-q (x - x_left)} + d e^{q (x - x_right)}
      beyond the last damper:          y = e^{ikx} + R e^{-ikx} + E e^{-q (x - x_n)}   (incident wave 1)
      clamp: y = y' = 0; each damper: y, y', y'' continuous, EI [y'''] = -i w Z y(x_j)
  with k from m w^2 = T k^2 + EI k^4 and q^2 = T / EI + k^2. The span's antinode amplitude is
  y0 = a_inc (1 + |R|) and each end absorbs P = Re(Z) w^2 |y(x_j)|^2 / 2 (checked against the
  wave's energy flux (1 - |R|^2) w k (T + 2 EI k^2) / 2). The simple "sin" method instead takes
  y(x_j) = y0 sin(k x_j) for comparison.
The clamp curvature y''(0) and the displacement at 89 mm come from the same end solution.

The balance is solved for all cases at once by bisection on log y0 (vectorised), to a relative
residual far below 1e-6. Where dissipation exceeds the wind at every amplitude the vibration is not
sustained (y0 = 0); where the wind still wins at the curve's largest amplitude no balance exists
within its range (y0 = nan, status says so).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cable.errors import InputError
from cable.grid import wavenumber
from cable.strain import PS_DISTANCE_M, poffenberger_swart_constant
from wind.forcing import MIN_AMPLITUDE_RATIO
from wind.power import PowerCurve
from wind.shedding import shedding_frequency

#: Loop-average quadrature points of the "local" wind-power convention.
LOOP_POINTS = 64
#: Bisection steps on log y0 (each halves the bracket's log-width).
BISECTION_STEPS = 80


def reduced_power_extended(curve: PowerCurve, y_over_d):
    """fnc at zero-to-peak ratios; quadratic below the curve's range, nan above it."""
    lo, hi = curve.zero_to_peak_range()
    lo = max(lo, MIN_AMPLITUDE_RATIO)
    x = np.asarray(y_over_d, dtype=float)
    inside = np.clip(x, lo, hi)
    value = curve.reduced_power_zero_to_peak(inside)
    value = np.where(x < lo, value * (x / lo) ** 2, value)
    return np.where(x > hi * (1 + 1e-12), np.nan, value)


def wind_power(curve: PowerCurve, y0, frequency_hz, diameter_m, length_m, convention="local",
               turbulence_intensity=0.0):
    """P_wind [W] of the whole span at antinode amplitude y0 [m] (module docstring)."""
    y0 = np.asarray(y0, dtype=float)
    factor = curve.turbulence_multiplier(turbulence_intensity)
    if convention == "antinode":
        fnc = reduced_power_extended(curve, y0 / diameter_m)
    elif convention == "local":
        theta = (np.arange(LOOP_POINTS) + 0.5) * (np.pi / 2) / LOOP_POINTS
        shape = np.sin(theta)
        fnc = np.mean(reduced_power_extended(curve, y0[..., None] / diameter_m * shape), axis=-1)
    else:
        raise InputError(f"--wind-power: {convention!r} is not 'local' or 'antinode'")
    return length_m * frequency_hz**3 * diameter_m**4 * fnc * factor


def _basis(s, x, left, right):
    """Values and x-derivatives 0..3 of the four region basis functions at x (broadcast over cases).

    The outer region (right = None) has no growing term: its fourth function is identically zero.
    """
    ik, q = s
    growing = np.exp(q * (x - right)) if right is not None else np.zeros_like(q)
    funcs = [(ik, np.exp(ik * x)), (-ik, np.exp(-ik * x)), (-q, np.exp(-q * (x - left))), (q, growing)]
    return np.stack([np.stack([v * r**d for r, v in funcs], axis=-1) for d in range(4)], axis=-2)


def end_solution(k, q, ei, omega, positions, impedances):
    """Wave problem at one end (module docstring), batched over cases.

    k, q, omega: (C,) arrays; positions: (C, n) sorted distances from the clamp [m]; impedances:
    (C, n) complex Z [N s/m]. Returns R (C,), y at each damper (C, n), y''(0) and y(89 mm) (C,), all
    for an incident wave of unit amplitude.
    """
    k = np.asarray(k, dtype=complex)
    q = np.asarray(q, dtype=complex)
    cases = k.shape[0]
    positions = np.asarray(positions, dtype=float).reshape(cases, -1) if np.size(positions) else np.zeros((cases, 0))
    impedances = np.asarray(impedances, dtype=complex).reshape(positions.shape)
    n = positions.shape[1]
    size = 4 * n + 2
    a = np.zeros((cases, size, size), dtype=complex)
    rhs = np.zeros((cases, size), dtype=complex)
    s = (1j * k[:, None], q[:, None])
    edges = np.concatenate([np.zeros((cases, 1)), positions], axis=1)

    def region(r, x):
        """Basis rows (C, 4 derivs, 4 funcs) of region r (0..n-1 inner, n outer) at x (C,)."""
        left = edges[:, r:r + 1]
        right = edges[:, r + 1:r + 2] if r < n else None
        return _basis(s, x[:, None], left, right)[:, 0]

    # clamp: y(0) = y'(0) = 0 (region 0; the outer region when there is no damper)
    b0 = region(0, np.zeros(cases))
    for d in range(2):
        if n:
            a[:, d, 0:4] = b0[:, d]
        else:  # unknowns R, E of the outer region; the incident wave goes to the right-hand side
            a[:, d, 0], a[:, d, 1] = b0[:, d, 1], b0[:, d, 2]
            rhs[:, d] = -b0[:, d, 0]
    for j in range(n):
        x = positions[:, j]
        left = region(j, x)          # region j ends at damper j
        right = region(j + 1, x)     # next region (outer when j = n-1)
        lcols = slice(4 * j, 4 * j + 4)
        for d in range(3):           # y, y', y'' continuous: left - right = 0
            a[:, 2 + 4 * j + d, lcols] = left[:, d]
        # shear: EI (y'''_right - y'''_left) + i w Z y = 0
        a[:, 5 + 4 * j, lcols] = -ei * left[:, 3] + 1j * (omega * impedances[:, j])[:, None] * left[:, 0]
        if j < n - 1:
            rcols = slice(4 * (j + 1), 4 * (j + 1) + 4)
            for d in range(3):
                a[:, 2 + 4 * j + d, rcols] = -right[:, d]
            a[:, 5 + 4 * j, rcols] = ei * right[:, 3]
        else:                         # outer region: unknowns R, E; incident e^{ikx} known
            for d in range(3):
                a[:, 2 + 4 * j + d, 4 * n] = -right[:, d, 1]
                a[:, 2 + 4 * j + d, 4 * n + 1] = -right[:, d, 2]
                rhs[:, 2 + 4 * j + d] = right[:, d, 0]
            a[:, 5 + 4 * j, 4 * n] = ei * right[:, 3, 1]
            a[:, 5 + 4 * j, 4 * n + 1] = ei * right[:, 3, 2]
            rhs[:, 5 + 4 * j] = -ei * right[:, 3, 0]
    coeffs = np.linalg.solve(a, rhs[..., None])[..., 0]
    reflection = coeffs[:, 4 * n]
    y_dampers = np.stack([np.sum(region(j, positions[:, j])[:, 0] * coeffs[:, 4 * j:4 * j + 4], axis=-1)
                          for j in range(n)], axis=-1) if n else np.zeros((cases, 0), dtype=complex)
    xb = np.full(cases, PS_DISTANCE_M)
    if n:
        first = coeffs[:, 0:4]
        curvature = np.sum(region(0, np.zeros(cases))[:, 2] * first, axis=-1)
        inner = positions[:, 0] > PS_DISTANCE_M
        y_b = np.where(inner, np.sum(region(0, xb)[:, 0] * first, axis=-1), np.nan)
    else:
        outer = np.stack([np.ones(cases), coeffs[:, 0], coeffs[:, 1]], axis=-1)
        b = region(0, np.zeros(cases))
        curvature = np.sum(b[:, 2, :3] * outer, axis=-1)
        y_b = np.sum(region(0, xb)[:, 0, :3] * outer, axis=-1)
    return reflection, y_dampers, curvature, y_b


def energy_flux(omega, k, tension_n, ei_nm2):
    """Energy flux [W] of a travelling wave of unit amplitude: w k (T + 2 EI k^2) / 2."""
    return 0.5 * omega * k * (tension_n + 2 * ei_nm2 * k * k)


@dataclass(frozen=True)
class EBMInput:
    """The span and wind of an energy balance (SI units)."""

    length_m: float
    tension_n: float
    mass_kg_per_m: float
    ei_nm2: float
    diameter_m: float
    outer_wire_diameter_m: float
    outer_modulus_pa: float
    ei_min_nm2: float
    curve: PowerCurve
    strouhal: float
    turbulence_intensity: float
    self_damping: object
    conductor: object
    convention: str = "local"


def solve_balance(inp: EBMInput, speeds_m_s, end_dampers, method="impedance", damper_damping="hysteretic"):
    """Steady amplitudes for every wind speed and damper layout.

    end_dampers: {"A": [(damper, distance_m), ...], "B": [...]}, or a list of such layouts (one
    per placement); every layout is solved at every speed. `damper_damping`: the dampers' messenger
    damping, "hysteretic" (loss factor) or "viscous" (the modal viscous form the time domain uses).
    Returns a dict of arrays shaped (layouts, speeds).
    """
    layouts = end_dampers if isinstance(end_dampers, list) else [end_dampers]
    speeds = np.asarray(speeds_m_s, dtype=float)
    if np.any(~np.isfinite(speeds)) or np.any(speeds <= 0):
        raise InputError("--speeds: wind speeds must be finite and > 0 m/s")
    f = shedding_frequency(speeds, inp.diameter_m, inp.strouhal)
    omega = 2 * np.pi * f
    k = wavenumber(f, inp.tension_n, inp.mass_kg_per_m, inp.ei_nm2)
    q = np.sqrt(inp.tension_n / inp.ei_nm2 + k * k)
    nl, ns = len(layouts), len(speeds)
    # per end and layout: damper power per unit incident amplitude^2, reflection, clamp quantities
    ends = {}
    for end in ("A", "B"):
        counts = {len(layout.get(end, [])) for layout in layouts}
        if len(counts) != 1:
            raise InputError("dampers: every layout must have the same number of dampers at each end")
        n = counts.pop()
        pos = np.zeros((nl, ns, n))
        z = np.zeros((nl, ns, n), dtype=complex)
        for li, layout in enumerate(layouts):
            for j, (damper, distance) in enumerate(sorted(layout.get(end, []), key=lambda d: d[1])):
                pos[li, :, j] = distance
                z[li, :, j] = damper.impedance(f, damper_damping)
        kk = np.broadcast_to(k, (nl, ns)).reshape(-1)
        qq = np.broadcast_to(q, (nl, ns)).reshape(-1)
        ww = np.broadcast_to(omega, (nl, ns)).reshape(-1)
        pos, z = pos.reshape(nl * ns, n), z.reshape(nl * ns, n)
        r, yd, curv, yb = end_solution(kk, qq, inp.ei_nm2, ww, pos, z)
        zr = z.real
        if method == "impedance":
            absorbed = 0.5 * np.sum(zr * ww[:, None] ** 2 * np.abs(yd) ** 2, axis=-1)  # per a_inc^2
            scale = 1 + np.abs(r)                                                       # y0 / a_inc
            power_per_y0sq = absorbed / scale**2
        elif method == "sin":
            sin_kx = np.sin(kk.real[:, None] * pos)
            power_per_y0sq = 0.5 * np.sum(zr * ww[:, None] ** 2 * sin_kx**2, axis=-1)
            scale = np.full(kk.shape, 2.0)
        else:
            raise InputError(f"--method: {method!r} is not 'impedance' or 'sin'")
        ends[end] = {"power_per_y0sq": power_per_y0sq.reshape(nl, ns), "scale": scale.reshape(nl, ns),
                     "curvature": (curv / scale).reshape(nl, ns), "y_b": (yb / scale).reshape(nl, ns),
                     "reflection": np.abs(r).reshape(nl, ns)}
    damper_coeff = ends["A"]["power_per_y0sq"] + ends["B"]["power_per_y0sq"]

    def residual(y0):
        wind = wind_power(inp.curve, y0, f, inp.diameter_m, inp.length_m, inp.convention, inp.turbulence_intensity)
        selfd = self_damping_power(inp, y0, f)
        return wind - selfd - damper_coeff * y0**2, wind

    lo = np.full((nl, ns), 1e-6 * inp.diameter_m)
    hi = np.full((nl, ns), inp.curve.zero_to_peak_range()[1] * inp.diameter_m)
    r_lo, _ = residual(lo)
    r_hi, _ = residual(hi)
    solvable = (r_lo > 0) & (r_hi < 0)
    quiet = r_lo <= 0   # dissipation exceeds the wind at every amplitude: no sustained vibration
    for _ in range(BISECTION_STEPS):
        mid = np.sqrt(lo * hi)
        r_mid, _ = residual(mid)
        up = r_mid > 0
        lo = np.where(up, mid, lo)
        hi = np.where(up, hi, mid)
    y0 = np.where(solvable, np.sqrt(lo * hi), np.where(quiet, 0.0, np.nan))
    res, wind = residual(np.where(solvable, y0, inp.diameter_m))
    k_ps = poffenberger_swart_constant(inp.outer_modulus_pa, inp.outer_wire_diameter_m, inp.tension_n,
                                       inp.ei_min_nm2)
    out = {"speed_m_s": speeds, "frequency_hz": f, "antinode_m": y0,
           "wind_power_w": np.where(solvable, wind, np.nan),
           "relative_residual": np.where(solvable, np.abs(res) / np.abs(wind), np.nan),
           "status": np.where(solvable, "balanced", np.where(quiet, "not sustained", "above the curve's range"))}
    for end in ("A", "B"):
        e = ends[end]
        out[f"strain_lpc_{end}"] = 1e6 * inp.outer_wire_diameter_m / 2 * np.abs(e["curvature"]) * y0
        out[f"strain_89mm_{end}"] = 1e6 * 2 * k_ps * np.abs(e["y_b"]) * y0 / inp.outer_modulus_pa
        out[f"damper_power_{end}_w"] = e["power_per_y0sq"] * y0**2
        out[f"reflection_{end}"] = e["reflection"]
    out["self_damping_w"] = self_damping_power(inp, np.where(solvable, y0, 0.0), f)
    return out


def self_damping_power(inp: EBMInput, y0, frequency_hz):
    """P_self [W] of the span (module docstring)."""
    sd = inp.self_damping
    if sd.law == "none":
        return np.zeros_like(np.asarray(y0, dtype=float))
    if sd.law == "viscous":
        return 0.25 * sd.c_ns_per_m2 * (2 * np.pi * frequency_hz) ** 2 * np.asarray(y0) ** 2 * inp.length_m
    return inp.length_m * sd.power_per_length(np.asarray(y0), frequency_hz, inp.tension_n, inp.conductor)


def cigre_tb273(tension_n, mass_kg_per_m, length_m, diameter_m, damped: bool) -> dict:
    """CIGRE TB 273 safe design tension check for single conductors (physics.md, section 5)."""
    hw = tension_n / (mass_kg_per_m * 9.80665)
    ldm = length_m * diameter_m / mass_kg_per_m
    undamped = {str(c): v for c, v in zip(range(1, 5), (1000.0, 1125.0, 1225.0, 1425.0))}
    damped_limits = {str(c): ct / ldm**0.12 for c, ct in zip(range(1, 5), (2615.0, 2780.0, 2860.0, 3030.0))}
    applies = "damped (dampers at both ends)" if damped else "undamped"
    limits = damped_limits if damped else undamped
    return {"h_over_w_m": hw, "ld_over_m_m3_per_kg": ldm, "undamped_limits_m": undamped,
            "damped_limits_m": damped_limits, "damped_formula_valid": ldm < 15.0, "applies": applies,
            "within": {c: hw <= lim for c, lim in limits.items()}}

