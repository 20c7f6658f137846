"""Benchmark of the whole main job: `stockbridge run` on the standard span, with HDF5 output.

ACSR Drake, 400 m, 20 % RTS, clamped, EI_max, wake oscillator at every node, one sdm damper per end,
resolved to 150 Hz, 60 s simulated (scenarios/drake-400m-dampers.toml). A 0.2 s warm-up run loads or
compiles the Numba cache first. The last line printed is a JSON object.

    taskset -c 0 python benchmarks/standard_span.py [--seconds S]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import tempfile
import time
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

from span.run import run_scenario  # noqa: E402
from span.scenario import load_scenario  # noqa: E402

SCENARIO = Path(__file__).resolve().parent.parent / "scenarios" / "drake-400m-dampers.toml"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=60.0, help="simulated seconds")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        run_scenario(load_scenario(SCENARIO, ["simulation.duration_s=0.2"]), Path(tmp) / "warm.h5", progress=False)
        scenario = load_scenario(SCENARIO, [f"simulation.duration_s={args.seconds}"])
        start = time.perf_counter()
        summary = run_scenario(scenario, Path(tmp) / "run.h5", progress=False)
        wall = time.perf_counter() - start
        size_mb = (Path(tmp) / "run.h5").stat().st_size / 1e6
    peak_rss_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(json.dumps({"case": "Drake 400 m, 20% RTS, clamped, EI_max, wake oscillator, sdm per end, 150 Hz",
                      "wall_s": wall, "simulated_s": summary["simulated_s"],
                      "real_time_factor": summary["simulated_s"] / wall, "peak_rss_mb": peak_rss_mb,
                      "nodes": summary["grid"]["nodes"], "output_mb": size_mb,
                      "peak_strain_lpc_microstrain": {k: v["peak_strain_lpc_microstrain"]
                                                      for k, v in summary["clamps"].items()}}))


if __name__ == "__main__":
    main()
