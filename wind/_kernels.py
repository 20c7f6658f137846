"""Compiled wind pieces (Numba; float arrays and scalars in SI units).

Wake oscillator (Facchinetti, de Langre & Biolley 2004, J. Fluids Struct. 19), per node, dimensional:

    q'' + eps Omega (q^2 - 1) q' + Omega^2 q = (A / D) y''        Omega = 2 pi St U / D

discretised with central differences, the damping term centred:

    q^{n+1} [1 + a] = 2 q^n - q^{n-1} [1 - a] - dt^2 Omega^2 q^n + dt^2 (A/D) y''^n,
    a = eps Omega (q_n^2 - 1) dt / 2.

Power-curve forcing: a force per unit length in phase with the local velocity of the motion at the
Strouhal frequency w, F = c(|A|) Re(i w A e^{i w t}) with c(a) = 2 P(a) / (w^2 a^2), so that on
y = a cos(w t + phi) its cycle average is P(a). A is the node's displacement phasor, demodulated and
low-pass filtered, A <- A + alpha (2 y e^{-i w t} - A), alpha = dt / tau with tau three Strouhal
periods: the energy balance method's single-frequency assumption made explicit, so that the force
feeds no other frequency (a force on the whole velocity pumps every mode and the clamps' boundary
layer). c(a) is tabulated on a uniform amplitude grid (wind/forcing.py) and interpolated linearly;
above the table the power is held at its last value (c ~ 1 / a^2).
"""

from __future__ import annotations

import numpy as np
from numba import njit

#: Wind model codes of the span loop (cable/_kernels.advance).
WIND_NONE, WIND_WAKE, WIND_POWER_CURVE = 0, 1, 2


@njit(cache=True, error_model="numpy")
def wake_update(q_prev, q_curr, q_next, accel, omega, eps, coupling, dt, first, last):
    """q_next from (q_prev, q_curr) and the structural acceleration, nodes first..last-1."""
    dt2 = dt * dt
    for i in range(first, last):
        a = 0.5 * eps * omega[i] * (q_curr[i] * q_curr[i] - 1.0) * dt
        q_next[i] = (2.0 * q_curr[i] - q_prev[i] * (1.0 - a) - dt2 * omega[i] * omega[i] * q_curr[i]
                     + dt2 * coupling * accel[i]) / (1.0 + a)


@njit(cache=True, error_model="numpy")
def power_curve_coefficient(amplitude, table, step):
    """c(a) [N s/m^2] from the uniform table table[k] = c(k step); P held constant above the table."""
    x = amplitude / step
    last = table.shape[0] - 1
    if x >= last:
        return table[last] * (last / x) ** 2
    k = int(x)
    t = x - k
    return table[k] * (1.0 - t) + table[k + 1] * t


@njit(cache=True, error_model="numpy")
def power_curve_forces(y, t, omega, alpha, state_re, state_im, table, step, first, last, out):
    """Power-curve force per unit length [N/m] at nodes first..last-1 (module docstring).

    Updates the demodulated phasor (state_re, state_im) with the displacement y at time t, then
    out[i] = c(|A_i|) Re(i omega A_i e^{i omega t}).
    """
    cos_t = np.cos(omega * t)
    sin_t = np.sin(omega * t)
    for i in range(first, last):
        re = state_re[i] + alpha * (2.0 * y[i] * cos_t - state_re[i])
        im = state_im[i] + alpha * (-2.0 * y[i] * sin_t - state_im[i])
        state_re[i] = re
        state_im[i] = im
        out[i] = power_curve_coefficient(np.sqrt(re * re + im * im), table, step) * (-omega * (re * sin_t + im * cos_t))


@njit(cache=True, error_model="numpy")
def cylinder_with_wake(mass, damping, stiffness, lift, omega, eps, coupling, dt, steps, y0, q0,
                       record_every, out_y, out_q):
    """1-DOF cylinder m y'' + c y' + k y = lift q coupled to one wake oscillator (leapfrog).

    Per unit length: mass [kg/m], damping [N s/m^2], stiffness [N/m^2], lift = rho U^2 D C_L0 / 4
    [N/m]. Records y and q every `record_every` steps into out_y, out_q.
    """
    y_prev, y_curr = y0, y0
    q_prev, q_curr = q0, q0
    om = np.array([omega])
    qp = np.array([q_prev])
    qc = np.array([q_curr])
    qn = np.zeros(1)
    acc = np.zeros(1)
    row = 0
    d = mass / (dt * dt) + damping / (2 * dt)
    for step in range(steps):
        force = lift * qc[0]
        y_next = (2 * mass / (dt * dt) * y_curr - (mass / (dt * dt) - damping / (2 * dt)) * y_prev
                  - stiffness * y_curr + force) / d
        acc[0] = (y_next - 2 * y_curr + y_prev) / (dt * dt)
        wake_update(qp, qc, qn, acc, om, eps, coupling, dt, 0, 1)
        qp[0], qc[0] = qc[0], qn[0]
        y_prev, y_curr = y_curr, y_next
        if (step + 1) % record_every == 0:
            out_y[row] = y_curr
            out_q[row] = qc[0]
            row += 1
