"""Sweeps: every combination of varied scenario keys, evaluated on Dask, recorded case by case.

Sweep file (TOML):

    base = "drake-400m-dampers.toml"     scenario file, relative to the sweep file
    method = "time-domain"               or "ebm"
    wind_distribution = "weibull:shape=2,scale=4"    optional: yearly damage and life per case
    [vary]
    "dampers.0.distance_m" = [0.6, 1.0, 1.4]
    "wind.speed_m_s" = "1:7:13"          start:stop:count (inclusive) or a list

Key paths are dotted, list items by index (span/scenario.py set_key); a key naming several paths
separated by commas sets all of them to the same value ("dampers.0.distance_m,dampers.1.distance_m"
moves both dampers together). Each path is checked against
the base scenario with its first value when the file is read; each case is fully validated where
it runs, and a case that fails is recorded with its error without stopping the others.

Every finished case is written at once to SWEEP.h5 as /cases/<id> (id: a hash of its parameters)
with its parameters, status, error, peak and RMS clamp strains, dominant frequency and, with a wind
distribution, yearly damage at 89 mm. Re-running the sweep skips cases whose status is "done".
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import tempfile
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np
import tomli_w

from cable.errors import InputError
from wind.statistics import bin_edges

from .ebm import solve_balance
from .ebm_commands import ebm_input, layout
from .fatigue import YEAR_S, safe_border_line
from .fatigue_commands import parse_weibull, run_fatigue
from .ranges import parse_values
from .results import SWEEP_FORMAT
from .run import run_scenario
from .scenario import read_scenario_data, scenario_from_dict, set_key

METHODS = ("time-domain", "ebm")
SPEED_KEY = "wind.speed_m_s"


@dataclass(frozen=True)
class Sweep:
    """A validated sweep: base scenario data, method, varied keys and their values."""

    base_path: Path
    base: dict
    method: str
    vary: dict
    wind_distribution: str | None

    def cases(self) -> list[dict]:
        """Every combination of the varied values, as {key path: value}."""
        keys = list(self.vary)
        return [dict(zip(keys, combo)) for combo in itertools.product(*(self.vary[k] for k in keys))]

    def speeds(self) -> np.ndarray | None:
        return np.asarray(self.vary[SPEED_KEY], dtype=float) if SPEED_KEY in self.vary else None


def case_id(params: dict) -> str:
    """Stable identifier of a case from its parameters."""
    text = json.dumps(params, sort_keys=True, default=float)
    return hashlib.sha1(text.encode()).hexdigest()[:16]


def _deep_copy(data):
    return json.loads(json.dumps(data))


def _python(value):
    """numpy scalars -> plain Python numbers (for TOML, JSON and hashing)."""
    return value.item() if isinstance(value, np.generic) else value


def apply_params(data: dict, params: dict) -> dict:
    """Set every (comma-separated) key path of `params` in a parsed scenario."""
    for key, value in params.items():
        for path in key.split(","):
            set_key(data, path.strip(), value)
    return data


def load_sweep(path) -> Sweep:
    """Read and validate a sweep file (module docstring); InputError naming the key on any problem."""
    path = Path(path)
    data = read_scenario_data(path)
    allowed = ("base", "method", "vary", "wind_distribution")
    for key in data:
        if key not in allowed:
            raise InputError(f"{key}: unknown sweep key; allowed: {', '.join(allowed)}")
    if not isinstance(data.get("base"), str):
        raise InputError("base: missing (the scenario file to vary, relative to the sweep file)")
    base_path = (path.parent / data["base"]).resolve()
    base = read_scenario_data(base_path)
    method = data.get("method", "time-domain")
    if method not in METHODS:
        raise InputError(f"method: {method!r} is not one of {', '.join(METHODS)}")
    vary_table = data.get("vary")
    if not isinstance(vary_table, dict) or not vary_table:
        raise InputError("vary: missing or empty (a table of key paths and their values)")
    vary = {}
    for key, raw in vary_table.items():
        if isinstance(raw, str):
            values = [float(v) for v in parse_values(raw, f"vary.{key}")]
        elif isinstance(raw, list):
            if not raw:
                raise InputError(f"vary.{key}: empty list")
            values = raw
        else:
            raise InputError(f"vary.{key}: must be a list or start:stop:count, got {raw!r}")
        trial = _deep_copy(base)
        try:
            apply_params(trial, {key: _python(values[0])})
            scenario_from_dict(trial)
        except InputError as error:
            raise InputError(f"vary.{key}: {error}") from None
        vary[key] = [_python(v) for v in values]
    distribution = data.get("wind_distribution")
    if distribution is not None:
        parse_weibull(distribution)
    return Sweep(base_path, base, method, vary, distribution)


def evaluate_case(base: dict, params: dict, method: str, wind_distribution, speeds) -> dict:
    """Run one case (in a worker). Returns its metrics, or status "failed" with the error."""
    record = {"id": case_id(params), "params": params, "status": "done", "error": ""}
    try:
        data = apply_params(_deep_copy(base), params)
        scenario = scenario_from_dict(data, tomli_w.dumps(data))
        fraction = _bin_fraction(wind_distribution, speeds, scenario)
        record.update(_time_domain(scenario, fraction) if method == "time-domain" else _ebm(scenario, fraction))
    except Exception as error:  # a failing case is recorded, not fatal (module docstring)
        record.update(status="failed", error=f"{type(error).__name__}: {error}".splitlines()[0])
    return record


def _bin_fraction(distribution, speeds, scenario) -> float | None:
    """Fraction of the year in the case's wind-speed bin (bins around the sweep's speeds)."""
    if distribution is None:
        return None
    weibull = parse_weibull(distribution)
    speed = scenario.wind.speed_m_s
    centres = np.unique(speeds) if speeds is not None else np.array([speed])
    edges = bin_edges(centres) if len(centres) > 1 else np.array([max(speed - 0.5, 0), speed + 0.5])
    k = int(np.clip(np.searchsorted(edges, speed, side="right") - 1, 0, len(edges) - 2))
    return float(weibull.cdf(edges[k + 1]) - weibull.cdf(edges[k]))


def _time_domain(scenario, fraction) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "case.h5"
        summary = run_scenario(scenario, out, progress=False)
        metrics = {"speed_m_s": scenario.wind.speed_m_s, "dominant_frequency_hz":
                   summary["clamps"]["A"]["dominant_frequency_hz"]}
        for end, c in summary["clamps"].items():
            metrics[f"peak_strain_lpc_{end}"] = c["peak_strain_lpc_microstrain"]
            metrics[f"rms_strain_lpc_{end}"] = c["rms_strain_lpc_microstrain"]
            metrics[f"peak_strain_89mm_{end}"] = c["peak_strain_89mm_microstrain"]
        if fraction is not None:
            fatigue = run_fatigue(out, fraction, "sweep bin", command="stockbridge sweep")
            for end, locs in fatigue["clamps"].items():
                metrics[f"damage_per_year_89mm_{end}"] = locs["strain_89mm"]["damage_per_year"]
    return metrics


def _ebm(scenario, fraction) -> dict:
    result = solve_balance(ebm_input(scenario), [scenario.wind.speed_m_s], layout(scenario))
    metrics = {"speed_m_s": scenario.wind.speed_m_s, "dominant_frequency_hz": float(result["frequency_hz"][0])}
    cond = scenario.conductor.conductor
    curve = safe_border_line(cond.layer_count)
    for end in ("A", "B"):
        lpc = float(result[f"strain_lpc_{end}"][0, 0])
        ps = float(result[f"strain_89mm_{end}"][0, 0])
        metrics[f"peak_strain_lpc_{end}"] = lpc
        metrics[f"rms_strain_lpc_{end}"] = lpc / math.sqrt(2)
        metrics[f"peak_strain_89mm_{end}"] = ps
        if fraction is not None:
            stress = cond.outer_modulus_pa * ps * 1e-6 / 1e6
            rate = metrics["dominant_frequency_hz"] / float(curve.cycles(stress)) if math.isfinite(ps) else math.nan
            metrics[f"damage_per_year_89mm_{end}"] = rate * YEAR_S * fraction
    return metrics


class SweepFile:
    """SWEEP.h5: one group per finished case, opened and closed for every write."""

    def __init__(self, path, sweep: Sweep):
        self.path = Path(path)
        try:
            with h5py.File(self.path, "a") as f:
                if "format" in f.attrs and f.attrs["format"] != SWEEP_FORMAT:
                    raise InputError(f"{self.path}: not a stockbridge sweep file")
                f.attrs.update({"format": SWEEP_FORMAT, "base": str(sweep.base_path), "method": sweep.method,
                                "vary": json.dumps(sweep.vary)})
                f.require_group("cases")
        except OSError as error:
            raise InputError(f"-o: cannot write {self.path} ({error})") from None

    def done(self) -> set[str]:
        with h5py.File(self.path, "r") as f:
            return {k for k, g in f["cases"].items() if g.attrs.get("status") == "done"}

    def write(self, record: dict):
        with h5py.File(self.path, "a") as f:
            cases = f["cases"]
            if record["id"] in cases:
                del cases[record["id"]]
            g = cases.create_group(record["id"])
            g.attrs["params"] = json.dumps(record["params"])
            for key, value in record.items():
                if key not in ("id", "params"):
                    g.attrs[key] = value
