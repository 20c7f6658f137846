"""Sweeps on Dask: cases, resume after a kill, failing cases, bad files, ranking, placement rule."""

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

from cable.errors import InputError
from span.sweep import apply_params, case_id, load_sweep

ROOT = Path(__file__).resolve().parent.parent


def _cli(*args, **kwargs):
    return subprocess.run([sys.executable, "-m", "span.cli", *args], capture_output=True, text=True, **kwargs)


def _sweep_file(tmp_path, vary, method="time-domain", extra=""):
    path = tmp_path / "sweep.toml"
    lines = [f'base = "{ROOT / "scenarios" / "drake-400m-dampers.toml"}"', f'method = "{method}"', extra, "[vary]"]
    lines += [f'"{k}" = {json.dumps(v)}' for k, v in vary.items()]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_cases_are_every_combination_and_ids_stable(tmp_path):
    sweep = load_sweep(_sweep_file(tmp_path, {"dampers.0.distance_m": [0.6, 1.0, 1.4], "wind.speed_m_s": "1:7:4"}))
    cases = sweep.cases()
    assert len(cases) == 12 and len({case_id(c) for c in cases}) == 12
    assert cases[0] == {"dampers.0.distance_m": 0.6, "wind.speed_m_s": 1.0}
    data = apply_params({"dampers": [{"distance_m": 1.0}, {"distance_m": 1.0}]},
                        {"dampers.0.distance_m,dampers.1.distance_m": 2.0})
    assert [d["distance_m"] for d in data["dampers"]] == [2.0, 2.0]


@pytest.mark.parametrize("vary,extra,key", [
    ({"wind.sped_m_s": [1.0]}, "", "vary.wind.sped_m_s"),
    ({"dampers.5.distance_m": [1.0]}, "", "vary.dampers.5.distance_m"),
    ({"wind.speed_m_s": []}, "", "empty list"),
    ({"wind.speed_m_s": "1:7"}, "", "vary.wind.speed_m_s"),
    ({"wind.speed_m_s": "7:1:3"}, "", "vary.wind.speed_m_s"),
    ({"wind.speed_m_s": [3.0]}, 'wind_distribution = "gauss"', "--wind"),
    ({"wind.speed_m_s": [3.0]}, 'colour = "red"', "colour"),
])
def test_bad_sweep_files_are_refused(tmp_path, vary, extra, key):
    path = _sweep_file(tmp_path, vary, extra=extra)
    with pytest.raises(InputError, match=key.replace(".", r"\.")):
        load_sweep(path)
    out = _cli("sweep", str(path), "-o", str(tmp_path / "o.h5"))
    assert out.returncode == 2 and out.stderr.count("\n") == 1 and "Traceback" not in out.stderr


def test_failing_case_is_recorded_and_the_rest_complete(tmp_path):
    path = _sweep_file(tmp_path, {"simulation.dt_s": [1e-4, 1e-2], "simulation.duration_s": [0.3]})
    out = tmp_path / "s.h5"
    result = _cli("sweep", str(path), "-o", str(out), "--workers", "1", "--json")
    assert result.returncode == 0, result.stderr
    summary = json.loads(result.stdout)
    assert summary["evaluated"] == 2 and summary["failed"] == 1
    with h5py.File(out, "r") as f:
        status = {json.loads(g.attrs["params"])["simulation.dt_s"]: (g.attrs["status"], g.attrs["error"])
                  for g in f["cases"].values()}
    assert status[1e-4][0] == "done"
    assert status[1e-2][0] == "failed" and "simulation.dt_s" in status[1e-2][1]
    ranked = json.loads(_cli("compare", str(out), "--json").stdout)
    assert len(ranked["failed"]) == 1 and len(ranked["ranking"]) == 1


def test_killed_sweep_keeps_finished_cases_and_resumes(tmp_path):
    path = _sweep_file(tmp_path, {"wind.speed_m_s": [2.0, 2.5, 3.0, 3.5, 4.0, 4.5], "simulation.duration_s": [4.0]})
    out = tmp_path / "s.h5"
    proc = subprocess.Popen([sys.executable, "-m", "span.cli", "sweep", str(path), "-o", str(out), "--workers", "1"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True)
    deadline = time.time() + 120
    done = 0
    while time.time() < deadline and done < 2:
        time.sleep(0.5)
        try:
            with h5py.File(out, "r") as f:
                done = len(f["cases"])
        except (OSError, KeyError):
            pass
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)
    with h5py.File(out, "r") as f:
        finished = {k: g.attrs["peak_strain_lpc_A"] for k, g in f["cases"].items()}
    assert 2 <= len(finished) < 6
    result = _cli("sweep", str(path), "-o", str(out), "--workers", "1", "--json")
    summary = json.loads(result.stdout)
    assert summary["skipped_done"] == len(finished) and summary["evaluated"] == 6 - len(finished)
    with h5py.File(out, "r") as f:
        assert len(f["cases"]) == 6
        for key, peak in finished.items():  # not recomputed: the same values
            assert f["cases"][key].attrs["peak_strain_lpc_A"] == peak


def test_ebm_placement_sweep_best_distance_follows_the_placement_rule(tmp_path):
    # loop lengths over 1-7 m/s for Drake at 20 % RTS: l = c / (2 f), f = 0.185 V / D;
    # rule x = l_min l_max / (l_min + l_max) (shared/reference/physics.md, section 4)
    c = math.sqrt(0.2 * 140.1e3 / 1.628)
    loops = [c / (2 * 0.185 * v / 0.02814) for v in (1.0, 7.0)]
    rule = loops[0] * loops[1] / sum(loops)
    path = _sweep_file(tmp_path, {"dampers.0.distance_m,dampers.1.distance_m": "0.3:3.0:28",
                                  "wind.speed_m_s": "1:7:13"}, method="ebm",
                       extra='wind_distribution = "weibull:shape=2,scale=4"')
    out = tmp_path / "e.h5"
    assert _cli("sweep", str(path), "-o", str(out), "--workers", "1").returncode == 0
    ranked = json.loads(_cli("compare", str(out), "--json", "--plot", str(tmp_path / "c.png")).stdout)["ranking"]
    best = ranked[0]["placement"]["dampers.0.distance_m,dampers.1.distance_m"]
    assert rule == pytest.approx(1.25, abs=0.01)
    assert best == pytest.approx(rule, abs=0.15)
    by_life = json.loads(_cli("compare", str(out), "--by", "life", "--json").stdout)["ranking"]
    assert all(np.isfinite(r["life_years"]) for r in by_life[:3]) and (tmp_path / "c.png").exists()


def test_compare_refuses_foreign_and_truncated(tmp_path):
    foreign = tmp_path / "f.h5"
    with h5py.File(foreign, "w") as f:
        f["x"] = [1]
    truncated = tmp_path / "t.h5"
    truncated.write_bytes(b"\x89HDF\r\n\x1a\n" + b"\0" * 100)
    for path in (foreign, truncated, tmp_path / "none.h5"):
        out = _cli("compare", str(path))
        assert out.returncode == 2 and out.stderr.count("\n") == 1 and "Traceback" not in out.stderr


def test_sweep_on_an_existing_scheduler(tmp_path):
    from dask.distributed import LocalCluster
    cluster = LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None)
    try:
        path = _sweep_file(tmp_path, {"wind.speed_m_s": [3.0, 4.0]}, method="ebm")
        out = tmp_path / "s.h5"
        result = _cli("sweep", str(path), "-o", str(out), "--scheduler", cluster.scheduler_address, "--json")
        assert result.returncode == 0, result.stderr
        assert json.loads(result.stdout)["evaluated"] == 2
    finally:
        cluster.close()
    bad = _cli("sweep", str(path), "-o", str(tmp_path / "b.h5"), "--scheduler", "tcp://127.0.0.1:9")
    assert bad.returncode == 2 and "--scheduler" in bad.stderr
