"""`stockbridge ebm SCENARIO`: energy balance over wind speeds, placement studies, TB 273 check."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from cable.errors import InputError
from wind.power import find_curve

from .commands import Report
from .ebm import EBMInput, cigre_tb273, solve_balance
from .plots import plot_ebm
from .ranges import parse_values
from .scenario import Scenario, load_scenario

DEFAULT_SPEEDS = "1:7:13"


def ebm_input(scenario: Scenario, curve_name=None, convention="local") -> EBMInput:
    """The EBM's span, wind curve and self-damping from a scenario (curve: --curve, else the
    scenario's power curve, else CIGRE)."""
    cond = scenario.conductor.conductor
    name = curve_name or (scenario.wind.curve if scenario.wind.model == "power-curve" else "cigre")
    return EBMInput(scenario.span.length_m, scenario.span.tension_n, cond.mass_kg_per_m, scenario.conductor.ei_nm2,
                    cond.diameter_m, cond.outer_wire_diameter_m, cond.outer_modulus_pa, cond.ei_min_nm2,
                    find_curve(name), scenario.wind.strouhal, scenario.wind.turbulence_intensity,
                    scenario.self_damping, cond, convention)


def layout(scenario: Scenario, first_distance_m=None) -> dict:
    """{"A": [(damper, distance)], "B": [...]}; with first_distance_m, each end's dampers are shifted
    so that the one nearest the clamp sits there, keeping their spacing."""
    ends = {"A": [], "B": []}
    for d in scenario.dampers:
        ends[d.end].append((d.damper, d.distance_m))
    if first_distance_m is not None:
        for end, items in ends.items():
            if items:
                shift = first_distance_m - min(dist for _, dist in items)
                ends[end] = [(damper, dist + shift) for damper, dist in items]
    return ends


def ebm_command(args) -> Report:
    scenario = load_scenario(args.scenario, args.set or ())
    speeds = parse_values(args.speeds, "--speeds")
    inp = ebm_input(scenario, args.curve, args.wind_power)
    positions = parse_values(args.positions, "--positions") if args.positions else None
    if positions is not None:
        if not scenario.dampers:
            raise InputError("--positions: the scenario has no dampers to move")
        if np.any(positions <= 0) or np.any(positions > scenario.span.length_m / 2):
            raise InputError(f"--positions: distances must lie in (0, {scenario.span.length_m / 2:g}] m")
        layouts = [layout(scenario, p) for p in positions]
    else:
        layouts = [layout(scenario)]
    result = solve_balance(inp, speeds, layouts, args.method, args.damper_damping)
    bare = solve_balance(inp, speeds, {"A": [], "B": []}, args.method) if scenario.dampers else None
    damped_both = bool(layouts[0]["A"]) and bool(layouts[0]["B"])
    tb273 = cigre_tb273(scenario.span.tension_n, inp.mass_kg_per_m, scenario.span.length_m, inp.diameter_m,
                        damped_both)
    tables = []
    for li in range(len(layouts)):
        rows = []
        for si in range(len(speeds)):
            row = {key: (str(value[li, si]) if key == "status" else float(value[li, si]))
                   if np.ndim(value) == 2 else float(value[si]) for key, value in result.items()}
            if bare is not None:
                row["bare_antinode_m"] = float(bare["antinode_m"][0, si])
                row["bare_strain_lpc_A"] = float(bare["strain_lpc_A"][0, si])
            rows.append(row)
        tables.append({"distance_m": None if positions is None else float(positions[li]), "rows": rows})
    data = {"scenario": str(args.scenario), "scenario_path": str(Path(args.scenario).resolve()), "curve": inp.curve.name, "wind_power_convention": args.wind_power,
            "method": args.method, "damper_damping": args.damper_damping, "self_damping": scenario.self_damping.law, "tb273": tb273, "tables": tables,
            "amplitude_convention": "antinode zero-to-peak"}
    if args.plot:
        plot_ebm(args.plot, data, positions, args.strain_limit)
    lines = [f"{args.scenario}: energy balance, {inp.curve.label} ({args.wind_power} convention), "
             f"self-damping {scenario.self_damping.law}, dampers by {args.method}"]
    for table in tables:
        if table["distance_m"] is not None:
            lines.append(f"-- dampers at {table['distance_m']:.3f} m from the clamps")
        lines.append(f"{'V m/s':>6} {'f Hz':>7} {'y0 mm':>8} {'lpc A':>8} {'lpc B':>8} {'89mm A':>8} "
                     f"{'89mm B':>8} {'P dmp W':>8}" + ("  bare y0 mm" if bare is not None else ""))
        for r in table["rows"]:
            lines.append(f"{r['speed_m_s']:6.2f} {r['frequency_hz']:7.2f} {1e3 * r['antinode_m']:8.3f} "
                         f"{r['strain_lpc_A']:8.2f} {r['strain_lpc_B']:8.2f} {r['strain_89mm_A']:8.2f} "
                         f"{r['strain_89mm_B']:8.2f} {r['damper_power_A_w'] + r['damper_power_B_w']:8.4f}"
                         + (f"  {1e3 * r['bare_antinode_m']:10.3f}" if bare is not None else ""))
    lines.append("strains in microstrain (zero-to-peak); y0 antinode zero-to-peak; y0 = 0: not sustained, "
                 "nan: wind above the curve's range")
    lines.append(f"CIGRE TB 273: H/w = {tb273['h_over_w_m']:.0f} m, LD/m = {tb273['ld_over_m_m3_per_kg']:.2f} m^3/kg; "
                 f"{tb273['applies']} limits by terrain 1-4: "
                 + ", ".join(f"{(tb273['damped_limits_m'] if damped_both else tb273['undamped_limits_m'])[c]:.0f}"
                             f" ({'ok' if tb273['within'][c] else 'exceeded'})" for c in ("1", "2", "3", "4")))
    if args.plot:
        lines.append(f"plot written to {args.plot}")
    return Report("\n".join(lines), data)


def register_ebm(sub):
    p = sub.add_parser("ebm", help="energy balance method: steady amplitude and strain per wind speed",
                       description="Energy balance method over wind speeds, with the scenario's dampers "
                                   "as point impedances on the beam-string; optional placement study.")
    p.add_argument("scenario", help="scenario file (TOML)")
    p.add_argument("--speeds", default=DEFAULT_SPEEDS, help="wind speeds [m/s], start:stop:count or a,b,c")
    p.add_argument("--positions", help="distances of the dampers nearest the clamps [m], start:stop:count")
    p.add_argument("--curve", help="wind power curve (default: the scenario's, else cigre)")
    p.add_argument("--wind-power", default="local", choices=["local", "antinode"],
                   help="local (loop-integrated, as the time domain) or antinode convention")
    p.add_argument("--method", default="impedance", choices=["impedance", "sin"],
                   help="damper power: wave solution with point impedances, or the sin(kx) approximation")
    p.add_argument("--damper-damping", default="hysteretic", choices=["hysteretic", "viscous"],
                   help="messenger damping: loss factor, or the modal viscous form of the time domain")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a scenario key")
    p.add_argument("--strain-limit", type=float, default=150.0, help="strain limit marked on plots [microstrain]")
    p.add_argument("--plot", metavar="FILE")
    p.add_argument("--json", action="store_true")
    p.set_defaults(handler=ebm_command)
