"""The coupled span run: equivalences, energy, strain, damper effect, HDF5 layout, bundled scenarios."""

import json
import math
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

from span.run import build_run, run_scenario
from span.scenario import load_scenario, scenario_from_dict

SCENARIOS = sorted(Path("scenarios").glob("*.toml"))
BASE = Path("scenarios/drake-400m.toml")


def _scenario(path=BASE, *settings):
    return load_scenario(path, settings)


def _run(tmp_path, name, *settings, path=BASE):
    out = tmp_path / f"{name}.h5"
    summary = run_scenario(_scenario(path, *settings), out, progress=False)
    return summary, h5py.File(out, "r")


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_every_bundled_scenario_runs(tmp_path, path):
    summary, f = _run(tmp_path, path.stem, "simulation.duration_s=0.5", path=path)
    with f:
        assert f.attrs["complete"] and f["time"].shape[0] > 10
    assert abs(summary["energy_j"]["relative_residual"]) < 1e-8


def test_no_wind_massless_dampers_equal_bare_run(tmp_path):
    # massless limit: sdm side 1 with mass, inertia and stiffness all scaled by 1e-9 (same resonances,
    # forces 1e-9 of the real damper); distance-0 damper: at the support node
    scale = 1e-9
    light = {"clamp_mass_kg": 0.0, "sides": [dict(mass_kg=2.65 * scale, cg_offset_m=0.0163,
                                                  inertia_kg_m2=0.00841 * scale, length_m=0.15,
                                                  messenger_ei_nm2=7.7945 * scale,
                                                  messenger_loss_factor=0.077)] * 2}
    cases = {"bare": [], "light": [{"distance_m": 1.25, "end": "A", **light}],
             "at-clamp": [{"model": "sdm", "distance_m": 0.0, "end": "A"}]}
    results = {}
    for name, dampers in cases.items():
        data = {"conductor": {"name": "drake"}, "span": {"length_m": 40.0, "tension_rts": 0.2},
                "simulation": {"duration_s": 0.3}, "dampers": dampers,
                "wind": {"model": "none"}}
        scenario = scenario_from_dict(data)
        setup = build_run(scenario)
        model = setup.solver.model
        setup.solver.set_initial(0.005 * np.sin(7 * np.pi * model.grid.x_m / model.length_m))
        records = setup.solver.advance(2000)
        results[name] = records
    assert np.max(np.abs(results["light"] - results["bare"])) < 1e-6 * np.abs(results["bare"]).max()
    assert np.array_equal(results["at-clamp"], results["bare"])


def test_recorded_clamp_strain_of_a_mode_matches_epri(drake):
    # free single-mode standing wave on the default grid: strain amplitude = pi d sqrt(m/EI) f y0
    scenario = _scenario(BASE, "wind.model=none", "span.length_m=60.0")
    setup = build_run(scenario)
    solver, model = setup.solver, setup.solver.model
    f, shapes = model.modes(count=8, shapes=True)
    y0 = 0.004
    solver.set_initial(y0 * shapes[:, 7])
    records = solver.advance(4000)
    strain = setup.strain_scale * records[:, setup.names.index("clamps/A/strain_lpc")]
    epri = 1e6 * math.pi * drake.outer_wire_diameter_m * math.sqrt(drake.mass_kg_per_m / model.ei_nm2) * f[7] * y0
    assert np.abs(strain).max() == pytest.approx(epri, rel=0.02)


def test_damper_per_end_lowers_peak_strain_threefold(tmp_path):
    bare, f1 = _run(tmp_path, "bare")
    damped, f2 = _run(tmp_path, "damped", path=Path("scenarios/drake-400m-dampers.toml"))
    f1.close(), f2.close()
    for end in ("A", "B"):
        ratio = (bare["clamps"][end]["peak_strain_lpc_microstrain"]
                 / damped["clamps"][end]["peak_strain_lpc_microstrain"])
        assert ratio >= 3.0
    assert bare["clamps"]["A"]["dominant_frequency_hz"] == pytest.approx(0.185 * 3 / 0.02814, rel=0.02)
    assert all(d["mean_power_w"] > 0 for d in damped["dampers"].values())
    e = damped["energy_j"]
    assert abs(e["relative_residual"]) < 0.01


def test_hdf5_layout(tmp_path):
    _, f = _run(tmp_path, "layout", "simulation.duration_s=1.0", "output.chunk_s=0.25",
                path=Path("scenarios/drake-400m-dampers.toml"))
    with f:
        assert f.attrs["complete"] and f.attrs["software_version"] and f.attrs["created"]
        assert "duration_s = 1.0" in f.attrs["scenario"]
        for end in ("A", "B"):
            for key, units in (("strain_lpc", "microstrain"), ("strain_89mm", "microstrain"), ("yb_89mm", "m")):
                ds = f[f"clamps/{end}/{key}"]
                assert ds.attrs["units"] == units and ds.shape == f["time"].shape
                assert ds.dims[0][0] == f["time"] and ds.compression == "gzip"
                assert "convention" in ds.attrs
        assert f["time"].attrs["units"] == "s" and f["time"].dtype == np.float64
        assert set(f["dampers"]) == {"A0", "B1"} and f["dampers/A0/clamp_force"].attrs["units"] == "N"
        assert f["probes/displacement"].shape[1] == len(f["probes/displacement"].attrs["positions_m"])
        assert f["energy/time"].shape[0] == 4 and f["envelope"].shape == f["envelope"].attrs["x_m"].shape
        summary = json.loads(f.attrs["summary"])
        assert set(summary["clamps"]) == {"A", "B"}
        dt = np.diff(f["time"][:])
        assert np.allclose(dt, dt[0])


def _cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "span.cli", *args], capture_output=True, text=True, cwd=cwd)


def test_run_and_plot_cli(tmp_path):
    out = tmp_path / "r.h5"
    result = _cli("run", str(BASE), "-o", str(out), "--set", "simulation.duration_s=0.5", "--json")
    assert result.returncode == 0, result.stderr
    summary = json.loads(result.stdout)
    assert summary["output"] == str(out) and out.exists()
    assert not Path(str(out) + ".partial").exists()
    figure = tmp_path / "r.png"
    assert _cli("plot", str(out), "-o", str(figure)).returncode == 0 and figure.stat().st_size > 10_000


@pytest.mark.parametrize("text,keys", [
    ("[conductor]\nname='drake'\n[span]\nlength_m=400.0\ntension_rts=0.2\n[[dampers]]\nmodel='sdm'\n"
     "distance_m=250.0\nend='A'\n", ["dampers.0.distance_m"]),
    ("[conductor]\nname='drake'\n[span]\nlength_m=400.0\ntension_rts=0.2\n[[dampers]]\nmodel='sdm'\n"
     "distance_m=1.0\n[[dampers]]\nmodel='sdm'\ndistance_m=1.05\n", ["same place"]),
    ("[conductor]\nname='drake'\n[span]\nlength_m=400.0\ntension_rts=0.2\n[[dampers]]\nmodel='nope'\n"
     "distance_m=1.0\nend='C'\ncolour=1\n[wind]\nspeed_m_s='fast'\n",
     ["dampers.0.model", "dampers.0.end", "dampers.0.colour", "wind.speed_m_s"]),
    ("[span]\nlength_m=400.0\n", ["conductor: missing section", "span"]),
])
def test_bad_scenarios_list_every_problem_and_write_nothing(tmp_path, text, keys):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    out = tmp_path / "out.h5"
    result = _cli("run", str(path), "-o", str(out))
    assert result.returncode == 2 and result.stderr.count("\n") == 1 and "Traceback" not in result.stderr
    for key in keys:
        assert key in result.stderr
    assert not out.exists() and not Path(str(out) + ".partial").exists()
