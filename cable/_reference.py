"""Plain NumPy twin of the compiled time loop (cable/_kernels.py), for tests and benchmarks.

Same arithmetic, vectorised over the nodes, one Python iteration per step. It takes the same arrays
as `_kernels.advance` and must agree with it to round-off.
"""

from __future__ import annotations

import numpy as np

from wind._kernels import WIND_POWER_CURVE, WIND_WAKE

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
            dt, t0, steps, node_load, load_omega, wind_model, wind_force, wind_state_a, wind_state_b,
            wake_omega, wake_lift, wake_eps, wake_coupling, pc_table, pc_step, pc_omega, pc_alpha, pt_nodes,
            pt_weights, pt_mass, pt_damping, woodbury, harmonic, ad, b0, b1, cd, dd, att_state, u_prev,
            rec_nodes, rec_weights, record_every, record_offset, records, point_records, envelope,
            energy, point_energy):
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
        wind = np.zeros(intervals - 1)
        if wind_model == WIND_WAKE:
            wind = wake_lift[inner] * wind_state_b[inner]
        elif wind_model == WIND_POWER_CURVE:
            c_t, s_t = np.cos(pc_omega * t), np.sin(pc_omega * t)
            wind_state_a[inner] += pc_alpha * (2 * y_curr[inner] * c_t - wind_state_a[inner])
            wind_state_b[inner] += pc_alpha * (-2 * y_curr[inner] * s_t - wind_state_b[inner])
            re, im = wind_state_a[inner], wind_state_b[inner]
            amplitude = np.sqrt(re**2 + im**2)
            x = amplitude / pc_step
            last = len(pc_table) - 1
            inside = np.interp(np.minimum(x, last), np.arange(last + 1), pc_table)
            coefficient = np.where(x >= last, pc_table[last] * (last / np.maximum(x, last)) ** 2, inside)
            wind = coefficient * (-pc_omega * (re * s_t + im * c_t))
        y_next = np.zeros_like(y_curr)
        y_next[inner] = (c_curr * y_curr[inner] - c_prev * y_prev[inner]
                         - node_length * stiffness(y_curr, intervals, weights)
                         + node_length * np.sin(load_omega * t) * node_load[inner]
                         + node_length * wind) / d
        rhs = force + source + pt_mass * (2 * u_curr - u_prev) / dt**2 + pt_damping * u_prev / (2 * dt)
        np.add.at(y_next, pt_nodes, pt_weights * rhs[:, None] / d)
        corr = woodbury @ np.sum(pt_weights * y_next[pt_nodes], axis=1)
        np.add.at(y_next, pt_nodes, -pt_weights * corr[:, None] / d)
        u_next = np.sum(pt_weights * y_next[pt_nodes], axis=1)
        du = u_next - u_prev
        point_energy[:, 0] += force * du * 0.5
        point_energy[:, 1] += pt_damping * du**2 / (4 * dt)
        energy[0] += np.sum(source * du) * 0.5 + 0.5 * node_length * np.sin(load_omega * t) * np.sum(
            node_load[inner] * (y_next[inner] - y_prev[inner]))
        energy[1] += node_damping * np.sum((y_next[inner] - y_prev[inner]) ** 2) / (4 * dt)
        energy[2] += 0.5 * node_length * np.sum(wind * (y_next[inner] - y_prev[inner]))
        total_force = (force + source - pt_mass * (u_next - 2 * u_curr + u_prev) / dt**2
                       - pt_damping * du / (2 * dt))
        if wind_model == WIND_WAKE:
            accel = (y_next[inner] - 2 * y_curr[inner] + y_prev[inner]) / dt**2
            om = wake_omega[inner]
            q = wind_state_b[inner]
            a = 0.5 * wake_eps * om * (q * q - 1) * dt
            q_next = (2 * q - wind_state_a[inner] * (1 - a) - dt**2 * om**2 * q
                      + dt**2 * wake_coupling * accel) / (1 + a)
            wind_state_a[inner] = q
            wind_state_b[inner] = q_next
        u_prev[:] = u_curr
        y_prev, y_curr = y_curr, y_next
        if (step + 1) % record_every == 0:
            fill_ghosts(y_curr, intervals, ghost_sign)
            records[row] = np.sum(rec_weights * y_curr[rec_nodes], axis=1)
            point_records[row] = total_force
            if len(envelope):
                envelope[inner] = np.maximum(envelope[inner], np.abs(y_curr[inner]))
            row += 1
    return y_prev, y_curr
