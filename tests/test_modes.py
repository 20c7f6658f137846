"""Natural frequencies of the discrete operator against the exact beam-string (cable/exact.py)."""

import numpy as np
import pytest

from cable.exact import clamped_frequencies, pinned_frequencies
from cable.grid import Grid, choose_grid
from cable.model import SpanModel

from conftest import DRAKE_TENSION_N


def _model(drake, ei, ends, length=400.0, f_max=150.0, dx=None):
    grid = choose_grid(length, DRAKE_TENSION_N, drake.mass_kg_per_m, ei, f_max, dx_m=dx)
    return SpanModel(length, DRAKE_TENSION_N, drake.mass_kg_per_m, ei, ends, 0.0, grid)


@pytest.mark.parametrize("which", ["min", "max"])
@pytest.mark.parametrize("ends", ["pinned", "clamped"])
def test_every_mode_to_150_hz_within_half_percent(drake, which, ends):
    ei = drake.bending_stiffness(which)
    model = _model(drake, ei, ends)
    f = model.modes(max_frequency_hz=150.0)
    exact_fn = pinned_frequencies if ends == "pinned" else clamped_frequencies
    exact = exact_fn(len(f) + 2, 400.0, DRAKE_TENSION_N, drake.mass_kg_per_m, ei)
    assert exact[len(f) - 1] <= 150.0 * 1.005 and exact[len(f)] > 150.0  # no mode lost or gained
    assert np.max(np.abs(f / exact[:len(f)] - 1)) < 0.005


def test_exact_clamped_formula_limits(drake):
    # T -> 0: clamped-clamped beam, first root beta L = 4.730040745 (Blevins, Formulas for natural
    # frequency and mode shape, table 8-1); EI -> 0: the taut string n c / 2L
    length, mass, ei = 10.0, 1.0, 1000.0
    f1 = clamped_frequencies(1, length, 1e-9, mass, ei)[0]
    beam = 4.730040745**2 / (2 * np.pi * length**2) * np.sqrt(ei / mass)
    assert f1 == pytest.approx(beam, rel=1e-6)
    string = clamped_frequencies(3, 400.0, 1e5, 1.0, 1e-6)
    assert string == pytest.approx(np.arange(1, 4) / 800.0 * np.sqrt(1e5), rel=1e-5)


def test_clamped_above_pinned_by_boundary_layer(drake):
    # outer solution sees the span shortened by 1/p at each end: f_c / f_p ~ 1 + 2 / (p L)
    ei = drake.ei_max_nm2
    fc = clamped_frequencies(5, 400.0, DRAKE_TENSION_N, drake.mass_kg_per_m, ei)
    fp = pinned_frequencies(5, 400.0, DRAKE_TENSION_N, drake.mass_kg_per_m, ei)
    p = np.sqrt(DRAKE_TENSION_N / ei)
    assert fc / fp - 1 == pytest.approx(2 / (p * 400.0), rel=0.02)


def test_spatial_order_is_four(drake):
    # pinned modes: error of mode 20 on a 20 m span for shrinking dx; fitted slope of log error
    ei = drake.ei_max_nm2
    exact = pinned_frequencies(20, 20.0, DRAKE_TENSION_N, drake.mass_kg_per_m, ei)[-1]
    spacings = np.array([0.2, 0.1, 0.05, 0.025])
    models = [SpanModel(20.0, DRAKE_TENSION_N, drake.mass_kg_per_m, ei, "pinned", 0.0,
                        Grid(20.0, int(round(20.0 / dx)), 1e-5)) for dx in spacings]
    errors = [abs(model.modes(count=20)[-1] / exact - 1) for model in models]
    order = np.polyfit(np.log(spacings), np.log(errors), 1)[0]
    assert 3.8 < order < 4.2


def test_grid_refuses_unstable_and_underresolved(drake):
    from cable.errors import InputError
    ei = drake.ei_max_nm2
    with pytest.raises(InputError, match="simulation.dt_s.*unstable.*use dt_s <="):
        choose_grid(400.0, DRAKE_TENSION_N, drake.mass_kg_per_m, ei, 150.0, dt_s=1e-3)
    with pytest.raises(InputError, match="simulation.dx_m.*use dx_m <="):
        choose_grid(400.0, DRAKE_TENSION_N, drake.mass_kg_per_m, ei, 150.0, dx_m=0.5)
