"""Plain NumPy twin of the compiled time loop (cable/_kernels.py), for tests and benchmarks.

Same arithmetic, vectorised over the nodes, one Python iteration per step. It takes the same arrays
as `_kernels.advance` and must agree with it to round-off.
"""

from __future__ import annotations

import numpy as np

from .grid import GHOSTS


def fill_ghosts(y, intervals, sign):
    """Mirror the ghost nodes (see _kernels.fill_ghosts)."""
    g = GHOSTS
    j = np.arange(1, g + 1)
    y[g - j] = sign * y[g + j]
    y[g + intervals + j] = sign * y[g + intervals - j]


def stiffness(y, intervals, weights):
    """(K y) at the interior nodes, as a slice-aligned array."""
    g = GHOSTS
    i = slice(g + 1, g + intervals)
    out = weights[0] * y[i]
    for o in (1, 2, 3):
        out = out + weights[o] * (y[g + 1 - o:g + intervals - o] + y[g + 1 + o:g + intervals + o])
    return out


def advance(y_prev, y_curr, intervals, ghost_sign, weights, node_mass, node_damping, node_length,
            dt, t0, steps, node_load, load_omega, pt_nodes, pt_weights, pt_mass, pt_damping, woodbury,
            harmonic, ad, b0, b1, cd, dd, att_state, u_prev, rec_nodes, rec_weights, record_every,
            record_offset, records, energy):
    """NumPy version of `_kernels.advance` (same arguments, same in-place updates)."""
    g = GHOSTS
    inner = slice(g + 1, g + intervals)
    d = node_mass / dt**2 + node_damping / (2 * dt)
    c_curr = 2 * node_mass / dt**2
    c_prev = node_mass / dt**2 - node_damping / (2 * dt)
    y_prev = y_prev.copy()
    y_curr = y_curr.copy()
    row = record_offset
    for step in range(steps):
        t = t0 + step * dt
        fill_ghosts(y_curr, intervals, ghost_sign)
        u_curr = np.sum(pt_weights * y_curr[pt_nodes], axis=1)
        att_state[:] = ad @ att_state + b0 @ u_prev + b1 @ u_curr
        force = cd @ att_state + dd @ u_curr
        source = np.zeros_like(force)
        for p, amp, omega, phase in harmonic:
            source[int(p)] += amp * np.sin(omega * t + phase)
        y_next = np.zeros_like(y_curr)
        y_next[inner] = (c_curr * y_curr[inner] - c_prev * y_prev[inner]
                         - node_length * stiffness(y_curr, intervals, weights)
                         + node_length * np.sin(load_omega * t) * node_load[inner]) / d
        rhs = force + source + pt_mass * (2 * u_curr - u_prev) / dt**2 + pt_damping * u_prev / (2 * dt)
        np.add.at(y_next, pt_nodes, pt_weights * rhs[:, None] / d)
        corr = woodbury @ np.sum(pt_weights * y_next[pt_nodes], axis=1)
        np.add.at(y_next, pt_nodes, -pt_weights * corr[:, None] / d)
        u_next = np.sum(pt_weights * y_next[pt_nodes], axis=1)
        du = u_next - u_prev
        energy[0] += np.sum(force * du) * 0.5
        energy[1] += np.sum(source * du) * 0.5 + 0.5 * node_length * np.sin(load_omega * t) * np.sum(
            node_load[inner] * (y_next[inner] - y_prev[inner]))
        energy[2] += node_damping * np.sum((y_next[inner] - y_prev[inner]) ** 2) / (4 * dt)
        energy[3] += np.sum(pt_damping * du**2) / (4 * dt)
        u_prev[:] = u_curr
        y_prev, y_curr = y_curr, y_next
        if (step + 1) % record_every == 0:
            fill_ghosts(y_curr, intervals, ghost_sign)
            records[row] = np.sum(rec_weights * y_curr[rec_nodes], axis=1)
            row += 1
    return y_prev, y_curr
