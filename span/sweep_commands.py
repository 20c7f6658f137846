"""`stockbridge sweep SWEEP.toml -o SWEEP.h5` on Dask, and `stockbridge compare SWEEP.h5`."""

from __future__ import annotations

import logging
import math
import os
import sys
from collections import defaultdict

import numpy as np
from tqdm import tqdm

from cable.errors import InputError

from .commands import Report
from .plots import plot_compare
from .results import read_sweep_records
from .sweep import SPEED_KEY, SweepFile, case_id, evaluate_case, load_sweep


def _client(args):
    """A Dask client: the scheduler at --scheduler, else a local cluster of --workers processes."""
    from dask.distributed import Client, LocalCluster
    logging.getLogger("distributed").setLevel(logging.ERROR)
    if args.scheduler:
        try:
            return Client(args.scheduler, timeout="10s"), None
        except (OSError, TimeoutError) as error:
            raise InputError(f"--scheduler: cannot reach {args.scheduler} ({error})") from None
    workers = args.workers or os.cpu_count() or 1
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                           silence_logs=logging.ERROR)
    return Client(cluster), cluster


def run_sweep(sweep, output, args, show_progress=None) -> dict:
    """Evaluate every unfinished case of a sweep on Dask, writing each as it completes."""
    from dask.distributed import as_completed
    store = SweepFile(output, sweep)
    done = store.done()
    cases = sweep.cases()
    todo = [params for params in cases if case_id(params) not in done]
    failed = 0
    if todo:
        client, cluster = _client(args)
        try:
            speeds = sweep.speeds()
            futures = [client.submit(evaluate_case, sweep.base, params, sweep.method, sweep.wind_distribution,
                                     speeds, key=f"case-{case_id(params)}", pure=False) for params in todo]
            show = sys.stderr.isatty() if show_progress is None else show_progress
            with tqdm(total=len(todo), unit="case", disable=not show, file=sys.stderr) as bar:
                for future in as_completed(futures):
                    record = future.result()
                    store.write(record)
                    failed += record["status"] != "done"
                    bar.update(1)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    return {"cases": len(cases), "skipped_done": len(cases) - len(todo), "evaluated": len(todo),
            "failed": failed, "output": str(output)}


def sweep_command(args) -> Report:
    if args.workers is not None and args.workers < 1:
        raise InputError(f"--workers: must be >= 1, got {args.workers}")
    sweep = load_sweep(args.sweep)
    summary = run_sweep(sweep, args.output, args)
    text = (f"{args.sweep}: {summary['cases']} cases ({sweep.method}); {summary['skipped_done']} already done, "
            f"{summary['evaluated']} evaluated, {summary['failed']} failed; written: {summary['output']}")
    return Report(text, summary)


def _placements(records, vary):
    """Group done cases by every varied key except the wind speed."""
    keys = [k for k in vary if k != SPEED_KEY]
    groups = defaultdict(list)
    for r in records:
        if r["status"] == "done":
            groups[tuple((k, r["params"][k]) for k in keys)].append(r)
    return keys, groups


def compare_command(args) -> Report:
    attrs, records = read_sweep_records(args.sweep)
    keys, groups = _placements(records, attrs["vary"])
    if not groups:
        raise InputError(f"{args.sweep}: no finished cases to compare")
    ranking = []
    for placement, cases in groups.items():
        cases = sorted(cases, key=lambda r: r.get("speed_m_s", 0.0))
        worst = max(max(r["peak_strain_lpc_A"], r["peak_strain_lpc_B"]) for r in cases)
        damage = [max(r.get("damage_per_year_89mm_A", math.nan), r.get("damage_per_year_89mm_B", math.nan))
                  for r in cases]
        yearly = float(np.nansum(damage)) if any(np.isfinite(damage)) else math.nan
        ranking.append({"placement": dict(placement), "worst_strain_lpc_microstrain": worst,
                        "damage_per_year_89mm": yearly,
                        "life_years": (1 / yearly) if yearly > 0 else (math.inf if yearly == 0 else math.nan),
                        "speeds_m_s": [r.get("speed_m_s") for r in cases],
                        "strain_lpc_by_speed": [max(r["peak_strain_lpc_A"], r["peak_strain_lpc_B"]) for r in cases]})
    if args.by == "life":
        if all(math.isnan(r["life_years"]) for r in ranking):
            raise InputError("--by life: the sweep has no wind_distribution, so no life was computed")
        ranking.sort(key=lambda r: -np.nan_to_num(r["life_years"], nan=-1.0, posinf=1e300))
    else:
        ranking.sort(key=lambda r: r["worst_strain_lpc_microstrain"])
    failed = [{"params": r["params"], "error": r.get("error", "")} for r in records if r["status"] != "done"]
    if args.plot:
        plot_compare(args.plot, keys, ranking)
    lines = [f"{args.sweep}: {len(ranking)} placements ranked by {args.by} ({attrs['method']})"]
    for rank, r in enumerate(ranking[:args.top], 1):
        place = ", ".join(f"{k} = {v}" for k, v in r["placement"].items()) or "(single placement)"
        life = r["life_years"]
        lines.append(f"{rank:3d}. {place}: worst strain {r['worst_strain_lpc_microstrain']:.2f} microstrain"
                     + (f", life {life:.4g} years" if math.isfinite(life) else ""))
    if failed:
        lines.append(f"{len(failed)} failed cases: " + "; ".join(f"{f['params']}: {f['error']}" for f in failed[:3]))
    if args.plot:
        lines.append(f"plot written to {args.plot}")
    return Report("\n".join(lines), {"sweep": str(args.sweep), "by": args.by, "ranking": ranking, "failed": failed})


def register_sweep(sub):
    p = sub.add_parser("sweep", help="evaluate every combination of varied scenario keys on Dask",
                       description="Run a sweep file's cases on a Dask local cluster (workers = cores) or "
                                   "an existing scheduler; each finished case is written at once, and a "
                                   "re-run skips finished cases.")
    p.add_argument("sweep", help="sweep file (TOML)")
    p.add_argument("-o", "--output", required=True, help="sweep results (HDF5)")
    p.add_argument("--workers", type=int, help="local worker processes (default: the number of cores)")
    p.add_argument("--scheduler", metavar="ADDRESS", help="an existing Dask scheduler, e.g. tcp://host:8786")
    p.add_argument("--json", action="store_true")
    p.set_defaults(handler=sweep_command)
    c = sub.add_parser("compare", help="rank the placements of a sweep by worst clamp strain or life",
                       description="Rank placements (all varied keys except the wind speed) by their worst "
                                   "clamp strain, or shortest life, over the wind speeds.")
    c.add_argument("sweep", help="sweep results (HDF5) from stockbridge sweep")
    c.add_argument("--by", choices=["strain", "life"], default="strain")
    c.add_argument("--top", type=int, default=10, help="placements listed")
    c.add_argument("--plot", metavar="FILE")
    c.add_argument("--json", action="store_true")
    c.set_defaults(handler=compare_command)
