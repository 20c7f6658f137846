"""Bending strain of the outer wires at the clamps, as linear functionals of the nodal displacements.

Near a clamp the beam-string has a boundary layer of width 1/p, p = sqrt(T/EI). For a wave whose
wavenumber k is small against p the local solution is (physics.md, section 2)

    y(x) = s [x - (1 - exp(-p x)) / p] + c x^2 + ...,

s being the slope of the outer solution at the clamp; the curvature at the last point of contact is
y''(0) = p s + 2 c (the boundary-layer relation) and the outer-wire strain is (d / 2) y''(0). For a
single standing wave of antinode amplitude y0 this is the EPRI "f y_max" relation
eps = pi d sqrt(m / EI) f y0, up to terms of order (k / p)^2.

The discrete solution near a clamp is an outer part plus the discrete boundary-layer modes z^j of the
stencil (the roots |z| < 1 of its static symbol; z -> exp(-p h) as h -> 0). The functionals fit
    y_j = a0 + a1 x_j + a2 x_j^2 + a3 x_j^3 + sum_i c_i z_i^j,    x_j = j h, j = 0..J,
by least squares over a window of a few layer widths. The clamp curvature is then the boundary-layer
relation with the fitted outer slope s = a1 and curvature 2 a2, y''(0) = p s + 2 a2, on any grid:
where the grid does not resolve the layer the nodes carry only the outer solution, and where it does
the discrete layer modes absorb the layer. On a resolving grid the "direct" method (the curvature of
the quintic through the clamp, y = y' = 0, and nodes 1..4) is an independent check; it converges to
the same value as h -> 0 (tests/test_strain.py). The displacement at 89 mm is the fitted curve's value
there when p h <= RESOLVED_PH, otherwise the local form
y(x_b) = s [x_b - (1 - exp(-p x_b)) / p] + a2 x_b^2 + a3 x_b^3.

Poffenberger-Swart (1965): the displacement y_b at x_b = 89 mm from the last point of contact,
relative to the clamp, gives sigma_a = K y_b with K = E_a d p^2 / (4 (exp(-p x_b) - 1 + p x_b)).
"""

from __future__ import annotations

import math

import numpy as np

from .model import SpanModel

#: Distance of the Poffenberger-Swart measuring point from the last point of contact [m].
PS_DISTANCE_M = 0.089
#: Largest p h at which the grid counts as resolving the clamp boundary layer [-].
RESOLVED_PH = 0.3
#: Fitting window in boundary-layer widths 1/p, and its smallest number of intervals.
FIT_LAYERS = 2.5
MIN_FIT_INTERVALS = 6


def layer_modes(weights) -> np.ndarray:
    """Roots |z| < 1 of the static stencil symbol sum_o w_|o| z^o: the discrete layer modes."""
    w0, w1, w2, w3 = weights
    roots = np.roots([w3, w2, w1, w0, w1, w2, w3])
    return roots[np.abs(roots) < 1 - 1e-9]


def _layer_columns(j, zs):
    """Real basis columns z^j of the layer modes (a complex pair gives its real and imaginary part)."""
    cols = []
    for z in zs:
        power = np.power(z.astype(complex), j)
        if abs(z.imag) < 1e-12:
            cols.append(power.real)
        elif z.imag > 0:
            cols += [power.real, power.imag]
    return cols


def _fit(model: SpanModel, end: str):
    """Fit window nodes (padded), the pseudo-inverse of the local basis, p, h and the layer modes."""
    h = model.dx_m
    p = 1.0 / model.boundary_layer_m
    intervals = max(MIN_FIT_INTERVALS, int(math.ceil(FIT_LAYERS / (p * h))))
    intervals = min(intervals, model.intervals // 2)
    j = np.arange(intervals + 1, dtype=float)
    x = j * h
    zs = layer_modes(model.weights())
    basis = np.column_stack([np.ones_like(x), x, x**2, x**3, *_layer_columns(j, zs)])
    pinv = np.linalg.pinv(basis)
    steps = np.arange(intervals + 1)
    nodes = steps if end == "A" else model.intervals - steps
    return model.padded(nodes), pinv, p, h, zs


def resolves_layer(model: SpanModel) -> bool:
    """True if the grid resolves the clamp boundary layer (p h <= RESOLVED_PH)."""
    return model.dx_m / model.boundary_layer_m <= RESOLVED_PH


def clamp_curvature_functional(model: SpanModel, end: str, method: str = "boundary-layer"):
    """Padded node indices and weights whose dot product with y is the clamp curvature [1/m].

    `end` is "A" (x = 0) or "B" (x = L), x measured into the span from that end. `method`:
    "boundary-layer" (p s + 2 a2, any grid) or "direct" (quintic at the clamp, resolving grids only).
    """
    nodes, pinv, p, h, zs = _fit(model, end)
    if method == "boundary-layer":
        return nodes, p * pinv[1] + 2 * pinv[2]
    # direct: y = a2 x^2 + ... + a5 x^5 (y(0) = y'(0) = 0) through nodes 1..4, curvature 2 a2
    x = h * np.arange(1, 5)
    vandermonde = np.column_stack([x**2, x**3, x**4, x**5])
    return nodes[1:5], 2 * np.linalg.inv(vandermonde)[0]


def ps_displacement_functional(model: SpanModel, end: str, distance_m: float = PS_DISTANCE_M):
    """Node indices and weights of y_b, the displacement at 89 mm from the clamp [m] (see above)."""
    nodes, pinv, p, h, zs = _fit(model, end)
    xb = distance_m
    if resolves_layer(model):
        row = np.array([1.0, xb, xb**2, xb**3, *_layer_columns(np.array([xb / h]), zs)], dtype=object)
        row = np.array([float(np.ravel(v)[0]) for v in row])
    else:
        row = np.zeros(pinv.shape[0])
        row[1:4] = [xb - (1 - math.exp(-p * xb)) / p, xb**2, xb**3]
    return nodes, row @ pinv


def poffenberger_swart_constant(outer_modulus_pa, outer_wire_diameter_m, tension_n, ei_min_nm2,
                                distance_m=PS_DISTANCE_M) -> float:
    """K [Pa/m] of sigma_a = K y_b (Poffenberger & Swart 1965), p = sqrt(T / EI_min)."""
    p = math.sqrt(tension_n / ei_min_nm2)
    return outer_modulus_pa * outer_wire_diameter_m * p**2 / (4 * (math.exp(-p * distance_m) - 1 + p * distance_m))
