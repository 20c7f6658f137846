"""Compiled time loop of the span model (Numba, float arrays and scalars in SI units only).

The semi-discrete equation of node j (length h of conductor) is

    h m y_j'' + h c y_j' + h (K y)_j = sum_p w_pj F_p ,        F_p = -m_p u_p'' - c_p u_p' + G_p

where K is the seven-point stiffness (cable/grid.py), u_p = sum_j w_pj y_j is the displacement at
point p (cubic Lagrange weights w_pj, so any position between nodes), m_p and c_p are a lumped mass
and a dashpot to ground at the point, and G_p is the force of the linear attachments (dampers) and of
harmonic sources. Leapfrog, with the viscous terms centred, gives for y^{n+1}

    (d I + W Lambda W^T) y^{n+1} = rhs,    d = h (m / dt^2 + c / (2 dt)),
    Lambda_p = m_p / dt^2 + c_p / (2 dt),

solved exactly by the Woodbury identity with the small constant matrix R built once in Python
(cable/model.py): y^{n+1} = z - W R W^T z / d with z = rhs / d.

Attachments are one linear state-space system driven by the point displacements u (first-order-hold
discretisation: exact for input linear over a step):

    s^n = Ad s^{n-1} + B0 u^{n-1} + B1 u^n,     G = Cd s^n + Dd u^n.

Every step also accumulates the discrete energy exchange terms, so that with the stored energy of
`stored_energy` (span plus point masses) the balance closes to round-off:
    energy[0] += work of the harmonic sources           sum_p G_src,p (u_p^{n+1} - u_p^{n-1}) / 2, plus
                                                        the distributed load h f_j (y_j^{n+1} - y_j^{n-1}) / 2
    energy[1] += viscous dissipation of the span        h c sum_j (y_j^{n+1} - y_j^{n-1})^2 / (4 dt)
    energy[2] += work of the wind on the span           h sum_j F_j^n (y_j^{n+1} - y_j^{n-1}) / 2
    point_energy[p, 0] += work of attachment p on the span   G_att,p (u_p^{n+1} - u_p^{n-1}) / 2
    point_energy[p, 1] += dissipation of its dashpot         c_p (u_p^{n+1} - u_p^{n-1})^2 / (4 dt)
so stored(n) - stored(0) = energy[0] - energy[1] + energy[2] + sum_p (point_energy[p, 0] - point_energy[p, 1]).

Wind (wind/_kernels.py) is a force per unit length F_j^n at each node: the lift of a wake oscillator
(lift_j q_j^n, advanced after the span with the span's acceleration) or the power-curve force on the
motion at the Strouhal frequency (wind/_kernels.py: demodulated phasor, c(|A|) times its velocity).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from wind._kernels import WIND_NONE, WIND_WAKE, power_curve_forces, wake_update

GHOSTS = 3


@njit(cache=True, error_model="numpy")
def fill_ghosts(y, intervals, sign):
    """Mirror the three ghost nodes at each end: sign -1 pinned (odd), +1 clamped (even)."""
    g = GHOSTS
    for j in range(1, g + 1):
        y[g - j] = sign * y[g + j]
        y[g + intervals + j] = sign * y[g + intervals - j]


@njit(cache=True, error_model="numpy")
def apply_stiffness(y, intervals, weights, out):
    """out[i] = (K y)_i at the interior nodes (padded indexing; ghosts must be filled) [N/m^2]."""
    g = GHOSTS
    w0, w1, w2, w3 = weights[0], weights[1], weights[2], weights[3]
    for i in range(g + 1, g + intervals):
        out[i] = (w0 * y[i] + w1 * (y[i - 1] + y[i + 1]) + w2 * (y[i - 2] + y[i + 2])
                  + w3 * (y[i - 3] + y[i + 3]))


@njit(cache=True, error_model="numpy")
def point_values(y, nodes, weights, out):
    """out[p] = sum_k weights[p, k] y[nodes[p, k]] (padded node indices)."""
    for p in range(nodes.shape[0]):
        acc = 0.0
        for k in range(nodes.shape[1]):
            acc += weights[p, k] * y[nodes[p, k]]
        out[p] = acc


@njit(cache=True, error_model="numpy", boundscheck=False,
      fastmath={"reassoc", "contract", "nsz", "arcp"})
def advance(y_prev, y_curr, intervals, ghost_sign, weights, node_mass, node_damping, node_length,
            dt, t0, steps, node_load, load_omega,
            wind_model, wind_force, wind_state_a, wind_state_b, wake_omega, wake_lift, wake_eps,
            wake_coupling, pc_table, pc_step, pc_omega, pc_alpha,
            pt_nodes, pt_weights, pt_mass, pt_damping, woodbury, harmonic,
            ad, b0, b1, cd, dd, att_state, u_prev,
            rec_nodes, rec_weights, record_every, record_offset, records, point_records, envelope,
            energy, point_energy):
    """Advance the span `steps` leapfrog steps from (y^{n-1}, y^n) = (y_prev, y_curr), in place.

    Parameters
    ----------
    y_prev, y_curr : (N + 1 + 6,) float arrays
        Displacements [m] at the two latest levels, padded with three ghost nodes each end; on return
        they hold the two latest levels after `steps` steps.
    intervals : int
        N, the number of grid intervals.
    ghost_sign : float
        -1 for pinned ends, +1 for clamped ends.
    weights : (4,) float array
        Stiffness stencil (centre, +-1, +-2, +-3) [N/m^4 * m].
    node_mass, node_damping, node_length : float
        h m [kg], h c [N s/m] and h [m] of one node.
    dt, t0 : float
        Step [s] and the time of y_curr [s].
    steps : int
        Number of steps.
    node_load, load_omega : (N + 1 + 6,) float array, float
        Distributed load per unit length [N/m] at each node, applied as node_load sin(load_omega t):
        the per-node force hook (an all-zero array costs nothing).
    wind_model : int
        WIND_NONE, WIND_WAKE or WIND_POWER_CURVE.
    wind_force : (N + 7,) float array
        Scratch: the wind force per unit length of the current step [N/m].
    wind_state_a, wind_state_b : (N + 7,) float arrays
        Per-node wind state, updated in place: the wake variable at the two latest levels (wake
        oscillator), or the real and imaginary part of the demodulated displacement phasor at the
        Strouhal frequency (power curve).
    wake_omega, wake_lift : (N + 7,) float arrays
        Omega = 2 pi St U / D [rad/s] and rho U^2 D C_L0 / 4 [N/m] at each node.
    wake_eps, wake_coupling : float
        eps [-] and A / D [1/m] of the wake oscillator.
    pc_table, pc_step, pc_omega, pc_alpha : float array, float, float, float
        Power-curve coefficient c(k pc_step) [N s/m^2], its amplitude step [m], the Strouhal angular
        frequency [rad/s], and the per-step weight dt / tau of the phasor's low-pass filter.
    pt_nodes, pt_weights : (P, 4) arrays
        Padded node indices and interpolation weights of the attachment points.
    pt_mass, pt_damping : (P,) float arrays
        Lumped mass [kg] and dashpot to ground [N s/m] at each point.
    woodbury : (P, P) float array
        R of the Woodbury correction (module docstring).
    harmonic : (H, 4) float array
        Harmonic point sources: point index, amplitude [N], angular frequency [rad/s], phase [rad];
        F = amplitude sin(omega t + phase).
    ad, b0, b1, cd, dd : float arrays
        Attachment state-space matrices (S x S, S x P, S x P, P x S, P x P).
    att_state, u_prev : float arrays
        Attachment state s^{n} and point displacements u^{n-1}... updated in place.
    rec_nodes, rec_weights : (Q, K) arrays
        Linear output functionals, out_q = sum_k rec_weights[q, k] y[rec_nodes[q, k]].
    record_every, record_offset : int
        A record is written after every `record_every`-th step; the first record of this call
        goes to row `record_offset` of `records`.
    records : (R, Q) float array
        Output buffer, one row per record.
    point_records : (R, P) float array
        Force of every attachment point on the span at each record [N] (attachment, source, point
        mass and dashpot together, the mass term centred at the record step).
    envelope : (N + 7,) or (0,) float array
        Running maximum of |y| at each node over the records [m]; length 0 switches it off.
    energy, point_energy : (3,) and (P, 2) float arrays
        Accumulated energy exchanges [J] (module docstring), updated in place.
    """
    g = GHOSTS
    n_points = pt_nodes.shape[0]
    n_state = att_state.shape[0]
    mass_dt2 = node_mass / (dt * dt)
    damp_2dt = node_damping / (2.0 * dt)
    d = mass_dt2 + damp_2dt
    c_curr = 2.0 * mass_dt2
    c_prev = mass_dt2 - damp_2dt
    scale = node_length / d
    s0 = c_curr / d - scale * weights[0]
    s1 = scale * weights[1]
    s2 = scale * weights[2]
    s3 = scale * weights[3]
    r_prev = c_prev / d
    first = np.uint64(g + 1)
    last = np.uint64(g + intervals)
    one, two, three = np.uint64(1), np.uint64(2), np.uint64(3)
    wake_next = np.zeros_like(wind_state_b)
    work_wind = 0.0
    inv_dt2 = 1.0 / (dt * dt)
    y_next = np.zeros_like(y_curr)
    u_curr = np.empty(n_points)
    u_next = np.empty(n_points)
    force = np.empty(n_points)
    source = np.zeros(n_points)
    rhs_point = np.empty(n_points)
    corr = np.empty(n_points)
    new_state = np.empty(n_state)
    work_src = 0.0
    dissipated = 0.0
    total_force = np.zeros(n_points)
    track_envelope = envelope.shape[0] > 0
    row = record_offset
    has_load = False
    for i in range(first, last):
        if node_load[i] != 0.0:
            has_load = True
    for step in range(steps):
        t = t0 + step * dt
        fill_ghosts(y_curr, intervals, ghost_sign)
        point_values(y_curr, pt_nodes, pt_weights, u_curr)
        # attachments: s^n = Ad s^{n-1} + B0 u^{n-1} + B1 u^n ; G = Cd s^n + Dd u^n
        for a in range(n_state):
            acc = 0.0
            for b in range(n_state):
                acc += ad[a, b] * att_state[b]
            for p in range(n_points):
                acc += b0[a, p] * u_prev[p] + b1[a, p] * u_curr[p]
            new_state[a] = acc
        for a in range(n_state):
            att_state[a] = new_state[a]
        for p in range(n_points):
            acc = 0.0
            for a in range(n_state):
                acc += cd[p, a] * att_state[a]
            for q in range(n_points):
                acc += dd[p, q] * u_curr[q]
            force[p] = acc
            source[p] = 0.0
        for h in range(harmonic.shape[0]):
            p = int(harmonic[h, 0])
            source[p] += harmonic[h, 1] * np.sin(harmonic[h, 2] * t + harmonic[h, 3])
        # interior update, z = rhs / d, with the constants folded into one seven-point stencil
        # unsigned index and offsets: no negative-index wraparound select, so the loop vectorises
        # with contiguous loads (a signed offset would turn every load into a gather)
        for i in range(first, last):
            y_next[i] = (s0 * y_curr[i] - s1 * (y_curr[i - one] + y_curr[i + one])
                         - s2 * (y_curr[i - two] + y_curr[i + two])
                         - s3 * (y_curr[i - three] + y_curr[i + three]) - r_prev * y_prev[i])
        if wind_model != WIND_NONE:
            if wind_model == WIND_WAKE:
                for i in range(first, last):
                    wind_force[i] = wake_lift[i] * wind_state_b[i]
            else:
                power_curve_forces(y_curr, t, pc_omega, pc_alpha, wind_state_a, wind_state_b, pc_table, pc_step,
                                   first, last, wind_force)
            for i in range(first, last):
                y_next[i] += scale * wind_force[i]
        if has_load:
            load_phase = np.sin(load_omega * t)
            load_scale = scale * load_phase
            for i in range(first, last):
                y_next[i] += load_scale * node_load[i]
        # point loads: external force plus the explicit part of the point mass and dashpot
        for p in range(n_points):
            rhs_point[p] = (force[p] + source[p] + pt_mass[p] * (2.0 * u_curr[p] - u_prev[p]) / (dt * dt)
                            + pt_damping[p] * u_prev[p] / (2.0 * dt))
            for k in range(4):
                y_next[pt_nodes[p, k]] += pt_weights[p, k] * rhs_point[p] / d
        # Woodbury correction for the implicit part of the point masses and dashpots
        point_values(y_next, pt_nodes, pt_weights, u_next)
        for p in range(n_points):
            acc = 0.0
            for q in range(n_points):
                acc += woodbury[p, q] * u_next[q]
            corr[p] = acc
        for p in range(n_points):
            for k in range(4):
                y_next[pt_nodes[p, k]] -= pt_weights[p, k] * corr[p] / d
        # energy exchange over the step, at the supports the nodes are fixed
        point_values(y_next, pt_nodes, pt_weights, u_next)
        for p in range(n_points):
            du = u_next[p] - u_prev[p]
            point_energy[p, 0] += force[p] * du * 0.5
            work_src += source[p] * du * 0.5
            point_energy[p, 1] += pt_damping[p] * du * du / (4.0 * dt)
            total_force[p] = (force[p] + source[p]
                              - pt_mass[p] * (u_next[p] - 2.0 * u_curr[p] + u_prev[p]) / (dt * dt)
                              - pt_damping[p] * du / (2.0 * dt))
        acc = 0.0
        for i in range(first, last):
            dy = y_next[i] - y_prev[i]
            acc += dy * dy
        dissipated += node_damping * acc / (4.0 * dt)
        if has_load:
            acc = 0.0
            for i in range(first, last):
                acc += node_load[i] * (y_next[i] - y_prev[i])
            work_src += 0.5 * node_length * load_phase * acc
        if wind_model != WIND_NONE:
            acc = 0.0
            for i in range(first, last):
                acc += wind_force[i] * (y_next[i] - y_prev[i])
            work_wind += 0.5 * node_length * acc
        if wind_model == WIND_WAKE:
            # the wake sees the span's acceleration of this step, stored in wind_force as scratch
            for i in range(first, last):
                wind_force[i] = (y_next[i] - 2.0 * y_curr[i] + y_prev[i]) * inv_dt2
            wake_update(wind_state_a, wind_state_b, wake_next, wind_force, wake_omega, wake_eps,
                        wake_coupling, dt, first, last)
            for i in range(first, last):
                wind_state_a[i] = wind_state_b[i]
                wind_state_b[i] = wake_next[i]
        # rotate levels: prev <- curr <- next
        for p in range(n_points):
            u_prev[p] = u_curr[p]
        y_prev, y_curr, y_next = y_curr, y_next, y_prev
        if (step + 1) % record_every == 0:
            fill_ghosts(y_curr, intervals, ghost_sign)
            for q in range(rec_nodes.shape[0]):
                acc = 0.0
                for k in range(rec_nodes.shape[1]):
                    acc += rec_weights[q, k] * y_curr[rec_nodes[q, k]]
                records[row, q] = acc
            for p in range(n_points):
                point_records[row, p] = total_force[p]
            if track_envelope:
                for i in range(first, last):
                    value = abs(y_curr[i])
                    if value > envelope[i]:
                        envelope[i] = value
            row += 1
    energy[0] += work_src
    energy[1] += dissipated
    energy[2] += work_wind
    return y_prev, y_curr


@njit(cache=True, error_model="numpy")
def stored_energy(y_prev, y_curr, intervals, ghost_sign, weights, node_mass, node_length, dt,
                  pt_nodes, pt_weights, pt_mass, scratch):
    """Discrete energy conserved by leapfrog between levels n-1 and n [J]:

        E^{n-1/2} = (h m / 2) sum ((y^n - y^{n-1}) / dt)^2 + (h / 2) sum y^n . K y^{n-1}
                    + sum_p (m_p / 2) ((u_p^n - u_p^{n-1}) / dt)^2
    """
    g = GHOSTS
    fill_ghosts(y_prev, intervals, ghost_sign)
    apply_stiffness(y_prev, intervals, weights, scratch)
    kinetic = 0.0
    potential = 0.0
    for i in range(g + 1, g + intervals):
        v = (y_curr[i] - y_prev[i]) / dt
        kinetic += v * v
        potential += y_curr[i] * scratch[i]
    points = 0.0
    for p in range(pt_nodes.shape[0]):
        u_now = 0.0
        u_before = 0.0
        for k in range(pt_nodes.shape[1]):
            u_now += pt_weights[p, k] * y_curr[pt_nodes[p, k]]
            u_before += pt_weights[p, k] * y_prev[pt_nodes[p, k]]
        v = (u_now - u_before) / dt
        points += 0.5 * pt_mass[p] * v * v
    return 0.5 * node_mass * kinetic + 0.5 * node_length * potential + points
