"""Benchmark of an EBM placement study: 50 wind speeds x 100 damper positions, one sdm per end.

ACSR Drake 400 m at 20 % RTS (scenarios/drake-400m-dampers.toml), CIGRE curve, Noiseux self-damping,
dampers as point impedances on the beam-string. One core; the last line printed is JSON.

    taskset -c 0 python benchmarks/ebm_placement.py
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np

from span.ebm import solve_balance
from span.ebm_commands import ebm_input, layout
from span.scenario import load_scenario

SCENARIO = Path(__file__).resolve().parent.parent / "scenarios" / "drake-400m-dampers.toml"


def main():
    scenario = load_scenario(SCENARIO)
    inp = ebm_input(scenario)
    speeds = np.linspace(1.0, 7.0, 50)
    positions = np.linspace(0.3, 3.0, 100)
    solve_balance(inp, speeds[:2], [layout(scenario, p) for p in positions[:2]])  # warm-up
    start = time.perf_counter()
    layouts = [layout(scenario, p) for p in positions]
    result = solve_balance(inp, speeds, layouts)
    wall = time.perf_counter() - start
    worst = np.nanmax(result["strain_lpc_A"], axis=1)
    best = int(np.nanargmin(worst))
    print(json.dumps({"case": "50 speeds x 100 positions, Drake 400 m, sdm per end", "wall_s": wall,
                      "cases": int(result["antinode_m"].size),
                      "max_relative_residual": float(np.nanmax(result["relative_residual"])),
                      "best_distance_m": float(positions[best]),
                      "best_worst_strain_microstrain": float(worst[best])}))


if __name__ == "__main__":
    main()
