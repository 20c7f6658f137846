"""Clamp curvature functionals against the exact single-mode clamped solution and the EPRI relation."""

import math

import numpy as np
import pytest

from cable.grid import choose_grid, wavenumber
from cable.model import SpanModel
from cable.strain import (clamp_curvature_functional, poffenberger_swart_constant,
                          ps_displacement_functional, resolves_layer)

from conftest import DRAKE_TENSION_N


def _mode(drake, length, dx, ei, n):
    grid = choose_grid(length, DRAKE_TENSION_N, drake.mass_kg_per_m, ei, 150.0, dx_m=dx)
    model = SpanModel(length, DRAKE_TENSION_N, drake.mass_kg_per_m, ei, "clamped", 0.0, grid)
    f, shapes = model.modes(count=n + 1, shapes=True)
    y = np.zeros(model.intervals + 7)
    y[3:-3] = shapes[:, n]
    return model, f[n], y, np.abs(shapes[:, n]).max()


def _exact(drake, ei, f, y0, x):
    """Clamped single wave y = A sin kx + B (cos kx - exp(-q x)), A k = -B q, outer amplitude y0."""
    k = float(wavenumber(f, DRAKE_TENSION_N, drake.mass_kg_per_m, ei))
    q = math.sqrt(DRAKE_TENSION_N / ei + k * k)
    b = y0 / math.sqrt(1 + (q / k) ** 2)
    a = -b * q / k
    curvature = -b * (k * k + q * q)
    return abs(curvature), abs(a * math.sin(k * x) + b * (math.cos(k * x) - math.exp(-q * x)))


CASES = [("max", 60.0, None), ("min", 60.0, None), ("max", 30.0, 0.015), ("min", 4.0, 0.002)]


@pytest.mark.parametrize("which,length,dx", CASES)
def test_clamp_curvature_and_yb_match_exact_mode(drake, which, length, dx):
    ei = drake.bending_stiffness(which)
    n = max(int(length / 8), 1)  # about 10 Hz
    model, f, y, y0 = _mode(drake, length, dx, ei, n)
    exact_curv, exact_yb = _exact(drake, ei, f, y0, 0.089)
    for end in ("A", "B"):
        nodes, w = clamp_curvature_functional(model, end)
        assert abs(w @ y[nodes]) == pytest.approx(exact_curv, rel=0.01)
        nodes, w = ps_displacement_functional(model, end)
        assert abs(w @ y[nodes]) == pytest.approx(exact_yb, rel=0.01)
    # EPRI f y_max: strain pi d sqrt(m/EI) f y0, i.e. curvature 2 pi f sqrt(m/EI) y0
    epri = 2 * math.pi * f * math.sqrt(drake.mass_kg_per_m / ei) * y0
    nodes, w = clamp_curvature_functional(model, "A")
    assert abs(w @ y[nodes]) == pytest.approx(epri, rel=0.02)


def test_direct_and_boundary_layer_agree_where_resolved(drake):
    ei = drake.ei_max_nm2
    model, f, y, y0 = _mode(drake, 12.0, 0.005, ei, 1)
    assert resolves_layer(model)
    direct = clamp_curvature_functional(model, "A", method="direct")
    layer = clamp_curvature_functional(model, "A", method="boundary-layer")
    assert abs(direct[1] @ y[direct[0]]) == pytest.approx(abs(layer[1] @ y[layer[0]]), rel=0.01)


def test_poffenberger_swart_constant_agrees_with_clamp_functionals(drake):
    # Independent route: on an EI_min mode, sigma_a = E_a (d / 2) y''(0) and Y_b = 2 |y_b| (peak-to-
    # peak), so sigma_a / Y_b from the strain functionals must equal the Poffenberger-Swart K.
    ei = drake.ei_min_nm2
    model, f, y, y0 = _mode(drake, 60.0, None, ei, 4)
    nodes, w = clamp_curvature_functional(model, "A")
    curvature = abs(w @ y[nodes])
    nodes, w = ps_displacement_functional(model, "A")
    y_b = abs(w @ y[nodes])
    stress = drake.outer_modulus_pa * drake.outer_wire_diameter_m / 2 * curvature
    k = poffenberger_swart_constant(drake.outer_modulus_pa, drake.outer_wire_diameter_m,
                                    DRAKE_TENSION_N, ei)
    assert stress / (2 * y_b) == pytest.approx(k, rel=0.01)
