"""Stockbridge damper models: resonances, impedance, and the discretised time-domain form."""

import math

import numpy as np
import pytest

from absorbers.classic import TwoDofAbsorber
from absorbers.state_space import absorber_attachment, damper_attachment
from absorbers.stockbridge import DamperSide, damper_catalogue, find_damper, iec_sweep
from cable.errors import InputError

DT = 2.4e-4  # the span solver's step for Drake at 150 Hz


def test_catalogue_has_three_sourced_dampers():
    names = {d.name for d in damper_catalogue()}
    assert {"sdm", "Z5", "sdm-symmetric"} <= names
    assert all(d.source for d in damper_catalogue())
    assert find_damper("sdm-symmetric").symmetric and not find_damper("sdm").symmetric
    with pytest.raises(InputError, match="unknown damper"):
        find_damper("nope")


@pytest.mark.parametrize("name", ["sdm", "Z5"])
def test_side_resonances_are_the_2x2_eigenvalues_and_re_z_peaks_there(name):
    damper = find_damper(name)
    for side, resonances in zip(damper.sides, damper.resonances_hz()):
        # independent: roots of det(K - w^2 M) = 0, a quadratic in w^2
        k, m = side.stiffness(), side.mass()
        a = np.linalg.det(m)
        b = -(k[0, 0] * m[1, 1] + k[1, 1] * m[0, 0] - 2 * k[0, 1] * m[0, 1])
        c = np.linalg.det(k)
        w2 = np.sort(np.roots([a, b, c]).real)
        assert resonances == pytest.approx(np.sqrt(w2) / (2 * math.pi), rel=1e-10)
        for f_r in resonances:
            f = np.linspace(0.85 * f_r, 1.15 * f_r, 601)
            peak = f[np.argmax(damper.impedance(f).real)]
            assert peak == pytest.approx(f_r, rel=0.03)


def test_rigid_limit_and_power_sign():
    damper = find_damper("sdm")
    z = damper.impedance(0.01)[0]
    assert z.imag == pytest.approx(2 * math.pi * 0.01 * damper.total_mass_kg, rel=1e-4)
    f = np.linspace(1, 150, 500)
    assert np.all(damper.power(f, 0.1) > 0)


def _discrete_steady_force(att, frequency_hz, dt):
    """Complex amplitude of the force the clamp exerts, for u = e^{i w t}, from the discrete system."""
    w = 2 * math.pi * frequency_hz
    z = np.exp(1j * w * dt)
    state = np.linalg.solve(z * np.eye(att.states) - att.ad, att.b0[:, 0] + z * att.b1[:, 0])
    g = att.cd[0] @ state + att.dd[0, 0]
    on_span = g + att.mass_kg * w**2 - att.damping_ns_per_m * 1j * w
    return -on_span


@pytest.mark.parametrize("name", ["sdm", "Z5"])
def test_state_space_force_over_velocity_equals_impedance(name):
    damper = find_damper(name)
    att = damper_attachment(damper, 1.0, DT)
    freqs = np.geomspace(3, 150, 60)
    z_time = np.array([_discrete_steady_force(att, f, DT) / (1j * 2 * math.pi * f) for f in freqs])
    z_freq = damper.impedance(freqs, damping="viscous")
    assert np.max(np.abs(z_time / z_freq - 1)) < 0.01
    # the modal viscous damping matches the hysteretic loss factor at the resonances
    for f_r in np.ravel(damper.resonances_hz()):
        assert damper.impedance(f_r, "viscous").real == pytest.approx(damper.impedance(f_r).real, rel=0.05)


@pytest.mark.parametrize("frequency_hz", [8.0, 40.0])
def test_energy_per_cycle_equals_frequency_domain_power(frequency_hz):
    damper = find_damper("sdm")
    steps_per_cycle = 400
    dt = 1 / (frequency_hz * steps_per_cycle)
    att = damper_attachment(damper, 1.0, dt)
    w = 2 * math.pi * frequency_hz
    amp = 0.1 / w  # 0.1 m/s clamp velocity
    state = np.zeros(att.states)
    u_prev = 0.0
    cycles, settle = 80, 70
    work = 0.0
    for n in range(1, cycles * steps_per_cycle + 1):
        t = n * dt
        u = amp * math.sin(w * t)
        state = att.ad @ state + att.b0[:, 0] * u_prev + att.b1[:, 0] * u
        g = att.cd[0] @ state + att.dd[0, 0] * u
        force_on_clamp = -(g + att.mass_kg * w**2 * u - att.damping_ns_per_m * amp * w * math.cos(w * t))
        if n > settle * steps_per_cycle:
            work += force_on_clamp * amp * w * math.cos(w * t) * dt  # F v dt
        u_prev = u
    per_cycle = work / (cycles - settle)
    expected = damper.power(frequency_hz, 0.1, damping="viscous")[0] / frequency_hz
    assert per_cycle == pytest.approx(expected, rel=0.01)


def test_lecture_absorber_as_attachment_matches_its_two_dof_response():
    # the 1-DOF absorber on a prescribed base: F/u = -w^2 m2 (k2 + i w c2) / (k2 - w^2 m2 + i w c2)
    absorber = TwoDofAbsorber(m1=10.0, k1=1e5, m2=2.0, k2=8e4, c2=30.0)
    att = absorber_attachment(absorber, 1.0, DT)
    for f in (5.0, 31.8, 90.0):
        w = 2 * math.pi * f
        exact = -(w**2) * absorber.m2 * (absorber.k2 + 1j * w * absorber.c2) / (
            absorber.k2 - w**2 * absorber.m2 + 1j * w * absorber.c2)
        assert _discrete_steady_force(att, f, DT) == pytest.approx(exact, rel=0.005)


def test_iec_sweep_band_and_bad_sides():
    freqs, z, power = iec_sweep(find_damper("sdm"), 0.02814)
    assert freqs[0] == pytest.approx(0.18 / 0.02814) and freqs[-1] == pytest.approx(1.4 / 0.02814)
    assert np.all(power > 0) and z.shape == freqs.shape
    with pytest.raises(InputError, match="mass_kg"):
        DamperSide(mass_kg=-1, cg_offset_m=0.0, inertia_kg_m2=1e-3, length_m=0.1, messenger_ei_nm2=5.0)


def test_reduced_model_keeps_first_resonances_and_mass():
    damper = find_damper("sdm")
    reduced = damper.as_reduced()
    assert [r[0] for r in reduced.resonances_hz()] == pytest.approx([r[0] for r in damper.resonances_hz()])
    assert all(len(r) == 1 for r in reduced.resonances_hz())
    # same static (rigid) mass, and its state space equals its impedance too
    assert reduced.impedance(0.01)[0].imag == pytest.approx(damper.impedance(0.01)[0].imag, rel=1e-4)
    att = damper_attachment(reduced, 0.5, DT)
    for f in (4.0, 20.0, 100.0):
        z_time = _discrete_steady_force(att, f, DT) / (1j * 2 * math.pi * f)
        assert z_time == pytest.approx(reduced.impedance(f, "viscous")[0], rel=0.01)
