"""Figures of the command line (matplotlib, written to files; no screen needed)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from absorbers.classic import DenHartogOptimum, damped_ratios, undamped_ratios  # noqa: E402
from cable.errors import InputError  # noqa: E402


def _save(fig, path):
    try:
        fig.savefig(path, dpi=120, bbox_inches="tight")
    except (OSError, ValueError) as error:
        raise InputError(f"--plot: cannot write {path} ({error})") from None
    finally:
        plt.close(fig)


def plot_undamped(path, mu, tuning, coupled_ratios, title):
    """|X1| / x_static and |X2| / x_static against w / wa (lecture Fig. 12.2 style)."""
    ratio = np.linspace(0.2, 2.2, 4001)  # w / wa
    g = ratio * tuning
    x1, x2 = undamped_ratios(g, mu, tuning)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.semilogy(ratio, np.abs(x1), label="primary |X1| / x_static")
    ax.semilogy(ratio, np.abs(x2), "--", label="absorber |X2| / x_static")
    for r in coupled_ratios:
        ax.axvline(r, color="grey", lw=0.8)
        ax.annotate(f"{r:.3f}", (r, 50), rotation=90, fontsize=8)
    ax.set(xlabel="w / wa", ylabel="amplitude / static deflection", ylim=(1e-2, 1e2), title=title)
    ax.legend()
    _save(fig, path)


def plot_damped(path, mu, title):
    """|X1| / x_static for several zeta at Den Hartog's tuning, the fixed points marked."""
    opt = DenHartogOptimum(mu)
    g = np.linspace(0.5, 1.5, 3001)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for zeta in (0.0, 0.05, opt.zeta, 0.4, 10.0):
        label = f"zeta = {zeta:.3f}" + (" (optimum)" if zeta == opt.zeta else "")
        ax.plot(g, damped_ratios(g, mu, opt.tuning, zeta)[0], lw=2.2 if zeta == opt.zeta else 1, label=label)
    for gp in opt.fixed_points:
        ax.plot(gp, damped_ratios(gp, mu, opt.tuning, 0.1)[0], "ko")
    ax.set(xlabel="g = w / wn", ylabel="|X1| / x_static", ylim=(0, 4 * opt.peak_amplification),
           title=title + "\nzeta = c2 / (2 m2 wn)")
    ax.legend(fontsize=8)
    _save(fig, path)


def plot_damper(path, name, freqs, impedance, power, resonances):
    """Impedance magnitude, phase and dissipated power against frequency (IEC 61897 test)."""
    fig, axes = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    axes[0].semilogy(freqs, np.abs(impedance))
    axes[0].set_ylabel("|Z| (N s/m)")
    axes[1].plot(freqs, np.degrees(np.angle(impedance)))
    axes[1].set_ylabel("phase (deg)")
    axes[2].plot(freqs, power)
    axes[2].set(ylabel="power at 0.1 m/s (W)", xlabel="frequency (Hz)")
    for ax in axes:
        for f in np.ravel(resonances):
            if freqs[0] <= f <= freqs[-1]:
                ax.axvline(f, color="grey", lw=0.6)
    axes[0].set_title(f"{name}: virtual characteristic test (resonances in grey)")
    _save(fig, path)


def plot_power_curves(path, curves):
    """All reduced power curves against antinode zero-to-peak y0/D, conventions labelled."""
    fig, ax = plt.subplots(figsize=(7.5, 5))
    for curve in curves:
        lo, hi = curve.zero_to_peak_range()
        x = np.linspace(max(lo, 1e-3), hi, 300)
        ax.plot(x, curve.reduced_power_zero_to_peak(x),
                label=f"{curve.label} ({curve.convention}" + (", shown at Y_pp = 2 y0)" if
                                                               curve.convention == "peak-to-peak" else ")"))
    ax.set(xlabel="antinode amplitude y0 / D (zero-to-peak)", ylabel="fnc = P / (L f^3 D^4)  [W/(m Hz^3 m^4)]",
           title="Wind power input curves", ylim=(0, 25))
    ax.legend(fontsize=7)
    _save(fig, path)


def plot_lock_in(path, results):
    """Response frequency / f_n and amplitude / D against reduced velocity (wake-oscillator lock-in)."""
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 6.5), sharex=True)
    for r in results:
        label = f"m* = {r['mass_ratio']:g}, zeta = {r['damping_ratio']:g}"
        top.plot(r["reduced_velocity"], r["frequency_ratio"], "o-", ms=3, label=label)
        bottom.semilogy(r["reduced_velocity"], r["amplitude_ratio"], "o-", ms=3, label=label)
    ur = np.asarray(results[0]["reduced_velocity"])
    top.plot(ur, results[0]["strouhal"] * ur, "k--", lw=0.8, label="shedding St U_r")
    for ax in (top, bottom):
        ax.axvline(1 / results[0]["strouhal"], color="grey", lw=0.6)
    top.set(ylabel="response frequency / f_n", ylim=(0.4, 1.8),
            title="1-DOF cylinder + wake oscillator (Facchinetti et al. 2004)")
    bottom.set(xlabel="reduced velocity U / (f_n D)", ylabel="amplitude / D (zero-to-peak)")
    top.legend(fontsize=8)
    _save(fig, path)


def plot_run(path, time, strains, x_m, envelope, title):
    """Clamp strain against time, its amplitude spectrum, and the displacement envelope."""
    fig, (a, b, c) = plt.subplots(3, 1, figsize=(8, 9))
    dt = float(time[1] - time[0])
    for end, s in strains.items():
        a.plot(time, s, lw=0.6, label=f"clamp {end}")
        tail = s[len(s) // 2:] - np.mean(s[len(s) // 2:])
        spec = np.abs(np.fft.rfft(tail * np.hanning(len(tail)))) * 2 / max(len(tail), 1) * 2
        b.plot(np.fft.rfftfreq(len(tail), dt), spec, lw=0.8, label=f"clamp {end}")
    a.set(xlabel="time (s)", ylabel="strain at the clamp (microstrain)", title=title)
    a.legend(fontsize=8)
    b.set(xlabel="frequency (Hz)", ylabel="amplitude (microstrain)", title="spectrum of the second half")
    b.set_xlim(0, min(200, 0.5 / dt))
    c.plot(x_m, 1e3 * envelope, lw=0.6)
    c.set(xlabel="x (m)", ylabel="max |y| (mm)", title="displacement envelope")
    fig.tight_layout()
    _save(fig, path)


def plot_fatigue(path, curve, operating, endurance_mpa):
    """Rainflow histogram of the stress amplitudes, and stress against cycles with the S-N curve."""
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.5))
    for label, (stress, yearly_counts) in operating.items():
        if len(stress):
            a.hist(stress, bins=20, weights=yearly_counts, histtype="step", label=label)
            order = np.argsort(stress)[::-1]
            b.loglog(np.cumsum(yearly_counts[order]), stress[order], ".", ms=3, label=label)
    n = np.logspace(4, 10, 400)
    b.loglog(n, curve.stress_mpa(n), "k-", label=curve.name)
    b.axhline(endurance_mpa, color="grey", ls="--", label=f"EPRI endurance {endurance_mpa:g} MPa")
    a.set(xlabel="stress amplitude (MPa, zero-to-peak)", ylabel="cycles per year", title="rainflow histogram")
    b.set(xlabel="cycles (per year at or above the stress)", ylabel="stress amplitude (MPa)",
          title="operating points and S-N curve")
    a.legend(fontsize=7)
    b.legend(fontsize=7)
    fig.tight_layout()
    _save(fig, path)


def plot_ebm(path, data, positions, strain_limit):
    """Clamp strain against wind speed (limits marked); with positions, a map over position and speed."""
    if positions is None:
        fig, ax = plt.subplots(figsize=(7, 4.5))
        rows = data["tables"][0]["rows"]
        v = [r["speed_m_s"] for r in rows]
        for key, label in (("strain_lpc_A", "last point of contact, A"), ("strain_89mm_A", "89 mm (P-S), A")):
            ax.plot(v, [r[key] for r in rows], "o-", label=label)
        if "bare_strain_lpc_A" in rows[0]:
            ax.plot(v, [r["bare_strain_lpc_A"] for r in rows], "k--", label="no dampers, last point of contact")
        ax.axhline(strain_limit, color="red", lw=0.8, label=f"limit {strain_limit:g} microstrain")
        ax.set(xlabel="wind speed (m/s)", ylabel="strain (microstrain, zero-to-peak)", yscale="log",
               title=f"energy balance ({data['curve']}, {data['wind_power_convention']})")
        ax.legend(fontsize=8)
    else:
        fig, ax = plt.subplots(figsize=(8, 5))
        v = [r["speed_m_s"] for r in data["tables"][0]["rows"]]
        grid = np.array([[r["strain_lpc_A"] for r in t["rows"]] for t in data["tables"]])
        mesh = ax.pcolormesh(v, positions, grid, shading="nearest", cmap="viridis")
        fig.colorbar(mesh, ax=ax, label="strain at the clamp (microstrain)")
        ax.set(xlabel="wind speed (m/s)", ylabel="damper distance from the clamp (m)",
               title="placement study: clamp strain")
    fig.tight_layout()
    _save(fig, path)


def plot_compare(path, keys, ranking):
    """Heat map of clamp strain over the first placement key and wind speed; the best placements."""
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4.5))
    numeric = keys and all(isinstance(r["placement"].get(keys[0]), (int, float)) for r in ranking)
    if numeric:
        rows = sorted(ranking, key=lambda r: r["placement"][keys[0]])
        speeds = rows[0]["speeds_m_s"]
        grid = np.array([r["strain_lpc_by_speed"] for r in rows if len(r["strain_lpc_by_speed"]) == len(speeds)])
        y = [r["placement"][keys[0]] for r in rows if len(r["strain_lpc_by_speed"]) == len(speeds)]
        mesh = a.pcolormesh(speeds, y, grid, shading="nearest", cmap="viridis")
        fig.colorbar(mesh, ax=a, label="worst clamp strain (microstrain)")
        a.set(xlabel="wind speed (m/s)", ylabel=keys[0], title="clamp strain over placement and wind")
    for r in ranking[:5]:
        label = ", ".join(f"{k}={v}" for k, v in r["placement"].items()) or "case"
        b.plot(r["speeds_m_s"], r["strain_lpc_by_speed"], "o-", ms=3, label=label)
    b.set(xlabel="wind speed (m/s)", ylabel="clamp strain (microstrain)", title="best placements")
    b.legend(fontsize=7)
    fig.tight_layout()
    _save(fig, path)
