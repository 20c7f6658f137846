"""`stockbridge dampers` and `stockbridge damper NAME`: catalogue, resonances, IEC 61897 sweep."""

from __future__ import annotations

import numpy as np

from absorbers.stockbridge import damper_catalogue, find_damper, iec_sweep
from cable.conductor import find_conductor
from cable.errors import InputError

from .commands import Report
from .plots import plot_damper


def dampers_command(args) -> Report:
    rows = [{"name": d.name, "total_mass_kg": d.total_mass_kg, "clamp_mass_kg": d.clamp_mass_kg,
             "symmetric": d.symmetric, "resonances_hz": d.resonances_hz(), "source": d.source}
            for d in damper_catalogue()]
    lines = [f"{'name':<16} {'mass kg':>8}  resonances (Hz), side 1 | side 2"]
    for r in rows:
        res = " | ".join(", ".join(f"{f:.2f}" for f in side) for side in r["resonances_hz"])
        lines.append(f"{r['name']:<16} {r['total_mass_kg']:8.3f}  {res}")
    return Report("\n".join(lines), {"dampers": rows})


def damper_command(args) -> Report:
    if not (np.isfinite(args.velocity) and args.velocity > 0):
        raise InputError(f"--velocity: must be a number > 0 (m/s), got {args.velocity!r}")
    if args.points < 2:
        raise InputError(f"--points: must be at least 2, got {args.points}")
    damper = find_damper(args.name)
    if args.reduced:
        damper = damper.as_reduced()
    conductor = find_conductor(args.conductor)
    freqs, z, power = iec_sweep(damper, conductor.diameter_m, args.velocity, args.points)
    data = {
        "damper": damper.name, "source": damper.source, "total_mass_kg": damper.total_mass_kg,
        "resonances_hz": damper.resonances_hz(),
        "test": {"standard": "IEC 61897 characteristic test (virtual)", "conductor": conductor.name,
                 "band_hz": [float(freqs[0]), float(freqs[-1])], "clamp_velocity_m_s": args.velocity,
                 "velocity_convention": "zero-to-peak"},
        "frequency_hz": freqs.tolist(), "impedance_magnitude_n_s_per_m": np.abs(z).tolist(),
        "impedance_phase_deg": np.degrees(np.angle(z)).tolist(), "power_w": power.tolist(),
    }
    if args.plot:
        plot_damper(args.plot, damper.name, freqs, z, power, damper.resonances_hz())
    lines = [f"{damper.name}: {damper.total_mass_kg:.3f} kg, {'symmetric' if damper.symmetric else 'asymmetric'}",
             "resonances with the clamp fixed (Hz): "
             + " | ".join(", ".join(f"{f:.2f}" for f in side) for side in damper.resonances_hz()),
             f"IEC 61897 sweep for {conductor.name} (D = {1e3 * conductor.diameter_m:.2f} mm): "
             f"{freqs[0]:.1f}-{freqs[-1]:.1f} Hz at {args.velocity:g} m/s (zero-to-peak)",
             f"{'f (Hz)':>8} {'|Z| (N s/m)':>12} {'phase (deg)':>12} {'P (W)':>8}"]
    for k in np.linspace(0, len(freqs) - 1, 15).astype(int):
        lines.append(f"{freqs[k]:8.2f} {abs(z[k]):12.2f} {np.degrees(np.angle(z[k])):12.1f} {power[k]:8.3f}")
    if args.plot:
        lines.append(f"plot written to {args.plot}")
    return Report("\n".join(lines), data)


def register_dampers(sub):
    p = sub.add_parser("dampers", help="list the Stockbridge damper catalogue",
                       description="List the damper catalogue (absorbers/dampers.toml).")
    p.add_argument("--json", action="store_true")
    p.set_defaults(handler=dampers_command)
    p = sub.add_parser("damper", help="resonances and IEC 61897 characteristic test of a damper",
                       description="Resonances (clamp fixed) and the virtual IEC 61897 characteristic "
                                   "test: impedance magnitude and phase and power from 0.18/D to 1.4/D Hz.")
    p.add_argument("name", help="catalogue damper (stockbridge dampers)")
    p.add_argument("--conductor", default="ACSR Drake", help="conductor whose diameter sets the band")
    p.add_argument("--velocity", type=float, default=0.1, help="clamp velocity, zero-to-peak [m/s]")
    p.add_argument("--points", type=int, default=200, help="frequencies in the sweep")
    p.add_argument("--reduced", action="store_true", help="use the one-DOF-per-side model")
    p.add_argument("--plot", metavar="FILE", help="write impedance / phase / power plot")
    p.add_argument("--json", action="store_true")
    p.set_defaults(handler=damper_command)
