"""Self-damping: the equivalent viscous damping dissipates the power law's power at its reference."""

import math

import numpy as np
import pytest

from cable.damping import SelfDamping, lilien_constant
from cable.errors import InputError
from cable.grid import choose_grid
from cable.model import SpanModel
from cable.solver import SpanSolver

from conftest import DRAKE_TENSION_N


def test_lilien_constant_for_drake(drake):
    # k = D_mm / sqrt(m RTS_kN) = 28.14 / sqrt(1.628 * 140.1)
    assert lilien_constant(drake.diameter_m, drake.mass_kg_per_m, drake.rts_n) == pytest.approx(
        28.14 / math.sqrt(1.628 * 140.1))


def test_time_domain_dissipation_equals_power_law_at_reference(drake):
    # a standing wave at the reference frequency and amplitude must lose P/L * L per second
    length = 30.0
    grid = choose_grid(length, DRAKE_TENSION_N, drake.mass_kg_per_m, drake.ei_max_nm2, 60.0)
    probe = SpanModel(length, DRAKE_TENSION_N, drake.mass_kg_per_m, drake.ei_max_nm2, "pinned", 0.0, grid)
    freqs, shapes = probe.modes(count=10, shapes=True)
    n = 9
    amplitude = drake.diameter_m / 3
    damping = SelfDamping("noiseux-1991", frequency_hz=float(freqs[n]), amplitude_m=amplitude)
    c = damping.equivalent_viscous(DRAKE_TENSION_N, drake, default_frequency_hz=1.0)
    model = SpanModel(length, DRAKE_TENSION_N, drake.mass_kg_per_m, drake.ei_max_nm2, "pinned", c, grid)
    solver = SpanSolver(model)
    solver.set_initial(amplitude * shapes[:, n])
    periods = 20
    solver.advance(int(round(periods / freqs[n] / grid.dt_s)))
    measured = solver.energy[1] / solver.time_s
    # viscous damping: power ~ y^2 decays as exp(-c t / m); average over the window
    decay = c / drake.mass_kg_per_m * solver.time_s
    expected = (damping.power_per_length(amplitude, freqs[n], DRAKE_TENSION_N, drake) * length
                * (1 - math.exp(-decay)) / decay)
    assert measured == pytest.approx(expected, rel=0.01)


def test_bad_damping_inputs():
    with pytest.raises(InputError, match="self_damping.law"):
        SelfDamping("magic")
    with pytest.raises(InputError, match="c_ns_per_m2"):
        SelfDamping("viscous")
    with pytest.raises(InputError, match="frequency_hz"):
        SelfDamping(frequency_hz=-1.0)
    assert np.isclose(SelfDamping("viscous", c_ns_per_m2=0.3).equivalent_viscous(1.0, None, 1.0), 0.3)
