"""Subcommands of the cable model: `conductors` and `modes`.

Each `register_*` adds a subparser whose handler returns a `Report` (text for people, data for
--json). span/cli.py registers them, prints the report and turns InputError into exit status 2.
"""

from __future__ import annotations

import argparse
import math
from dataclasses import dataclass

from cable.conductor import catalogue
from cable.exact import clamped_frequencies, pinned_frequencies
from cable.grid import wavenumber
from cable.strain import resolves_layer

from .scenario import load_scenario


@dataclass
class Report:
    """What a command prints: `text` normally, `data` as JSON with --json."""

    text: str
    data: dict


def positive_int(text: str) -> int:
    """argparse type: a whole number >= 1."""
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a whole number >= 1, got {text!r}")
    return value


def conductors_command(args) -> Report:
    rows = [c.summary() for c in catalogue()]
    lines = [f"{'name':<16} {'D mm':>7} {'m kg/m':>7} {'RTS kN':>7} {'EImin':>8} {'EImax':>8} "
             f"{'d_out mm':>8} {'layers':>6}"]
    for r in rows:
        lines.append(f"{r['name']:<16} {1e3 * r['diameter_m']:7.2f} {r['mass_kg_per_m']:7.3f} "
                     f"{r['rts_n'] / 1e3:7.1f} {r['ei_min_nm2']:8.2f} {r['ei_max_nm2']:8.1f} "
                     f"{1e3 * r['outer_wire_diameter_m']:8.3f} {r['layer_count']:6d}")
    lines.append("EI in N m^2 (EI_min: wires free; EI_max: wires stuck). Sources: stockbridge conductors --json")
    return Report("\n".join(lines), {"conductors": rows})


def register_conductors(sub):
    p = sub.add_parser("conductors", help="list the conductor catalogue",
                       description="List the conductor catalogue (cable/conductors.toml).")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(handler=conductors_command)


def modes_command(args) -> Report:
    scenario = load_scenario(args.scenario)
    model = scenario.build_model()
    cond = scenario.conductor.conductor
    if args.count is None:
        result = model.modes(max_frequency_hz=scenario.simulation.max_frequency_hz, shapes=args.shapes)
    else:
        result = model.modes(count=args.count, shapes=args.shapes)
    frequencies, shapes = (result, None) if not args.shapes else result
    exact_fn = clamped_frequencies if model.ends == "clamped" else pinned_frequencies
    exact = exact_fn(len(frequencies), model.length_m, model.tension_n, model.mass_kg_per_m, model.ei_nm2)
    data = {
        "scenario": str(args.scenario),
        "conductor": cond.name,
        "length_m": model.length_m,
        "tension_n": model.tension_n,
        "ei_nm2": model.ei_nm2,
        "ends": model.ends,
        "grid": {"dx_m": model.dx_m, "intervals": model.intervals, "dt_s": model.grid.dt_s,
                 "boundary_layer_m": model.boundary_layer_m, "resolves_boundary_layer": resolves_layer(model)},
        "modes": [{"n": n + 1, "frequency_hz": float(f), "exact_hz": float(e),
                   "relative_error": float(f / e - 1), "loop_length_m": math.pi / float(
                       wavenumber(f, model.tension_n, model.mass_kg_per_m, model.ei_nm2))}
                  for n, (f, e) in enumerate(zip(frequencies, exact))],
    }
    if shapes is not None:
        data["x_m"] = model.grid.x_m.tolist()
        data["shapes"] = shapes.T.tolist()
    worst = max((abs(m["relative_error"]) for m in data["modes"]), default=0.0)
    lines = [f"{cond.name}, L = {model.length_m:g} m, T = {model.tension_n:.0f} N, EI = {model.ei_nm2:.4g} N m^2, "
             f"{model.ends} ends",
             f"grid: dx = {model.dx_m:.4g} m ({model.intervals} intervals), dt = {model.grid.dt_s:.4g} s",
             f"{'n':>5} {'f (Hz)':>12} {'exact (Hz)':>12} {'error':>9} {'loop (m)':>9}"]
    for m in data["modes"]:
        lines.append(f"{m['n']:5d} {m['frequency_hz']:12.5f} {m['exact_hz']:12.5f} "
                     f"{100 * m['relative_error']:8.3f}% {m['loop_length_m']:9.3f}")
    lines.append(f"{len(frequencies)} modes; largest deviation from the exact "
                 f"{model.ends} beam-string: {100 * worst:.3f} %")
    return Report("\n".join(lines), data)


def register_modes(sub):
    p = sub.add_parser("modes", help="natural frequencies of a scenario's span",
                       description="Natural frequencies (Hz) of the discretised span, lowest first, from "
                                   "the operator the solver uses, with the exact beam-string values.")
    p.add_argument("scenario", help="scenario file (TOML)")
    p.add_argument("--count", type=positive_int, help="number of modes (default: all up to max_frequency_hz)")
    p.add_argument("--shapes", action="store_true", help="include mode shapes in the JSON output")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(handler=modes_command)

