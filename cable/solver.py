"""Time-domain driver of the span: assembles the kernel arrays and advances them in chunks.

Plug-ins reach the compiled loop as numbers only:

* `PointAttachment`: a lumped mass, a dashpot to ground and a linear state-space system (first-order
  hold, one input: the displacement at the point, one output: the force on the span), the form that
  absorbers/ compiles dampers to;
* `HarmonicForce`: F = amplitude sin(2 pi f t + phase) at a point;
* `DistributedLoad`: a load per unit length q(x) sin(2 pi f t), the per-node force hook;
* `wind`: a force per unit length at every node from a compiled wind model (wind/forcing.py
  builds its arrays: model code, wake-oscillator or power-curve parameters);
* `outputs`: linear functionals of the nodal displacements recorded every `record_every` steps
  (probes, clamp curvature: cable/strain.py).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import _kernels
from .errors import InputError
from .grid import GHOSTS
from .model import SpanModel


@dataclass(frozen=True)
class PointAttachment:
    """A linear attachment at a point of the span (module docstring).

    The state-space matrices follow s^n = ad s^{n-1} + b0 u^{n-1} + b1 u^n, G = cd s^n + dd u^n with
    u the point displacement [m] and G the force on the span [N], already discretised for the step.
    """

    position_m: float
    mass_kg: float = 0.0
    damping_ns_per_m: float = 0.0
    ad: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    b0: np.ndarray = field(default_factory=lambda: np.zeros((0, 1)))
    b1: np.ndarray = field(default_factory=lambda: np.zeros((0, 1)))
    cd: np.ndarray = field(default_factory=lambda: np.zeros((1, 0)))
    dd: np.ndarray = field(default_factory=lambda: np.zeros((1, 1)))
    name: str = ""

    @property
    def states(self) -> int:
        return self.ad.shape[0]


@dataclass(frozen=True)
class HarmonicForce:
    """Point force amplitude sin(2 pi f t + phase) [N] at `position_m` [m]."""

    position_m: float
    amplitude_n: float
    frequency_hz: float
    phase_rad: float = 0.0


@dataclass(frozen=True)
class DistributedLoad:
    """Load per unit length amplitude_n_per_m(x) sin(2 pi f t) [N/m] over the span.

    `amplitude_n_per_m` holds one value per grid node (N + 1, supports included).
    """

    amplitude_n_per_m: np.ndarray
    frequency_hz: float


def _block_diagonal(attachments):
    """Stack the attachments' state-space systems into one block-diagonal system."""
    n_points = len(attachments)
    n_state = sum(a.states for a in attachments)
    ad = np.zeros((n_state, n_state))
    b0 = np.zeros((n_state, n_points))
    b1 = np.zeros((n_state, n_points))
    cd = np.zeros((n_points, n_state))
    dd = np.zeros((n_points, n_points))
    offset = 0
    for p, att in enumerate(attachments):
        s = slice(offset, offset + att.states)
        ad[s, s] = att.ad
        b0[s, p] = att.b0[:, 0]
        b1[s, p] = att.b1[:, 0]
        cd[p, s] = att.cd[0]
        dd[p, p] = att.dd[0, 0]
        offset += att.states
    return ad, b0, b1, cd, dd


class SpanSolver:
    """Leapfrog integration of a `SpanModel` with attachments, sources and recorded outputs.

    Parameters
    ----------
    model : SpanModel
    attachments : sequence of PointAttachment
    sources : sequence of HarmonicForce
    outputs : (Q, K) node indices and weights, optional
        Linear functionals recorded each `record_every` steps (padded node indices).
    record_every : int
    """

    def __init__(self, model: SpanModel, attachments=(), sources=(), outputs=None, record_every=1,
                 load: DistributedLoad | None = None, wind=None, track_envelope=False):
        self.model = model
        self.record_every = int(record_every)
        if self.record_every < 1:
            raise InputError("record_every: must be a whole number >= 1")
        points = [a.position_m for a in attachments] + [s.position_m for s in sources]
        n_att = len(attachments)
        all_attachments = list(attachments) + [PointAttachment(position_m=s.position_m) for s in sources]
        self.n_points = len(points)
        self.pt_nodes = np.zeros((self.n_points, 4), dtype=np.int64)
        self.pt_weights = np.zeros((self.n_points, 4))
        for p, x in enumerate(points):
            self.pt_nodes[p], self.pt_weights[p] = model.interpolation(x)
        self.pt_mass = np.array([a.mass_kg for a in all_attachments], dtype=float)
        self.pt_damping = np.array([a.damping_ns_per_m for a in all_attachments], dtype=float)
        self.ad, self.b0, self.b1, self.cd, self.dd = _block_diagonal(all_attachments)
        self.harmonic = np.array([[n_att + i, s.amplitude_n, 2 * np.pi * s.frequency_hz, s.phase_rad]
                                  for i, s in enumerate(sources)], dtype=float).reshape(-1, 4)
        self.dt = model.grid.dt_s
        h = model.dx_m
        self.node_mass = h * model.mass_kg_per_m
        self.node_damping = h * model.damping_ns_per_m2
        self.node_length = h
        self.weights = model.weights()
        self.woodbury = self._woodbury()
        size = model.intervals + 1 + 2 * GHOSTS
        self.node_load = np.zeros(size)
        self.load_omega = 0.0
        if load is not None:
            amplitude = np.asarray(load.amplitude_n_per_m, dtype=float)
            if amplitude.shape != (model.intervals + 1,):
                raise InputError(f"distributed load: expected {model.intervals + 1} nodal values")
            self.node_load[GHOSTS:GHOSTS + model.intervals + 1] = amplitude
            self.load_omega = 2 * np.pi * load.frequency_hz
        self._set_wind(wind, size)
        self.y_prev = np.zeros(size)
        self.y_curr = np.zeros(size)
        self.att_state = np.zeros(self.ad.shape[0])
        self.u_prev = np.zeros(self.n_points)
        self.energy = np.zeros(3)
        self.point_energy = np.zeros((self.n_points, 2))
        self.envelope = np.zeros(size if track_envelope else 0)
        self.time_s = 0.0
        self.steps_done = 0
        if outputs is None:
            outputs = (np.zeros((0, 1), dtype=np.int64), np.zeros((0, 1)))
        self.rec_nodes = np.ascontiguousarray(outputs[0], dtype=np.int64)
        self.rec_weights = np.ascontiguousarray(outputs[1], dtype=float)
        self._scratch = np.zeros(size)

    def _set_wind(self, wind, size):
        """Padded per-node wind arrays for the kernel (zeros and model 0 without wind)."""
        n = self.model.intervals + 1
        nodes = slice(GHOSTS, GHOSTS + n)
        self.wind_model = 0 if wind is None else int(wind.model)
        self.wind_force = np.zeros(size)
        self.wind_state_a = np.zeros(size)
        self.wind_state_b = np.zeros(size)
        self.wake_omega = np.zeros(size)
        self.wake_lift = np.zeros(size)
        self.wake_eps = self.wake_coupling = 0.0
        self.pc_table = np.zeros(2)
        self.pc_step = 1.0
        self.pc_omega = 1.0
        self.pc_alpha = 0.0
        if wind is None:
            return
        for target, values in ((self.wake_omega, wind.wake_omega), (self.wake_lift, wind.wake_lift),
                               (self.wind_state_b, wind.wake_q0)):
            values = np.asarray(values, dtype=float)
            if values.shape != (n,):
                raise InputError(f"wind: per-node arrays need {n} values, got {values.shape}")
            target[nodes] = values
        if self.wind_model == 1:
            self.wind_state_a[:] = self.wind_state_b  # wake: q at both levels
        self.wake_eps, self.wake_coupling = float(wind.wake_eps), float(wind.wake_coupling)
        self.pc_table = np.asarray(wind.pc_table, dtype=float)
        self.pc_step, self.pc_omega, self.pc_alpha = float(wind.pc_step), float(wind.pc_omega), float(wind.pc_alpha)

    def kernel_arguments(self, steps, records, offset, point_records=None):
        """The argument list of `_kernels.advance` (and of its NumPy twin) for `steps` steps."""
        if point_records is None:
            point_records = np.zeros((records.shape[0], self.n_points))
        return (self.y_prev, self.y_curr, self.model.intervals, self.model.ghost_sign, self.weights,
                self.node_mass, self.node_damping, self.node_length, self.dt, self.time_s, steps,
                self.node_load, self.load_omega, self.wind_model, self.wind_force, self.wind_state_a,
                self.wind_state_b, self.wake_omega, self.wake_lift, self.wake_eps, self.wake_coupling,
                self.pc_table, self.pc_step, self.pc_omega, self.pc_alpha, self.pt_nodes, self.pt_weights,
                self.pt_mass, self.pt_damping, self.woodbury, self.harmonic, self.ad, self.b0, self.b1,
                self.cd, self.dd, self.att_state, self.u_prev, self.rec_nodes, self.rec_weights,
                self.record_every, offset, records, point_records, self.envelope, self.energy,
                self.point_energy)

    def _woodbury(self) -> np.ndarray:
        """R = L^(1/2) (I + L^(1/2) G L^(1/2))^(-1) L^(1/2), G = W^T W / d (cable/_kernels.py)."""
        n = self.n_points
        d = self.node_mass / self.dt**2 + self.node_damping / (2 * self.dt)
        lam = self.pt_mass / self.dt**2 + self.pt_damping / (2 * self.dt)
        size = self.model.intervals + 1 + 2 * GHOSTS
        w_full = np.zeros((size, n))
        for p in range(n):
            np.add.at(w_full[:, p], self.pt_nodes[p], self.pt_weights[p])
        gram = w_full.T @ w_full / d
        root = np.sqrt(lam)
        inner = np.eye(n) + root[:, None] * gram * root[None, :]
        return root[:, None] * np.linalg.inv(inner) * root[None, :] if n else np.zeros((0, 0))

    def set_initial(self, displacement_m, velocity_m_s=None):
        """Start from a nodal displacement (N+1 values, supports included) [m] and velocity [m/s].

        The earlier leapfrog level is the second-order Taylor value
        y(-dt) = y0 - dt v0 + (dt^2 / 2) a0 with the free acceleration a0 = -K y0 / m.
        """
        y0 = np.asarray(displacement_m, dtype=float)
        if y0.shape != (self.model.intervals + 1,):
            raise InputError(f"initial displacement: expected {self.model.intervals + 1} values")
        v0 = np.zeros_like(y0) if velocity_m_s is None else np.asarray(velocity_m_s, dtype=float)
        n = self.model.intervals
        self.y_curr[:] = 0.0
        self.y_curr[GHOSTS + 1:GHOSTS + n] = y0[1:-1]
        _kernels.fill_ghosts(self.y_curr, n, self.model.ghost_sign)
        _kernels.apply_stiffness(self.y_curr, n, self.weights, self._scratch)
        inner = slice(GHOSTS + 1, GHOSTS + n)
        accel = -self._scratch[inner] / self.model.mass_kg_per_m
        self.y_prev[:] = 0.0
        self.y_prev[inner] = y0[1:-1] - self.dt * v0[1:-1] + 0.5 * self.dt**2 * accel
        _kernels.point_values(self.y_prev, self.pt_nodes, self.pt_weights, self.u_prev)

    def advance(self, steps: int, records: np.ndarray | None = None, offset: int = 0,
                point_records: np.ndarray | None = None):
        """Advance `steps` steps; records (rows of outputs) go to `records[offset:]`, the point
        forces to `point_records[offset:]`."""
        if records is None:
            records = np.zeros((steps // self.record_every, self.rec_nodes.shape[0]))
        self.y_prev, self.y_curr = _kernels.advance(
            *self.kernel_arguments(steps, records, offset, point_records))
        self.steps_done += steps
        self.time_s = self.steps_done * self.dt
        return records

    def displacement(self) -> np.ndarray:
        """Current nodal displacement, supports included [m]."""
        return self.y_curr[GHOSTS:GHOSTS + self.model.intervals + 1].copy()

    def stored_energy(self) -> float:
        """Discrete stored energy of span and point masses between the two latest levels [J]."""
        return _kernels.stored_energy(
            self.y_prev, self.y_curr, self.model.intervals, self.model.ghost_sign, self.weights,
            self.node_mass, self.node_length, self.dt, self.pt_nodes, self.pt_weights, self.pt_mass,
            self._scratch)
