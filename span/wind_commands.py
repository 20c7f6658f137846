"""`stockbridge wind shedding|power|curves|lock-in`: the wind models on the command line."""

from __future__ import annotations

import math
import sys

import numpy as np

from cable.conductor import find_conductor
from cable.errors import InputError
from cable.exact import clamped_frequencies, pinned_frequencies
from cable.grid import wavenumber
from wind.lockin import lock_in_sweep
from wind.power import CURVES, find_curve
from wind.shedding import AEOLIAN_BAND_HZ, STROUHAL_STRANDED, shedding_frequency
from wind.statistics import check_turbulence_intensity

from .commands import Report
from .plots import plot_lock_in, plot_power_curves
from .ranges import parse_values
from .scenario import load_scenario

#: Relative distance of a mode from the shedding frequency within which it is listed as lock-in.
LOCK_IN_TOLERANCE = 0.02


def shedding_command(args) -> Report:
    speeds = parse_values(args.speeds, "--speeds")
    if np.any(speeds <= 0):
        raise InputError("--speeds: wind speeds must be > 0 m/s")
    if args.scenario:
        scenario = load_scenario(args.scenario)
        conductor = scenario.conductor.conductor
        tension, ei, span = scenario.span.tension_n, scenario.conductor.ei_nm2, scenario.span
        band_top = scenario.simulation.max_frequency_hz
    else:
        conductor = find_conductor(args.conductor)
        tension = None if args.tension_rts is None else args.tension_rts * conductor.rts_n
        if tension is not None and not 0 < args.tension_rts <= 1:
            raise InputError(f"--tension-rts: must be in (0, 1], got {args.tension_rts}")
        ei, span, band_top = conductor.ei_max_nm2, None, AEOLIAN_BAND_HZ[1]
    rows, warnings = [], []
    modes = None
    if span is not None:
        fn = clamped_frequencies if span.ends == "clamped" else pinned_frequencies
        top = 1.2 * shedding_frequency(speeds.max(), conductor.diameter_m, args.strouhal)
        count = int(top / (math.sqrt(tension / conductor.mass_kg_per_m) / (2 * span.length_m))) + 2
        modes = fn(count, span.length_m, tension, conductor.mass_kg_per_m, ei)
    for v in speeds:
        f = shedding_frequency(v, conductor.diameter_m, args.strouhal)
        row = {"speed_m_s": float(v), "frequency_hz": float(f)}
        if tension is not None:
            row["loop_length_m"] = float(math.pi / wavenumber(f, tension, conductor.mass_kg_per_m, ei))
        if modes is not None:
            nearest = int(np.argmin(np.abs(modes - f)))
            row["nearest_mode"] = {"n": nearest + 1, "frequency_hz": float(modes[nearest])}
            row["lock_in_modes"] = [int(n + 1) for n in np.nonzero(np.abs(modes / f - 1) <= LOCK_IN_TOLERANCE)[0]]
        if not AEOLIAN_BAND_HZ[0] <= f <= AEOLIAN_BAND_HZ[1]:
            warnings.append(f"{v:g} m/s sheds at {f:.1f} Hz, outside the aeolian band "
                            f"{AEOLIAN_BAND_HZ[0]:g}-{AEOLIAN_BAND_HZ[1]:g} Hz")
        elif f > band_top:
            warnings.append(f"{v:g} m/s sheds at {f:.1f} Hz, above the resolved {band_top:g} Hz")
        rows.append(row)
    for warning in warnings:
        print(f"stockbridge wind shedding: warning: {warning}", file=sys.stderr)
    lines = [f"{conductor.name}, D = {1e3 * conductor.diameter_m:.2f} mm, St = {args.strouhal:g}",
             f"{'V (m/s)':>8} {'f (Hz)':>8}" + (" loop (m)" if tension is not None else "")
             + ("  nearest mode   lock-in modes" if modes is not None else "")]
    for r in rows:
        line = f"{r['speed_m_s']:8.2f} {r['frequency_hz']:8.2f}"
        if "loop_length_m" in r:
            line += f" {r['loop_length_m']:8.3f}"
        if "nearest_mode" in r:
            line += (f"  n={r['nearest_mode']['n']} ({r['nearest_mode']['frequency_hz']:.2f} Hz)"
                     f"   {len(r['lock_in_modes'])} within {100 * LOCK_IN_TOLERANCE:g} %")
        lines.append(line)
    return Report("\n".join(lines), {"conductor": conductor.name, "strouhal": args.strouhal,
                                      "speeds": rows, "warnings": warnings})


def power_command(args) -> Report:
    curve = find_curve(args.curve)
    iv = check_turbulence_intensity(args.turbulence_intensity)
    value = float(curve.reduced_power(args.amplitude_ratio, iv))
    data = {"curve": curve.name, "label": curve.label, "amplitude_ratio": args.amplitude_ratio,
            "convention": curve.convention, "turbulence_intensity": iv, "reduced_power": value,
            "units": "W / (m Hz^3 m^4): P/L = f^3 D^4 fnc"}
    text = (f"{curve.label}: fnc({args.amplitude_ratio:g}, {curve.convention} Y/D) = {value:.5g} "
            f"W/(m Hz^3 m^4); P/L = f^3 D^4 fnc")
    return Report(text, data)


def curves_command(args) -> Report:
    rows = [{"name": c.name, "label": c.label, "convention": c.convention, "range": list(c.range)}
            for c in CURVES.values()]
    if args.plot:
        plot_power_curves(args.plot, list(CURVES.values()))
    lines = [f"{r['name']:<20} {r['convention']:<13} Y/D {r['range'][0]:g}-{r['range'][1]:g}  {r['label']}"
             for r in rows]
    if args.plot:
        lines.append(f"plot written to {args.plot}")
    return Report("\n".join(lines), {"curves": rows})


def lock_in_command(args) -> Report:
    ur = parse_values(args.reduced_velocities, "--reduced-velocities")
    for flag, value in (("--mass-ratio", args.mass_ratio), ("--damping-ratio", args.damping_ratio)):
        if not value > 0:
            raise InputError(f"{flag}: must be > 0, got {value}")
    result = lock_in_sweep(ur, args.mass_ratio, args.damping_ratio)
    if args.plot:
        plot_lock_in(args.plot, [result])
    lines = [f"1-DOF cylinder, m* = {args.mass_ratio:g}, zeta = {args.damping_ratio:g}, St = {result['strouhal']:g}",
             f"{'U_r':>6} {'f/fn':>7} {'A/D':>8}"]
    lines += [f"{u:6.2f} {f:7.3f} {a:8.4f}" for u, f, a in
              zip(result["reduced_velocity"], result["frequency_ratio"], result["amplitude_ratio"])]
    return Report("\n".join(lines), result)


def register_wind(sub):
    p = sub.add_parser("wind", help="vortex shedding, wind power curves, wake-oscillator lock-in",
                       description="Wind models: Strouhal shedding, power curves, lock-in.")
    kinds = p.add_subparsers(dest="kind", required=True, metavar="KIND", parser_class=type(p))
    s = kinds.add_parser("shedding", help="shedding frequency and loop length per wind speed",
                         description="Shedding frequency f = St V / D per wind speed, loop length, "
                                     "and the span modes it locks onto when a scenario is given.")
    s.add_argument("--conductor", default="ACSR Drake")
    s.add_argument("--scenario", help="scenario file: conductor, tension and span from it")
    s.add_argument("--tension-rts", type=float, help="tension as a fraction of RTS (for loop lengths)")
    s.add_argument("--speeds", required=True, help="wind speeds [m/s]: start:stop:count or a,b,c")
    s.add_argument("--strouhal", type=float, default=STROUHAL_STRANDED)
    s.add_argument("--json", action="store_true")
    s.set_defaults(handler=shedding_command)
    w = kinds.add_parser("power", help="reduced wind power fnc of a curve",
                         description="Reduced wind power fnc(Y/D) of a curve, in the curve's own "
                                     "amplitude convention.")
    w.add_argument("--curve", required=True, help=", ".join(CURVES))
    w.add_argument("--amplitude-ratio", type=float, required=True, help="Y/D in the curve's convention")
    w.add_argument("--turbulence-intensity", type=float, default=0.0)
    w.add_argument("--json", action="store_true")
    w.set_defaults(handler=power_command)
    c = kinds.add_parser("curves", help="list (and plot) the power curves",
                         description="All wind power curves with their conventions.")
    c.add_argument("--plot", metavar="FILE")
    c.add_argument("--json", action="store_true")
    c.set_defaults(handler=curves_command)
    lk = kinds.add_parser("lock-in", help="1-DOF cylinder + wake oscillator over reduced velocity",
                          description="Lock-in of a one-DOF cylinder coupled to the wake oscillator.")
    lk.add_argument("--mass-ratio", type=float, default=50.0, help="m / (rho D^2)")
    lk.add_argument("--damping-ratio", type=float, default=0.005)
    lk.add_argument("--reduced-velocities", default="3:8:41", help="U / (f_n D): start:stop:count")
    lk.add_argument("--plot", metavar="FILE")
    lk.add_argument("--json", action="store_true")
    lk.set_defaults(handler=lock_in_command)
