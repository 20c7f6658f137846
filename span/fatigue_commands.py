"""`stockbridge fatigue RESULT.h5`: from recorded clamp strain to damage and life in years."""

from __future__ import annotations

import json
import math
import tomllib
from pathlib import Path

import h5py
import numpy as np

from cable.errors import InputError
from wind.statistics import Weibull, bin_edges, histogram_fractions

from .commands import Report
from .fatigue import (EPRI_ENDURANCE_MPA, YEAR_S, check_strain_limit, constant_amplitude_life, miner_damage,
                      parse_sn, rainflow_cycles, safe_border_line)
from .plots import plot_fatigue
from .results import SWEEP_FORMAT, open_result, read_sweep_records
from .scenario import load_scenario, scenario_from_dict

LOCATIONS = {"strain_lpc": "last point of contact", "strain_89mm": "89 mm (Poffenberger-Swart)"}
HISTOGRAM_BINS = 20


def parse_weibull(text: str) -> Weibull:
    """--wind weibull:shape=K,scale=C."""
    if not text.startswith("weibull:"):
        raise InputError(f"--wind: {text!r} is not weibull:shape=K,scale=C")
    try:
        values = {k.strip(): float(v) for k, v in (item.split("=") for item in text[8:].split(","))}
        return Weibull(shape=values["shape"], scale=values["scale"])
    except (ValueError, KeyError):
        raise InputError(f"--wind: {text!r} is not weibull:shape=K,scale=C") from None


def wind_fraction(args, speed: float) -> tuple[float, str]:
    """Fraction of the year at the run's wind speed, and how it was obtained."""
    half = args.bin_width / 2
    if args.wind:
        w = parse_weibull(args.wind)
        fraction = float(w.cdf(speed + half) - w.cdf(max(speed - half, 0.0)))
        return fraction, f"Weibull k={w.shape:g}, C={w.scale:g} m/s, bin {speed - half:g}-{speed + half:g} m/s"
    if args.wind_histogram:
        speeds, fractions = histogram_fractions(args.wind_histogram)
        edges = bin_edges(speeds)
        k = int(np.searchsorted(edges, speed, side="right") - 1)
        fraction = float(fractions[k]) if 0 <= k < len(fractions) else 0.0
        return fraction, f"histogram {args.wind_histogram}, bin {edges[max(k, 0)]:g}-{edges[min(k + 1, len(edges) - 1)]:g} m/s"
    return 1.0, "no wind distribution given: the run's wind is assumed all year"


def _is_sweep(path) -> bool:
    """True for a stockbridge sweep file (checked without opening run files twice)."""
    try:
        with h5py.File(path, "r") as f:
            return f.attrs.get("format") == SWEEP_FORMAT
    except OSError:
        return False


def read_scenario(handle, path):
    """The scenario a run file was made from (its `scenario` attribute)."""
    try:
        return scenario_from_dict(tomllib.loads(handle.attrs["scenario"]))
    except (KeyError, tomllib.TOMLDecodeError, InputError) as error:
        raise InputError(f"{path}: its scenario attribute cannot be read ({error})") from None


def run_fatigue(result_path, fraction, wind_note, from_s=None, sn=None, strain_limit=150.0,
                strain_convention="zero-to-peak", command="stockbridge fatigue", keep_cycles=False) -> dict:
    """Damage and life at both clamps of a run file (module docstring of span/fatigue.py).

    `fraction` is the fraction of the year the run's wind blows. With keep_cycles the stress
    amplitudes and counts stay in the result (keys "_stress", "_counts") for plotting.
    """
    handle = open_result(result_path, allow_incomplete=True, command=command)
    with handle:
        scenario = read_scenario(handle, result_path)
        time = handle["time"][:]
        if time.size < 3:
            raise InputError(f"{result_path}: too few samples for cycle counting")
        start = from_s if from_s is not None else time[-1] / 2
        window = time >= start
        duration = float(time[window][-1] - time[window][0]) if window.sum() > 1 else 0.0
        if duration <= 0:
            raise InputError(f"--from-s: {start:g} s leaves no record to count (run ends at {time[-1]:g} s)")
        strains = {end: {loc: handle[f"clamps/{end}/{loc}"][:][window] for loc in LOCATIONS}
                   for end in handle["clamps"]}
    cond = scenario.conductor.conductor
    curve = parse_sn(sn) if sn else safe_border_line(cond.layer_count)
    endurance = EPRI_ENDURANCE_MPA["single" if cond.layer_count <= 1 else "multi"]
    clamps = {}
    for end, series in strains.items():
        clamps[end] = {}
        for loc, values in series.items():
            ranges, counts = rainflow_cycles(values)
            stress = cond.outer_modulus_pa * ranges / 2 * 1e-6 / 1e6  # MPa, zero-to-peak
            damage = miner_damage(stress, counts, curve)
            yearly = damage / duration * YEAR_S * fraction
            hist_counts, hist_edges = np.histogram(stress, bins=HISTOGRAM_BINS, weights=counts) if len(stress) \
                else (np.zeros(0), np.zeros(0))
            max_amp = float(np.max(ranges) / 2) if len(ranges) else 0.0
            clamps[end][loc] = {
                "location": LOCATIONS[loc], "counted_cycles": float(np.sum(counts)),
                "max_stress_amplitude_mpa": float(stress.max(initial=0.0)),
                "stress_histogram_mpa": {"edges": hist_edges.tolist(), "cycles": hist_counts.tolist()},
                "damage_in_window": damage, "damage_per_year": yearly,
                "life_years": (1 / yearly) if yearly > 0 else math.inf,
                "above_epri_endurance": bool(stress.max(initial=0.0) > endurance),
                "strain_check": check_strain_limit(max_amp, strain_limit, strain_convention),
            }
            if keep_cycles:
                clamps[end][loc].update(_stress=stress, _counts=counts * YEAR_S * fraction / duration)
    return {"result": str(result_path), "conductor": cond.name, "sn_curve": curve.name, "_curve": curve,
            "epri_endurance_mpa": endurance, "wind_speed_m_s": scenario.wind.speed_m_s if scenario.wind.active else 0.0,
            "time_fraction": fraction, "wind_distribution": wind_note,
            "counting_window_s": [float(start), float(start + duration)],
            "half_cycle_policy": "ASTM E1049: residue counted as half cycles", "clamps": clamps}


def _run_speed(result_path) -> float:
    handle = open_result(result_path, allow_incomplete=True, command="stockbridge fatigue")
    with handle:
        scenario = read_scenario(handle, result_path)
    return scenario.wind.speed_m_s if scenario.wind.active else 0.0


def speed_fractions(args, speeds) -> tuple[np.ndarray, str]:
    """Time fraction of each speed's bin (bins midway between the speeds) from --wind / --wind-histogram."""
    speeds = np.asarray(speeds, dtype=float)
    edges = bin_edges(np.unique(speeds))
    if args.wind:
        w = parse_weibull(args.wind)
        per_bin = np.diff(w.cdf(edges))
        note = f"Weibull k={w.shape:g}, C={w.scale:g} m/s"
    elif args.wind_histogram:
        hist_speeds, hist_fractions = histogram_fractions(args.wind_histogram)
        per_bin = np.array([hist_fractions[(hist_speeds >= lo) & (hist_speeds < hi)].sum()
                            for lo, hi in zip(edges[:-1], edges[1:])])
        note = f"histogram {args.wind_histogram}"
    else:
        raise InputError("--wind: EBM tables and sweeps need a wind distribution (--wind or --wind-histogram)")
    centres = np.unique(speeds)
    return per_bin[np.searchsorted(centres, speeds)], note


def amplitude_tables(path):
    """(label, speeds, frequencies, {end: strain at 89 mm}, conductor) per placement, from an EBM JSON
    table (stockbridge ebm --json) or a sweep file."""
    path = Path(path)
    if path.suffix.lower() == ".json":
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
            scenario = load_scenario(data.get("scenario_path", data["scenario"]))
            tables = []
            for table in data["tables"]:
                rows = table["rows"]
                label = "scenario" if table["distance_m"] is None else f"dampers at {table['distance_m']:g} m"
                tables.append((label, [r["speed_m_s"] for r in rows], [r["frequency_hz"] for r in rows],
                               {e: [r[f"strain_89mm_{e}"] for r in rows] for e in ("A", "B")}))
        except (OSError, ValueError, KeyError, TypeError) as error:
            raise InputError(f"{path}: not an EBM table from stockbridge ebm --json ({error})") from None
        return tables, scenario.conductor.conductor
    attrs, records = read_sweep_records(path)
    scenario = load_scenario(attrs["base"])
    groups = {}
    for r in records:
        if r["status"] != "done":
            continue
        key = json.dumps({k: v for k, v in sorted(r["params"].items()) if k != "wind.speed_m_s"})
        groups.setdefault(key, []).append(r)
    tables = []
    for key, cases in groups.items():
        cases.sort(key=lambda r: r["speed_m_s"])
        tables.append((key, [r["speed_m_s"] for r in cases], [r["dominant_frequency_hz"] for r in cases],
                       {e: [r[f"peak_strain_89mm_{e}"] for r in cases] for e in ("A", "B")}))
    return tables, scenario.conductor.conductor


def table_fatigue_command(args) -> Report:
    """Life per placement from EBM tables or sweep files (span/fatigue.py constant_amplitude_life)."""
    tables, cond = amplitude_tables(args.result)
    curve = parse_sn(args.sn) if args.sn else safe_border_line(cond.layer_count)
    results, lines = [], [f"{args.result}: {cond.name}, {curve.name}, constant amplitude per wind speed"]
    for label, speeds, freqs, strains in tables:
        fractions, note = speed_fractions(args, speeds)
        ends = {end: constant_amplitude_life(speeds, freqs, strain, cond.outer_modulus_pa, curve, fractions)
                for end, strain in strains.items()}
        results.append({"placement": label, "clamps": ends, "wind_distribution": note})
        life = min(e["life_years"] for e in ends.values())
        lines.append(f"{label}: life {'inf' if math.isinf(life) else f'{life:.4g}'} years "
                     f"(A {ends['A']['damage_per_year']:.3g}/yr, B {ends['B']['damage_per_year']:.3g}/yr at 89 mm)")
    return Report("\n".join(lines), {"result": str(args.result), "sn_curve": curve.name, "placements": results,
                                      "amplitude_source": "EBM steady amplitude, or a sweep case's peak (conservative)"})


def fatigue_command(args) -> Report:
    if not args.bin_width > 0:
        raise InputError(f"--bin-width: must be > 0 m/s, got {args.bin_width}")
    if Path(args.result).suffix.lower() == ".json" or _is_sweep(args.result):
        return table_fatigue_command(args)
    fraction, wind_note = wind_fraction(args, _run_speed(args.result))
    data = run_fatigue(args.result, fraction, wind_note, args.from_s, args.sn, args.strain_limit,
                       args.strain_convention, keep_cycles=bool(args.plot))
    curve = data.pop("_curve")
    clamps = data["clamps"]
    if args.plot:
        plot_fatigue(args.plot, curve, {f"{end} {loc}": (c.pop("_stress"), c.pop("_counts"))
                                        for end, locs in clamps.items() for loc, c in locs.items()},
                     data["epri_endurance_mpa"])
    start, stop = data["counting_window_s"]
    speed = data["wind_speed_m_s"]
    lines = [f"{args.result}: {data['conductor']}, {data['sn_curve']}; window {start:.1f}-{stop:.1f} s",
             f"wind {speed:g} m/s, time fraction {fraction:.4g} ({wind_note})",
             f"{'clamp':>5} {'location':<28} {'cycles':>9} {'max sa MPa':>10} {'damage/yr':>10} {'life (yr)':>10}"]
    for end, locs in clamps.items():
        for c in locs.values():
            life = "inf" if math.isinf(c["life_years"]) else f"{c['life_years']:.4g}"
            lines.append(f"{end:>5} {c['location']:<28} {c['counted_cycles']:9.1f} "
                         f"{c['max_stress_amplitude_mpa']:10.3f} {c['damage_per_year']:10.3g} {life:>10}")
    lines.append(f"strain limit {args.strain_limit:g} microstrain ({args.strain_convention}) at 89 mm: "
                 + ", ".join(f"{end} {'ok' if locs['strain_89mm']['strain_check']['within'] else 'EXCEEDED'} "
                             f"({locs['strain_89mm']['strain_check']['value_microstrain']:.1f})"
                             for end, locs in clamps.items()))
    if args.plot:
        lines.append(f"plot written to {args.plot}")
    return Report("\n".join(lines), data)


def register_fatigue(sub):
    p = sub.add_parser("fatigue", help="rainflow, Safe Border Line, Miner: damage and life in years",
                       description="Fatigue damage and life at the clamps: from a run file (rainflow, "
                                   "ASTM E1049), or from an EBM table (stockbridge ebm --json > T.json) or "
                                   "a sweep file (one amplitude per wind speed); CIGRE Safe Border Line or "
                                   "a user S-N curve, Miner's rule, over a wind-speed distribution.")
    p.add_argument("result", help="run file (stockbridge run), sweep file, or EBM table (.json)")
    wind = p.add_mutually_exclusive_group()
    wind.add_argument("--wind", metavar="weibull:shape=K,scale=C", help="Weibull wind-speed distribution")
    wind.add_argument("--wind-histogram", metavar="FILE", help="CSV with speed_m_s and fraction (or hours)")
    p.add_argument("--bin-width", type=float, default=1.0, help="wind-speed bin of a single run [m/s]")
    p.add_argument("--from-s", type=float, help="start of the counting window [s] (default: half the run)")
    p.add_argument("--sn", metavar="a1=..,b1=..[,a2=..,b2=..,knee=..]", help="user S-N curve (MPa, cycles)")
    p.add_argument("--strain-limit", type=float, default=150.0, help="strain limit [microstrain]")
    p.add_argument("--strain-convention", default="zero-to-peak", help="zero-to-peak or peak-to-peak")
    p.add_argument("--plot", metavar="FILE", help="rainflow histogram and S-N diagram")
    p.add_argument("--json", action="store_true")
    p.set_defaults(handler=fatigue_command)
