"""Wind: Strouhal, power curves, power-curve forcing, wake-oscillator lock-in, statistics."""

import math

import numpy as np
import pytest

from cable.errors import InputError
from wind._kernels import power_curve_forces
from wind.forcing import power_curve_forcing
from wind.lockin import lock_in_sweep
from wind.power import CURVES, EPRI_TABLES, find_curve, turbulence_factor
from wind.shedding import shedding_frequency


def test_strouhal():
    # Drake, 3 m/s: 0.185 * 3 / 0.02814 = 19.72 Hz
    assert shedding_frequency(3.0, 0.02814) == pytest.approx(19.723, rel=1e-4)


@pytest.mark.parametrize("name", list(EPRI_TABLES))
def test_tables_reproduce_their_points_and_refuse_outside(name):
    curve = find_curve(name)
    points = np.array(EPRI_TABLES[name][1])
    assert curve.reduced_power(points[:, 0]) == pytest.approx(points[:, 1])
    mid = 0.5 * (points[0] + points[1])
    assert curve.reduced_power(mid[0]) == pytest.approx(mid[1])
    with pytest.raises(InputError, match="--amplitude-ratio"):
        curve.reduced_power(points[-1, 0] * 1.5)


def test_formula_control_values():
    # CIGRE at 0 is its constant 0.2256; at y0/D = 0.5: -99.73/8 + 101.62/4 + 0.1627/2 + 0.2256
    cigre = find_curve("cigre")
    assert cigre.reduced_power(0.0) == pytest.approx(0.2256)
    assert cigre.reduced_power(0.5) == pytest.approx(-99.73 / 8 + 101.62 / 4 + 0.1627 / 2 + 0.2256)
    # IEC at Y_pp/D = 1: X = 0, fnc = 10^a0 = 10^-0.491949; conventions: y0/D 0.5 <-> Y_pp/D 1
    iec = find_curve("iec")
    assert iec.reduced_power(1.0) == pytest.approx(10**-0.491949)
    assert iec.reduced_power_zero_to_peak(0.5) == pytest.approx(10**-0.491949)
    assert CURVES["iec"].convention == "peak-to-peak" and CURVES["rawlins-1983"].convention == "zero-to-peak"
    # turbulence: Iv = 0.09 halves the power squared
    assert turbulence_factor(0.09) == pytest.approx(1 / math.sqrt(2))
    assert cigre.reduced_power(0.3, 0.09) == pytest.approx(cigre.reduced_power(0.3) / math.sqrt(2))
    with pytest.raises(InputError, match="turbulence"):
        cigre.reduced_power(0.3, 1.2)
    with pytest.raises(InputError, match="--curve"):
        find_curve("magic")


@pytest.mark.parametrize("name,ratio", [("cigre", 0.25), ("rawlins-1983", 0.35), ("iec", 0.2)])
def test_power_curve_force_delivers_the_curve_power_on_harmonic_motion(name, ratio):
    # the span loop's compiled force on a node moving y = a cos(w t + phi) at the Strouhal
    # frequency: after the phasor filter settles, the cycle-averaged power equals P(a) of the curve
    curve, d, f = find_curve(name), 0.02814, 19.7
    dt = 2.4e-4
    forcing = power_curve_forcing(3, curve, f * d / 0.185, d, dt)  # the speed that sheds at f
    w = 2 * math.pi * f
    a, phi = ratio * d, 0.7
    re, im, out, y = np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3)
    t = np.arange(0, 4.0, dt)
    work, counted = 0.0, 0.0
    for n in range(1, len(t) - 1):
        y[1] = a * math.cos(w * t[n] + phi)
        power_curve_forces(y, t[n], forcing.pc_omega, forcing.pc_alpha, re, im, forcing.pc_table, forcing.pc_step,
                           1, 2, out)
        if t[n] > 1.0:  # after the filter (tau = 3 periods) has settled
            work += out[1] * (a * math.cos(w * t[n + 1] + phi) - a * math.cos(w * t[n - 1] + phi)) / 2
            counted += dt
    assert work / counted == pytest.approx(curve.power_per_length(a, f, d), rel=0.01)


def test_wake_oscillator_locks_in_around_one_over_strouhal():
    # Facchinetti et al. 2004: response frequency follows f_n over a band of U_r around 1/St, with
    # the amplitude peaking there; outside, it follows the shedding frequency St U_r f_n.
    ur = np.array([3.5, 4.0, 5.2, 5.6, 6.0, 7.0, 7.5])
    result = lock_in_sweep(ur, mass_ratio=50.0, damping_ratio=0.005)
    freq, amp = np.array(result["frequency_ratio"]), np.array(result["amplitude_ratio"])
    locked = (ur > 5.0) & (ur < 6.1)
    assert np.all(np.abs(freq[locked] - 1) < 0.01)
    assert amp[locked].min() > 10 * amp[~locked].max()
    outside = ~locked
    assert freq[outside] == pytest.approx(0.185 * ur[outside], rel=0.05)


def test_weibull_fractions_and_histogram(tmp_path):
    from wind.statistics import Weibull, bin_edges, histogram_fractions
    w = Weibull(shape=2.0, scale=4.0)
    speeds = np.arange(1.0, 8.0)
    fractions = w.time_fractions(speeds)
    edges = bin_edges(speeds)
    assert edges == pytest.approx([0.5, 1.5, 2.5, 3.5, 4.5, 5.5, 6.5, 7.5])
    # Rayleigh (k = 2): P(a < V < b) = exp(-(a/C)^2) - exp(-(b/C)^2)
    assert fractions[0] == pytest.approx(math.exp(-(0.5 / 4) ** 2) - math.exp(-(1.5 / 4) ** 2))
    path = tmp_path / "h.csv"
    path.write_text("speed_m_s,hours\n2,100\n4,300\n")
    v, f = histogram_fractions(path)
    assert v.tolist() == [2.0, 4.0] and f == pytest.approx([0.25, 0.75])
    with pytest.raises(InputError, match="weibull:shape"):
        Weibull(shape=-1.0, scale=4.0)


def _cli(*args):
    import subprocess
    import sys
    return subprocess.run([sys.executable, "-m", "span.cli", "wind", *args], capture_output=True, text=True)


def test_wind_commands(tmp_path):
    import json
    out = _cli("shedding", "--scenario", "scenarios/drake-400m.toml", "--speeds", "1:7:7", "--json")
    data = json.loads(out.stdout)
    assert out.returncode == 0 and len(data["speeds"]) == 7
    third = data["speeds"][2]
    assert third["frequency_hz"] == pytest.approx(19.723, rel=1e-3)
    assert abs(third["nearest_mode"]["frequency_hz"] / third["frequency_hz"] - 1) < 0.01
    out = _cli("shedding", "--conductor", "opgw", "--speeds", "0.1,20")
    assert out.returncode == 0 and out.stderr.count("warning") == 2
    out = _cli("power", "--curve", "cigre", "--amplitude-ratio", "0.3", "--json")
    assert json.loads(out.stdout)["convention"] == "zero-to-peak"
    assert _cli("curves", "--plot", str(tmp_path / "c.png")).returncode == 0
    assert (tmp_path / "c.png").exists()


@pytest.mark.parametrize("args,flag", [
    (["shedding", "--speeds=-1,2"], "--speeds"),
    (["shedding", "--speeds", "1:7"], "--speeds"),
    (["power", "--curve", "nope", "--amplitude-ratio", "0.1"], "--curve"),
    (["power", "--curve", "pon", "--amplitude-ratio", "0.9"], "--amplitude-ratio"),
    (["power", "--curve", "cigre", "--amplitude-ratio", "0.1", "--turbulence-intensity", "1.0"],
     "turbulence_intensity"),
])
def test_wind_bad_input(args, flag):
    out = _cli(*args)
    assert out.returncode == 2 and out.stderr.count("\n") == 1 and flag in out.stderr


def test_compiled_cylinder_wake_matches_scipy_ode():
    # the same equations integrated by scipy's adaptive RK45 (continuous reference)
    from scipy.integrate import solve_ivp
    from wind._kernels import cylinder_with_wake
    mass, damping, stiffness, d = 0.05, 0.03, 0.05 * (2 * math.pi * 10) ** 2, 0.02814
    speed = 5.5 * 10 * d
    omega, lift, eps, coupling = 2 * math.pi * 0.185 * speed / d, 0.25 * 1.225 * speed**2 * d * 0.3, 0.3, 12 / d
    dt, steps = 1e-5, 100_000
    out_y, out_q = np.zeros(steps // 100), np.zeros(steps // 100)
    cylinder_with_wake(mass, damping, stiffness, lift, omega, eps, coupling, dt, steps, 0.0, 0.01, 100,
                       out_y, out_q)

    def rhs(t, s):
        y, v, q, p = s
        acc = (lift * q - damping * v - stiffness * y) / mass
        return [v, acc, p, -eps * omega * (q * q - 1) * p - omega**2 * q + coupling * acc]

    t = np.arange(1, steps // 100 + 1) * 100 * dt
    ref = solve_ivp(rhs, (0, t[-1]), [0.0, 0.0, 0.01, 0.0], t_eval=t, rtol=1e-10, atol=1e-13)
    assert np.max(np.abs(out_q - ref.y[2])) < 0.01 * np.max(np.abs(ref.y[2]))
    assert np.max(np.abs(out_y - ref.y[0])) < 0.01 * np.max(np.abs(ref.y[0]))
