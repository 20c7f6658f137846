"""Benchmark of the span time loop: compiled (Numba) against its NumPy twin.

ACSR Drake, 400 m, 20 % RTS, clamped, EI_max, grid resolved to 150 Hz, a harmonic point force, 10 s
simulated (the NumPy twin runs a shorter stretch and is scaled: same work per step). One core.

    python benchmarks/cable_kernel.py [--json] [--seconds S]
"""

from __future__ import annotations

import argparse
import json
import os
import time

import numpy as np

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

from cable import _reference  # noqa: E402
from cable.conductor import find_conductor  # noqa: E402
from cable.grid import choose_grid  # noqa: E402
from cable.model import SpanModel  # noqa: E402
from cable.solver import HarmonicForce, SpanSolver  # noqa: E402


def _solver():
    drake = find_conductor("ACSR Drake")
    tension = 0.2 * drake.rts_n
    grid = choose_grid(400.0, tension, drake.mass_kg_per_m, drake.ei_max_nm2, 150.0)
    model = SpanModel(400.0, tension, drake.mass_kg_per_m, drake.ei_max_nm2, "clamped", 0.1, grid)
    return SpanSolver(model, sources=[HarmonicForce(1.234, 20.0, 30.0)])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--seconds", type=float, default=10.0, help="simulated seconds (compiled)")
    args = parser.parse_args()
    solver = _solver()
    solver.advance(10)  # compile / load cache
    steps = int(round(args.seconds / solver.dt))
    start = time.perf_counter()
    solver.advance(steps)
    compiled_wall = time.perf_counter() - start
    twin = _solver()
    numpy_steps = max(steps // 50, 100)
    records = np.zeros((numpy_steps, 0))
    start = time.perf_counter()
    _reference.advance(*twin.kernel_arguments(numpy_steps, records, 0))
    numpy_wall = (time.perf_counter() - start) * steps / numpy_steps
    nodes = solver.model.intervals - 1
    result = {
        "case": "ACSR Drake 400 m, 20% RTS, clamped, EI_max, 150 Hz",
        "nodes": nodes,
        "dx_m": solver.model.dx_m,
        "dt_s": solver.dt,
        "simulated_s": steps * solver.dt,
        "compiled_wall_s": compiled_wall,
        "compiled_node_updates_per_s": nodes * steps / compiled_wall,
        "numpy_wall_s_scaled": numpy_wall,
        "numpy_node_updates_per_s": nodes * steps / numpy_wall,
        "speedup": numpy_wall / compiled_wall,
        "wall_per_simulated_s": compiled_wall / (steps * solver.dt),
    }
    if args.json:
        print(json.dumps(result))
    else:
        for key, value in result.items():
            print(f"{key:30s} {value}")


if __name__ == "__main__":
    main()
