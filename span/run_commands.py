"""`stockbridge run SCENARIO` and `stockbridge plot RESULT.h5`."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from cable.errors import InputError

from .commands import Report
from .plots import plot_run
from .results import open_result
from .run import run_scenario
from .scenario import load_scenario


def output_path(args, scenario) -> Path:
    """-o, else [output] path, else results/<scenario name>.h5."""
    if args.output:
        return Path(args.output)
    if scenario.output.path:
        return Path(scenario.output.path)
    return Path("results") / (Path(args.scenario).stem + ".h5")


def run_command(args) -> Report:
    scenario = load_scenario(args.scenario, args.set or ())
    target = output_path(args, scenario)
    summary = run_scenario(scenario, target, progress=None if not args.no_progress else False)
    lines = [f"{args.scenario}: {summary['simulated_s']:.2f} s simulated in {summary['wall_s']:.2f} s wall "
             f"({summary['simulated_s'] / max(summary['wall_s'], 1e-9):.1f}x real time), "
             f"{summary['grid']['nodes']} nodes, dt {summary['grid']['dt_s'] * 1e3:.3f} ms",
             f"wind: {summary['wind']['model']} at {summary['wind']['speed_m_s']:g} m/s",
             f"{'clamp':>5} {'peak lpc':>10} {'rms lpc':>10} {'peak 89mm':>10} {'f dom (Hz)':>11}   (microstrain)"]
    for end, c in summary["clamps"].items():
        lines.append(f"{end:>5} {c['peak_strain_lpc_microstrain']:10.2f} {c['rms_strain_lpc_microstrain']:10.2f} "
                     f"{c['peak_strain_89mm_microstrain']:10.2f} {c['dominant_frequency_hz']:11.2f}")
    for name, d in summary["dampers"].items():
        lines.append(f"damper {name} ({d['model']}, end {d['end']}, {d['distance_m']:g} m): "
                     f"mean power {d['mean_power_w']:.4g} W over the second half")
    e = summary["energy_j"]
    lines.append(f"energy (J): wind {e['wind_input']:.4g} = self-damping {e['self_damping']:.4g} + dampers "
                 f"{e['damper_dissipation']:.4g} + stored change {e['stored_change']:.4g} "
                 f"(residual {e['relative_residual']:.1e})")
    lines.append(f"written: {summary['output']}")
    return Report("\n".join(lines), summary)


def plot_command(args) -> Report:
    handle = open_result(args.result, command="stockbridge plot")
    with handle:
        target = Path(args.output or Path(args.result).with_suffix(".png"))
        time = handle["time"][:]
        if time.size < 2:
            raise InputError(f"{args.result}: fewer than two samples to plot")
        strains = {end: handle[f"clamps/{end}/strain_lpc"][:] for end in handle["clamps"]}
        envelope = handle["envelope"][:]
        x = handle["envelope"].attrs["x_m"]
    plot_run(target, time, strains, x, envelope, str(args.result))
    peaks = {end: float(np.abs(s).max()) for end, s in strains.items()}
    return Report(f"plot written to {target}", {"plot": str(target), "peak_strain_lpc_microstrain": peaks})


def register_run(sub):
    p = sub.add_parser("run", help="run a span scenario and record clamp strain to HDF5",
                       description="Run the coupled span model (conductor, dampers, wind) and write the "
                                   "clamp strains, damper forces, probes and energy to HDF5.")
    p.add_argument("scenario", help="scenario file (TOML)")
    p.add_argument("-o", "--output", help="output file (default: [output] path or results/NAME.h5)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="override a scenario key, e.g. wind.speed_m_s=4 or dampers.0.distance_m=1.1")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--json", action="store_true", help="print the closing summary as JSON")
    p.set_defaults(handler=run_command)
    p = sub.add_parser("plot", help="plot a run file: clamp strain, spectrum, envelope",
                       description="Clamp strain over time, its spectrum, and the displacement envelope.")
    p.add_argument("result", help="HDF5 file written by stockbridge run")
    p.add_argument("-o", "--output", help="figure file (default: RESULT.png)")
    p.add_argument("--json", action="store_true")
    p.set_defaults(handler=plot_command)
