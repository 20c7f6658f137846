"""Energy balance method: the end wave problem, balance, placement, TB 273, and the time domain."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from absorbers.stockbridge import find_damper
from cable.grid import wavenumber
from span.ebm import cigre_tb273, end_solution, energy_flux, solve_balance
from span.ebm_commands import ebm_input, layout
from span.run import build_run
from span.scenario import load_scenario

T, M, EI = 0.2 * 140.1e3, 1.628, 1604.5
BARE = "scenarios/drake-400m.toml"
DAMPED = "scenarios/drake-400m-dampers.toml"


def _waves(f):
    f = np.asarray(f, dtype=float)
    k = wavenumber(f, T, M, EI)
    return k, np.sqrt(T / EI + k * k), 2 * np.pi * f


def test_bare_end_reflects_fully_with_the_exact_clamp_curvature():
    k, q, w = _waves([5.0, 20.0, 60.0])
    r, _, curvature, _ = end_solution(k, q, EI, w, np.zeros((3, 0)), np.zeros((3, 0)))
    y0 = 1 + np.abs(r)
    assert np.abs(r) == pytest.approx(1.0, abs=1e-12)
    # exact clamped standing wave: y''(0) = y0 k sqrt(p^2 + 2 k^2)
    assert np.abs(curvature) == pytest.approx(y0 * k * np.sqrt(T / EI + 2 * k * k), rel=1e-9)


def test_damper_absorbs_the_energy_flux_it_removes():
    damper = find_damper("sdm")
    f = np.array([8.0, 15.0, 25.0, 40.0])
    k, q, w = _waves(f)
    z = damper.impedance(f)
    for positions in ([[1.25]] * 4, [[0.8, 1.9]] * 4):
        positions = np.array(positions)
        zz = np.repeat(z[:, None], positions.shape[1], axis=1)
        r, yd, _, _ = end_solution(k, q, EI, w, positions, zz)
        absorbed = 0.5 * np.sum(zz.real * w[:, None] ** 2 * np.abs(yd) ** 2, axis=1)
        assert absorbed == pytest.approx(energy_flux(w, k, T, EI) * (1 - np.abs(r) ** 2), rel=1e-9)
        assert np.all(np.abs(r) < 1)


def test_balance_residual_and_amplitude_falls_with_damping():
    speeds = np.linspace(1.5, 7, 12)
    amplitudes = []
    for c in (0.05, 0.1, 0.2):
        scenario = load_scenario(BARE, ["self_damping.law=viscous", f"self_damping.c_ns_per_m2={c}"])
        result = solve_balance(ebm_input(scenario), speeds, layout(scenario))
        ok = result["status"][0] == "balanced"
        assert ok.sum() >= 10
        assert np.nanmax(result["relative_residual"]) < 1e-6
        amplitudes.append(result["antinode_m"][0])
    assert np.all(amplitudes[0] > amplitudes[1]) and np.all(amplitudes[1] > amplitudes[2])
    damped = load_scenario(DAMPED)
    with_dampers = solve_balance(ebm_input(damped), speeds, layout(damped))["antinode_m"][0]
    bare = solve_balance(ebm_input(damped), speeds, {"A": [], "B": []})["antinode_m"][0]
    both = np.isfinite(with_dampers) & np.isfinite(bare)
    assert np.all(with_dampers[both] < bare[both])


def test_impedance_and_sin_methods_agree_far_from_the_clamp_only():
    # a damper well inside a loop sees the sin(kx) standing wave; near resonance its reflection
    # changes the wave and the two methods part
    scenario = load_scenario(DAMPED)
    speeds = np.array([3.0, 5.0])
    a = solve_balance(ebm_input(scenario), speeds, layout(scenario), "impedance")
    b = solve_balance(ebm_input(scenario), speeds, layout(scenario), "sin")
    assert a["antinode_m"].shape == b["antinode_m"].shape
    assert not np.allclose(a["antinode_m"], b["antinode_m"], rtol=0.05)


def test_tb273_numbers():
    # Drake 400 m at 20 % RTS: H/w = 28020 / (1.628 g) = 1755 m, LD/m = 400 * 0.02814 / 1.628 = 6.914
    check = cigre_tb273(28020.0, 1.628, 400.0, 0.02814, damped=True)
    assert check["h_over_w_m"] == pytest.approx(28020 / (1.628 * 9.80665))
    assert check["ld_over_m_m3_per_kg"] == pytest.approx(6.914, rel=1e-3)
    assert check["damped_limits_m"]["1"] == pytest.approx(2615 / 6.914**0.12, rel=1e-3)
    assert check["undamped_limits_m"]["4"] == 1425.0 and check["applies"].startswith("damped")


def _time_domain_antinode(path, speed, y_ref, seconds, average_s=30.0):
    """Energy-equivalent antinode amplitude sqrt(2 <|A|^2>) of the power-curve run's phasor."""
    scenario = load_scenario(path, [f"wind.speed_m_s={speed}", "wind.model=power-curve",
                                    f"self_damping.amplitude_m={y_ref}"])
    setup = build_run(scenario)
    solver = setup.solver
    chunk = int(5.0 / solver.dt) // setup.record_every * setup.record_every
    values = []
    for _ in range(int(seconds / 5)):
        solver.advance(chunk)
        a2 = (solver.wind_state_a ** 2 + solver.wind_state_b ** 2)[3:-3]
        values.append(math.sqrt(2 * a2.mean()))
    return float(np.mean(values[-int(average_s / 5):]))


@pytest.mark.slow
@pytest.mark.parametrize("path,speeds,seconds", [
    (BARE, [4.0, 4.5, 5.0, 5.5, 6.0], 100.0),
    (DAMPED, [2.0, 3.0, 4.0, 5.0, 6.0], 60.0),
])
def test_time_domain_matches_energy_balance_within_ten_percent(path, speeds, seconds):
    # same power curve (CIGRE, local convention), same damper model (modal viscous), and the
    # time domain's equivalent self-damping taken at the EBM amplitude (exact there)
    base = load_scenario(path, ["wind.model=power-curve"])
    ebm = solve_balance(ebm_input(base), speeds, layout(base), damper_damping="viscous")["antinode_m"][0]
    for speed, y0 in zip(speeds, ebm):
        td = _time_domain_antinode(path, speed, y0, seconds)
        assert td == pytest.approx(y0, rel=0.10), (speed, td, y0)


def test_ebm_cli(tmp_path):
    run = lambda *a: subprocess.run([sys.executable, "-m", "span.cli", "ebm", *a], capture_output=True, text=True)
    out = run(DAMPED, "--speeds", "2:6:5", "--json", "--plot", str(tmp_path / "e.png"))
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert len(data["tables"][0]["rows"]) == 5 and data["tb273"]["within"]["1"]
    out = run(DAMPED, "--speeds", "3,5", "--positions", "0.5:2.5:5", "--json", "--plot", str(tmp_path / "p.png"))
    assert len(json.loads(out.stdout)["tables"]) == 5 and (tmp_path / "p.png").exists()
    for args, flag in ((["--speeds=-1,2"], "--speeds"), (["--positions", "0:900:3"], "--positions"),
                       (["--curve", "nope"], "--curve")):
        bad = run(DAMPED, *args)
        assert bad.returncode == 2 and bad.stderr.count("\n") == 1 and flag in bad.stderr
    assert run(BARE, "--positions", "1:2:2").returncode == 2
