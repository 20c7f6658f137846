"""The compiled leapfrog loop: free vibration, energy, taut-string periodicity, order in dt, forcing."""

import math

import numpy as np
import pytest

from cable import _reference
from cable.grid import Grid, choose_grid
from cable.model import SpanModel
from cable.solver import DistributedLoad, HarmonicForce, PointAttachment, SpanSolver

from conftest import DRAKE_TENSION_N
from wind.forcing import power_curve_forcing, wake_oscillator_forcing
from wind.power import find_curve


def _span(drake, length=40.0, ends="clamped", ei=None, damping=0.0, f_max=150.0, dt=None):
    ei = drake.ei_max_nm2 if ei is None else ei
    grid = choose_grid(length, DRAKE_TENSION_N, drake.mass_kg_per_m, ei, f_max, dt_s=dt)
    return SpanModel(length, DRAKE_TENSION_N, drake.mass_kg_per_m, ei, ends, damping, grid)


def _dominant_frequency(signal, dt):
    """Frequency [Hz] of a sinusoid from its zero crossings (linear interpolation)."""
    s = np.asarray(signal)
    idx = np.nonzero((s[:-1] < 0) & (s[1:] >= 0))[0]
    t = (idx + s[idx] / (s[idx] - s[idx + 1])) * dt
    return (len(t) - 1) / (t[-1] - t[0])


@pytest.mark.parametrize("ends", ["clamped", "pinned"])
def test_free_mode_frequency_and_energy(drake, ends):
    model = _span(drake, ends=ends)
    freqs, shapes = model.modes(count=40, shapes=True)
    n = 39  # a mode near 60 Hz
    mid = model.padded(np.argmax(np.abs(shapes[:, n])))
    solver = SpanSolver(model, outputs=(np.array([[mid]]), np.array([[1.0]])))
    solver.set_initial(0.01 * shapes[:, n])
    e0 = solver.stored_energy()
    steps = 100_000
    records = solver.advance(steps)
    assert _dominant_frequency(records[:, 0], model.grid.dt_s) == pytest.approx(freqs[n], rel=0.005)
    assert abs(solver.stored_energy() / e0 - 1) < 1e-3
    assert np.abs(records[:, 0]).max() == pytest.approx(np.abs(records[:200, 0]).max(), rel=0.01)


def test_taut_string_returns_after_2L_over_c():
    # EI = 0, pinned: every mode has period 2L/c / n, so the shape recurs after 2L/c
    length, tension, mass = 20.0, 1000.0, 1.0
    c = math.sqrt(tension / mass)
    grid = choose_grid(length, tension, mass, 0.0, 200.0)
    period = 2 * length / c
    steps = int(round(period / grid.dt_s))
    grid = Grid(length, grid.intervals, period / steps)
    model = SpanModel(length, tension, mass, 0.0, "pinned", 0.0, grid)
    x = grid.x_m
    y0 = 0.01 * np.exp(-((x - 6.0) / 1.0) ** 2) * np.sin(np.pi * x / length)
    solver = SpanSolver(model)
    solver.set_initial(y0)
    solver.advance(steps)
    assert np.max(np.abs(solver.displacement() - y0)) < 0.01 * np.max(np.abs(y0))


def test_time_order_is_two(drake):
    # frequency error of one mode against the semi-discrete (operator) frequency, for shrinking dt
    model = _span(drake, length=10.0, ends="pinned")
    freqs, shapes = model.modes(count=30, shapes=True)
    n = 29
    errors, steps_list = [], [model.grid.dt_s * r for r in (1.0, 0.5, 0.25)]
    for dt in steps_list:
        m = SpanModel(10.0, model.tension_n, model.mass_kg_per_m, model.ei_nm2, "pinned", 0.0,
                      Grid(10.0, model.intervals, dt))
        probe = m.padded(np.argmax(np.abs(shapes[:, n])))
        solver = SpanSolver(m, outputs=(np.array([[probe]]), np.array([[1.0]])))
        solver.set_initial(shapes[:, n])
        records = solver.advance(int(2.0 / dt))
        errors.append(abs(_dominant_frequency(records[:, 0], dt) / freqs[n] - 1))
    order = np.polyfit(np.log(steps_list), np.log(errors), 1)[0]
    assert 1.8 < order < 2.2


def _attachment(dt):
    """A mass-spring-dashpot absorber (1 state pair) discretised crudely: enough to exercise the hook."""
    k, m = 2000.0, 0.5
    omega = math.sqrt(k / m)
    ad = np.array([[math.cos(omega * dt), math.sin(omega * dt) / omega],
                   [-omega * math.sin(omega * dt), math.cos(omega * dt)]])
    b = np.array([[1 - math.cos(omega * dt)], [omega * math.sin(omega * dt)]]) * 0.5
    return PointAttachment(position_m=3.37, mass_kg=0.8, damping_ns_per_m=3.0, ad=ad, b0=b, b1=b,
                           cd=np.array([[k, 0.0]]), dd=np.array([[-k]]))


def _solver(drake, wind=None):
    model = _span(drake, length=12.0, damping=0.05)
    outputs = (np.array([[model.padded(5), model.padded(6)], [model.padded(40), model.padded(41)]]),
               np.array([[0.5, 0.5], [1.0, 0.0]]))
    load = DistributedLoad(np.sin(np.pi * model.grid.x_m / 12.0) * 0.5, 41.0)
    return SpanSolver(model, attachments=[_attachment(model.grid.dt_s)],
                      sources=[HarmonicForce(7.71, 20.0, 37.0, 0.3)], outputs=outputs, record_every=3,
                      load=load, wind=None if wind is None else wind(model))


WINDS = {
    "none": None,
    "wake": lambda m: wake_oscillator_forcing(m.intervals + 1, 3.0, 0.02814, seed=4),
    "power-curve": lambda m: power_curve_forcing(m.intervals + 1, find_curve("cigre"), 3.0, 0.02814, m.grid.dt_s),
}


@pytest.mark.parametrize("wind", list(WINDS))
def test_compiled_step_equals_numpy_twin(drake, wind):
    a, b = _solver(drake, WINDS[wind]), _solver(drake, WINDS[wind])
    steps = 600
    rec_a = a.advance(steps)
    rec_b = np.zeros_like(rec_a)
    args = list(b.kernel_arguments(steps, rec_b, 0))
    y_prev, y_curr = _reference.advance(*args)
    scale = np.abs(a.y_curr).max()
    assert scale > 0
    assert np.max(np.abs(a.y_curr - y_curr)) < 1e-11 * scale
    assert np.max(np.abs(rec_a - rec_b)) < 1e-11 * scale
    assert np.allclose(a.energy, b.energy, rtol=1e-10, atol=1e-18)
    assert np.allclose(a.point_energy, b.point_energy, rtol=1e-10, atol=1e-18)
    assert np.allclose(a.att_state, b.att_state, rtol=1e-10)
    assert np.allclose(a.wind_state_b, b.wind_state_b, rtol=1e-9, atol=1e-15)


@pytest.mark.parametrize("wind", list(WINDS))
def test_energy_closes_with_attachments_sources_and_wind(drake, wind):
    solver = _solver(drake, WINDS[wind])
    solver.advance(5)
    e0, w0, p0 = solver.stored_energy(), solver.energy.copy(), solver.point_energy.copy()
    solver.advance(20_000)
    change = solver.stored_energy() - e0
    exchange, points = solver.energy - w0, solver.point_energy - p0
    # span + point masses: change = sources - span damping + wind + attachments - point dashpots
    balance = exchange[0] - exchange[1] + exchange[2] + np.sum(points[:, 0] - points[:, 1])
    assert exchange[1] > 0 and points[0, 1] > 0
    assert change == pytest.approx(balance, rel=1e-8, abs=1e-9 * exchange[1])


def test_point_force_steady_state_matches_string_greens_function():
    # damped taut string, pinned, harmonic force between nodes: exact steady response
    # y(x) = F sin(q x) sin(q (L - xf)) / (T q sin(q L)) for x < xf, q^2 = (m w^2 - i c w) / T
    length, tension, mass, c = 10.0, 1000.0, 1.0, 4.0
    f_force, amplitude, xf, xp = 23.0, 5.0, 6.123, 2.345
    grid = choose_grid(length, tension, mass, 0.0, 200.0)
    model = SpanModel(length, tension, mass, 0.0, "pinned", c, grid)
    nodes, weights = model.interpolation(xp)
    solver = SpanSolver(model, sources=[HarmonicForce(xf, amplitude, f_force)],
                        outputs=(nodes[None, :], weights[None, :]))
    settle = int(6.0 / grid.dt_s)
    solver.advance(settle)
    records = solver.advance(int(1.0 / grid.dt_s))[:, 0]
    w = 2 * math.pi * f_force
    q = np.sqrt((mass * w**2 - 1j * c * w) / tension)
    exact = amplitude * np.sin(q * xp) * np.sin(q * (length - xf)) / (tension * q * np.sin(q * length))
    assert 0.5 * (records.max() - records.min()) == pytest.approx(abs(exact), rel=0.01)


def test_interpolation_is_exact_for_cubics(drake):
    model = _span(drake, length=12.0)
    x = model.grid.x_m
    y = np.zeros(model.intervals + 7)
    shape = (x / 12.0) ** 3 - 0.3 * (x / 12.0) ** 2 + 0.02 * x / 12
    y[3:-3] = shape
    y[3] = y[-4] = 0.0  # supports
    for xp in (3.3333, 6.0, 7.77):
        nodes, weights = model.interpolation(xp)
        value = (xp / 12.0) ** 3 - 0.3 * (xp / 12.0) ** 2 + 0.02 * xp / 12
        assert weights @ y[nodes] == pytest.approx(value, rel=1e-10)


def test_uniform_distributed_load_matches_exact_string_response():
    # damped pinned string under q sin(wt): y = q / (T kappa^2) (cos(kappa (x - L/2)) / cos(kappa L/2) - 1)
    length, tension, mass, c, q, f = 10.0, 1000.0, 1.0, 4.0, 2.0, 17.0
    grid = choose_grid(length, tension, mass, 0.0, 200.0)
    model = SpanModel(length, tension, mass, 0.0, "pinned", c, grid)
    mid = model.padded(model.intervals // 2)
    solver = SpanSolver(model, outputs=(np.array([[mid]]), np.array([[1.0]])),
                        load=DistributedLoad(np.full(model.intervals + 1, q), f))
    solver.advance(int(6.0 / grid.dt_s))
    records = solver.advance(int(1.0 / grid.dt_s))[:, 0]
    w = 2 * math.pi * f
    kappa = np.sqrt((mass * w**2 - 1j * c * w) / tension)
    exact = q / (tension * kappa**2) * (1 / np.cos(kappa * length / 2) - 1)
    assert 0.5 * (records.max() - records.min()) == pytest.approx(abs(exact), rel=0.01)
