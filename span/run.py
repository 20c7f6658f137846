"""The coupled span run: scenario -> model, dampers, wind -> compiled loop in chunks -> HDF5.

Conductor, dampers (absorbers/state_space.py) and wake oscillators (wind/forcing.py) advance together
in one compiled loop (cable/_kernels.py); Python runs between chunks only to write them, update the
progress bar and check the solution. Strain outputs are linear functionals of the nodal displacements
(cable/strain.py):

    strain_lpc  = 1e6 (d / 2) y''(0)                      (boundary-layer relation, any grid)
    yb_89mm     = y(89 mm) relative to the clamp
    strain_89mm = 1e6 2 K y_b / E_a                       (Poffenberger-Swart, K with EI_min)
"""

from __future__ import annotations

import contextlib
import json
import math
import signal
import sys
import threading
import time
from dataclasses import dataclass

import numpy as np
from tqdm import tqdm

from absorbers.state_space import damper_attachment
from cable.errors import InputError
from cable.grid import wavenumber
from cable.solver import SpanSolver
from cable.strain import (clamp_curvature_functional, poffenberger_swart_constant,
                          ps_displacement_functional, resolves_layer)
from wind.forcing import power_curve_forcing, wake_oscillator_forcing
from wind.power import find_curve

from .recording import Recorder
from .scenario import Scenario

CLAMPS = ("A", "B")
#: Largest displacement accepted before a run is stopped as blown up, in conductor diameters.
BLOW_UP_DIAMETERS = 50.0
#: Samples kept (per clamp) for the dominant frequency of the closing summary.
SPECTRUM_SAMPLES = 1 << 15


class BlowUp(RuntimeError):
    """The solution stopped being finite or physical."""


@contextlib.contextmanager
def _deferred_interrupt():
    """Turn SIGINT into a flag checked between chunks (a signal inside the compiled loop would
    otherwise surface as a SystemError from the dispatcher). Outside the main thread: no change."""
    flag = threading.Event()
    if threading.current_thread() is not threading.main_thread():
        yield flag
        return
    previous = signal.signal(signal.SIGINT, lambda signum, frame: flag.set())
    try:
        yield flag
    finally:
        signal.signal(signal.SIGINT, previous)


@dataclass
class RunSetup:
    """Everything a run needs, built once from the scenario."""

    scenario: Scenario
    solver: SpanSolver
    names: list[str]
    probe_positions: list[float]
    record_every: int
    strain_scale: float
    ps_scale: float


def _probe_positions(scenario: Scenario, model) -> list[float]:
    if scenario.output.probes_m:
        return list(scenario.output.probes_m)
    length = model.length_m
    loop = math.pi / float(wavenumber(scenario.reference_frequency_hz(), model.tension_n, model.mass_kg_per_m,
                                      model.ei_nm2))
    positions = [length / 2] + [k * loop for k in (1, 2, 3)] + [length - k * loop for k in (1, 2, 3)]
    return sorted(p for p in set(positions) if 0 < p < length)


def _wind_forcing(scenario: Scenario, model):
    wind = scenario.wind
    if not wind.active:
        return None
    nodes = model.intervals + 1
    d = scenario.conductor.conductor.diameter_m
    if wind.model == "wake-oscillator":
        return wake_oscillator_forcing(nodes, wind.speed_m_s, d, wind.wake_parameters(), scenario.simulation.seed)
    return power_curve_forcing(nodes, find_curve(wind.curve), wind.speed_m_s, d, model.grid.dt_s,
                               wind.strouhal, wind.turbulence_intensity)


def build_run(scenario: Scenario) -> RunSetup:
    """Model, attachments, outputs and sampling of a scenario."""
    model = scenario.build_model()
    cond = scenario.conductor.conductor
    dt = model.grid.dt_s
    attachments = [damper_attachment(d.damper, d.position_m(model.length_m), dt, d.name) for d in scenario.dampers]
    functionals, names = [], []
    for end in CLAMPS:
        functionals.append(clamp_curvature_functional(model, end))
        names.append(f"clamps/{end}/strain_lpc")
        functionals.append(ps_displacement_functional(model, end))
        names.append(f"clamps/{end}/yb_89mm")
    probes = _probe_positions(scenario, model)
    for x in probes:
        functionals.append(model.interpolation(x))
    width = max(len(w) for _, w in functionals)
    rec_nodes = np.zeros((len(functionals), width), dtype=np.int64)
    rec_weights = np.zeros((len(functionals), width))
    for q, (nodes, weights) in enumerate(functionals):
        rec_nodes[q, :len(nodes)] = nodes
        rec_weights[q, :len(weights)] = weights
    rate = scenario.output.sample_rate_hz or 4 * scenario.simulation.max_frequency_hz
    record_every = max(1, int(round(1.0 / (rate * dt))))
    solver = SpanSolver(model, attachments=attachments, outputs=(rec_nodes, rec_weights),
                        record_every=record_every, wind=_wind_forcing(scenario, model),
                        track_envelope=scenario.output.envelope)
    if scenario.wind.active and scenario.wind.model == "power-curve":
        _seed_standing_wave(solver, scenario)
    k_ps = poffenberger_swart_constant(cond.outer_modulus_pa, cond.outer_wire_diameter_m, model.tension_n,
                                       cond.ei_min_nm2)
    return RunSetup(scenario, solver, names, probes, record_every,
                    strain_scale=1e6 * cond.outer_wire_diameter_m / 2,
                    ps_scale=1e6 * 2 * k_ps / cond.outer_modulus_pa)


#: Amplitude of the standing wave that starts a power-curve run, in conductor diameters (the force
#: is proportional to the velocity, so a span at rest would stay at rest).
SEED_AMPLITUDE_D = 0.01


def _seed_standing_wave(solver: SpanSolver, scenario: Scenario):
    """Start from the sine standing wave nearest the Strouhal frequency, 0.01 D antinode, with the
    forcing's phasor set to it."""
    model = solver.model
    cond = scenario.conductor.conductor
    f = scenario.reference_frequency_hz()
    k = float(wavenumber(f, model.tension_n, model.mass_kg_per_m, model.ei_nm2))
    n = max(1, int(round(k * model.length_m / math.pi)))
    x = model.grid.x_m
    shape = SEED_AMPLITUDE_D * cond.diameter_m * np.sin(n * math.pi * x / model.length_m)
    solver.set_initial(shape)
    solver.wind_state_a[3:3 + len(shape)] = shape  # phasor of y = shape cos(w t)


def _check(solver: SpanSolver, diameter_m: float):
    """Raise BlowUp with the simulated time and place if the displacement is not finite or physical."""
    y = solver.displacement()
    bad = ~np.isfinite(y) | (np.abs(y) > BLOW_UP_DIAMETERS * diameter_m)
    if np.any(bad):
        node = int(np.argmax(bad))
        x = solver.model.grid.x_m[node]
        raise BlowUp(f"numerical blow-up at t = {solver.time_s:.4f} s, x = {x:.2f} m "
                     f"(displacement {y[node]:.3g} m; limit {BLOW_UP_DIAMETERS:g} D)")


def _energies(solver: SpanSolver, damper_names) -> tuple[dict, dict]:
    """Cumulative energies [J] and the energy delivered to each damper (attachments come first)."""
    dissipated = solver.point_energy[:len(damper_names), 1] - solver.point_energy[:len(damper_names), 0]
    energy = {"time": solver.time_s, "wind_input": float(solver.energy[2]), "self_damping": float(solver.energy[1]),
              "damper_dissipation": float(dissipated.sum()), "stored": float(solver.stored_energy())}
    return energy, dict(zip(damper_names, dissipated.tolist()))


def run_scenario(scenario: Scenario, output_path, progress: bool | None = None) -> dict:
    """Run a scenario, write its HDF5 file, and return the closing summary (module docstring)."""
    setup = build_run(scenario)
    solver = setup.solver
    model = solver.model
    dt = model.grid.dt_s
    steps_total = int(round(scenario.simulation.duration_s / dt))
    rows_per_chunk = max(1, int(round(scenario.output.chunk_s / (dt * setup.record_every))))
    damper_names = [d.name for d in scenario.dampers]
    recorder = Recorder(output_path, scenario.text, CLAMPS, damper_names, setup.probe_positions,
                        model.grid.x_m, rows_per_chunk)
    stats = _Stats(CLAMPS, scenario.simulation.duration_s / 2, dt * setup.record_every)
    stored0 = solver.stored_energy()
    show = sys.stderr.isatty() if progress is None else progress
    bar = tqdm(total=steps_total, unit="sim s", unit_scale=dt, disable=not show, file=sys.stderr,
               bar_format="{l_bar}{bar}| {n:.1f}/{total:.1f} sim s [{elapsed}<{remaining}{postfix}]")
    wall0 = time.perf_counter()
    halves = []
    try:
        with _deferred_interrupt() as interrupted:
            _advance_chunks(setup, recorder, stats, bar, steps_total, rows_per_chunk * setup.record_every,
                            damper_names, interrupted, halves)
    except BlowUp as error:
        bar.close()
        recorder.close_incomplete(str(error))
        raise InputError(f"{error}; partial results in {recorder.path}") from None
    except KeyboardInterrupt:
        bar.close()
        recorder.close_incomplete(f"interrupted at t = {solver.time_s:.3f} s")
        print(f"stockbridge run: interrupted at t = {solver.time_s:.3f} s; partial results in {recorder.path}",
              file=sys.stderr)
        raise
    bar.close()
    wall = time.perf_counter() - wall0
    energy, damper_energy = _energies(solver, damper_names)
    summary = _summary(setup, stats, energy, damper_energy, halves[0] if halves else None, stored0, wall,
                       output_path)
    recorder.finish(json.dumps(summary))
    return summary


def _advance_chunks(setup, recorder, stats, bar, steps_total, steps_per_chunk, damper_names, interrupted,
                    halves):
    """The chunk loop: advance, check, write, report progress; stop on a deferred SIGINT.

    `halves` receives the cumulative energies at the first chunk end past half the duration.
    """
    solver = setup.solver
    dt = solver.model.grid.dt_s
    nodes = solver.model.intervals + 1
    half_time = setup.scenario.simulation.duration_s / 2
    diameter = setup.scenario.conductor.conductor.diameter_m
    wall0 = time.perf_counter()
    done = 0
    while done < steps_total:
        if interrupted.is_set():
            raise KeyboardInterrupt
        steps = min(steps_per_chunk, steps_total - done)
        steps -= steps % setup.record_every
        if steps == 0:
            break
        rows = steps // setup.record_every
        records = np.zeros((rows, solver.rec_nodes.shape[0]))
        forces = np.zeros((rows, solver.n_points))
        t = solver.time_s + dt * setup.record_every * np.arange(1, rows + 1)
        solver.advance(steps, records, 0, forces)
        done += steps
        _check(solver, diameter)
        series = _series(setup, records, forces, damper_names)
        stats.add(t, series)
        energy, damper_energy = _energies(solver, damper_names)
        if not halves and solver.time_s >= half_time:
            halves.append((energy, damper_energy))
        recorder.write_chunk(t, series, energy, damper_energy,
                             solver.envelope[3:3 + nodes] if solver.envelope.size else None)
        bar.update(steps)
        bar.set_postfix_str(f", {solver.time_s / max(time.perf_counter() - wall0, 1e-9):.1f}x real time")


def _series(setup: RunSetup, records, forces, damper_names) -> dict:
    series = {}
    for q, name in enumerate(setup.names):
        end = name.split("/")[1]
        if name.endswith("strain_lpc"):
            series[name] = setup.strain_scale * records[:, q]
        else:
            series[name] = records[:, q]
            series[f"clamps/{end}/strain_89mm"] = setup.ps_scale * records[:, q]
    series["probes/displacement"] = records[:, len(setup.names):]
    for p, name in enumerate(damper_names):
        series[f"dampers/{name}/clamp_force"] = forces[:, p]
    return series


class _Stats:
    """Running peak and second-half RMS of the clamp strains, and a bounded tail for the spectrum."""

    def __init__(self, clamps, steady_from_s, sample_dt):
        self.clamps, self.steady_from, self.sample_dt = clamps, steady_from_s, sample_dt
        self.peak = {c: 0.0 for c in clamps}
        self.peak_89 = {c: 0.0 for c in clamps}
        self.sum_sq = {c: 0.0 for c in clamps}
        self.count = 0
        self.tail = {c: np.zeros(0) for c in clamps}

    def add(self, t, series):
        steady = t >= self.steady_from
        for c in self.clamps:
            s = series[f"clamps/{c}/strain_lpc"]
            self.peak[c] = max(self.peak[c], float(np.abs(s).max(initial=0.0)))
            self.peak_89[c] = max(self.peak_89[c], float(np.abs(series[f"clamps/{c}/strain_89mm"]).max(initial=0.0)))
            self.sum_sq[c] += float(np.sum(s[steady] ** 2))
            self.tail[c] = np.concatenate([self.tail[c], s])[-SPECTRUM_SAMPLES:]
        self.count += int(steady.sum())

    def dominant_hz(self, clamp) -> float:
        s = self.tail[clamp] - self.tail[clamp].mean()
        if len(s) < 8 or not np.any(s):
            return 0.0
        spectrum = np.abs(np.fft.rfft(s * np.hanning(len(s))))
        freqs = np.fft.rfftfreq(len(s), self.sample_dt)
        return float(freqs[np.argmax(spectrum[1:]) + 1])


def _summary(setup, stats, energy, damper_energy, half_energy, stored0, wall, output_path) -> dict:
    scenario = setup.scenario
    solver = setup.solver
    duration = solver.time_s
    clamps = {}
    for c in CLAMPS:
        clamps[c] = {"peak_strain_lpc_microstrain": stats.peak[c],
                     "rms_strain_lpc_microstrain": math.sqrt(stats.sum_sq[c] / max(stats.count, 1)),
                     "peak_strain_89mm_microstrain": stats.peak_89[c],
                     "dominant_frequency_hz": stats.dominant_hz(c)}
    dampers = {}
    for d in scenario.dampers:
        start = half_energy[1][d.name] if half_energy else 0.0
        start_t = half_energy[0]["time"] if half_energy else 0.0
        dampers[d.name] = {"model": d.damper.name, "end": d.end, "distance_m": d.distance_m,
                           "mean_power_w": (damper_energy[d.name] - start) / max(duration - start_t, 1e-12),
                           "energy_j": damper_energy[d.name]}
    exchange = energy["wind_input"] - energy["self_damping"] - energy["damper_dissipation"]
    change = energy["stored"] - stored0
    scale = max(abs(energy["wind_input"]), abs(energy["self_damping"]) + abs(energy["damper_dissipation"]),
                abs(change), 1e-300)
    model = solver.model
    return {
        "output": str(output_path), "simulated_s": duration, "wall_s": wall,
        "grid": {"dx_m": model.dx_m, "dt_s": model.grid.dt_s, "nodes": model.intervals + 1,
                 "resolves_boundary_layer": resolves_layer(model)},
        "wind": {"model": scenario.wind.model if scenario.wind.active else "none",
                 "speed_m_s": scenario.wind.speed_m_s},
        "clamps": clamps, "dampers": dampers,
        "energy_j": {"wind_input": energy["wind_input"], "self_damping": energy["self_damping"],
                     "damper_dissipation": energy["damper_dissipation"], "stored_change": change,
                     "relative_residual": (change - exchange) / scale},
    }

