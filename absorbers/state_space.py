"""Time-domain form of base-excited absorbers, discretised for the span solver's step.

An absorber whose DOF q (relative to its clamp) obey M q'' + C q' + K q = -b u'' and whose clamp must
exert F = m_side u'' + b^T q'' (absorbers/stockbridge.py) acts on the conductor with
-F = -m_eff u'' - c_p u' + G, where (with z = q + M^-1 b u, x = [z, z'] - B1 u)

    m_eff = m_clamp + m_side - b^T M^-1 b        a point mass of the span
    c_p   = b^T M^-1 C M^-1 b                    a dashpot to ground at the point
    x'    = A x + (A B1 + B0) u,   A = [[0, I], [-M^-1 K, -M^-1 C]],
            B0 = [0; M^-1 K M^-1 b],  B1 = [0; M^-1 C M^-1 b]
    G     = [b^T M^-1 K, b^T M^-1 C] x + b^T M^-1 (C M^-1 C M^-1 b - K M^-1 b) u.

So the input is the clamp displacement alone (no derivatives), the form the compiled loop advances
(cable/_kernels.py). The continuous system is discretised exactly for input linear over a step
(first-order hold) with one block matrix exponential:

    expm(dt [[A, B, 0], [0, 0, I / dt], [0, 0, 0]]) = [[Phi, G1, G2], ...],
    x^{n} = Phi x^{n-1} + (G1 - G2) u^{n-1} + G2 u^{n}.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import block_diag, expm

from cable.solver import PointAttachment

from .classic import TwoDofAbsorber
from .stockbridge import StockbridgeDamper


def base_excited_attachment(mass, damping, stiffness, coupling, side_mass_kg, clamp_mass_kg,
                            position_m, dt_s, name="") -> PointAttachment:
    """PointAttachment of a base-excited linear absorber (module docstring), exact FOH at dt_s [s]."""
    m = np.atleast_2d(mass)
    c = np.atleast_2d(damping)
    k = np.atleast_2d(stiffness)
    b = np.atleast_1d(coupling).astype(float)
    n = m.shape[0]
    m_inv_b = np.linalg.solve(m, b)
    m_inv_k = np.linalg.solve(m, k)
    m_inv_c = np.linalg.solve(m, c)
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-m_inv_k, -m_inv_c]])
    b0 = np.concatenate([np.zeros(n), m_inv_k @ m_inv_b])
    b1 = np.concatenate([np.zeros(n), m_inv_c @ m_inv_b])
    b_in = a @ b1 + b0
    size = 2 * n
    block = np.zeros((size + 2, size + 2))
    block[:size, :size] = a * dt_s
    block[:size, size] = b_in * dt_s
    block[size, size + 1] = 1.0
    exp = expm(block)
    phi, g1, g2 = exp[:size, :size], exp[:size, size], exp[:size, size + 1]
    output = np.concatenate([b @ m_inv_k, b @ m_inv_c])
    direct = b @ (m_inv_c @ m_inv_c @ m_inv_b - m_inv_k @ m_inv_b)
    return PointAttachment(
        position_m=position_m,
        mass_kg=clamp_mass_kg + side_mass_kg - b @ m_inv_b,
        damping_ns_per_m=float(b @ m_inv_c @ m_inv_b),
        ad=phi, b0=(g1 - g2)[:, None], b1=g2[:, None],
        cd=output[None, :], dd=np.array([[direct]]), name=name)


def damper_attachment(damper: StockbridgeDamper, position_m, dt_s, name="") -> PointAttachment:
    """Both sides of a Stockbridge damper as one attachment (modal viscous messenger damping)."""
    sides = damper.side_models()
    return base_excited_attachment(
        block_diag(*(s.mass for s in sides)), block_diag(*(s.viscous_damping() for s in sides)),
        block_diag(*(s.stiffness for s in sides)), np.concatenate([s.coupling for s in sides]),
        sum(s.total_mass_kg for s in sides), damper.clamp_mass_kg, position_m, dt_s, name or damper.name)


def absorber_attachment(absorber: TwoDofAbsorber, position_m, dt_s, name="") -> PointAttachment:
    """The lecture's absorber mass m2 on spring k2 and dashpot c2, clamped to the span at a point."""
    return base_excited_attachment([[absorber.m2]], [[absorber.c2]], [[absorber.k2]], [absorber.m2],
                                   absorber.m2, 0.0, position_m, dt_s, name)
