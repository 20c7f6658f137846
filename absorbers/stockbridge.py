"""Stockbridge dampers: two counterweights on cantilever messengers, two DOF per side.

Geometry (absorbers/dampers.toml): each side is a messenger of length l from the clamp with bending
stiffness EJ and mass per length rho A; the counterweight (mass m, inertia J about its centre of
gravity) is fixed at the tip, its CG a distance e from the tip toward the clamp. Each side is written
in its own coordinate along its messenger, so both sides have the same equations. The clamp moves
vertically with the conductor, u(t); its rotation is neglected (the conductor slope at a damper is
small against the messenger rotations).

DOF of a side, relative to the clamp: q = (tip deflection w - u, tip rotation theta). Euler-Bernoulli
cantilever (clamped at the clamp end):

    K = (EJ / l^3) [[12, -6 l], [-6 l, 4 l^2]]
    M = [[m, -m e], [-m e, m e^2 + J]] + (rho A l / 420) [[156, -22 l], [-22 l, 4 l^2]]  (consistent)
    M q'' + C q' + K q = -b u'',   b = (m + rho A l / 2, -m e - rho A l^2 / 12)

(b: the forces of a unit rigid translation, counterweight plus the integrals of the Hermite tip shape
functions). The force the clamp must exert on one side is F = m_side u'' + b^T q'', m_side = m + rho A l.

Clamp impedance (force on the damper / clamp velocity, F = Z v, v = i w U), summed over the sides:

    Z(w) = i w [m_clamp + sum_sides (m_side + w^2 b^T D(w)^-1 b)],  D = K (1 + i eta) - w^2 M

with a hysteretic loss factor eta of the messenger (frequency domain) or D = K + i w C - w^2 M with
the viscous C below. Power at clamp velocity amplitude v: P = Re(Z) |v|^2 / 2.

Time domain: a hysteretic loss factor has no causal time form, so the state space uses modal viscous
damping that matches it at each side's own resonances: zeta_r = eta / 2,
C = M Phi diag(2 zeta_r w_r) Phi^T M (mass-normalised modes Phi). Between resonances the two models
differ slightly; `impedance(..., damping="viscous")` gives the exact frequency response of the time
model.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np
from scipy.linalg import eigh

from cable.errors import InputError, check_positive

CATALOGUE_PATH = Path(__file__).with_name("dampers.toml")


@dataclass(frozen=True)
class DamperSide:
    """One side of a Stockbridge damper (module docstring; SI units)."""

    mass_kg: float
    cg_offset_m: float
    inertia_kg_m2: float
    length_m: float
    messenger_ei_nm2: float
    messenger_mass_kg_per_m: float = 0.0
    messenger_loss_factor: float = 0.0

    def __post_init__(self):
        for key in ("mass_kg", "inertia_kg_m2", "length_m", "messenger_ei_nm2"):
            check_positive(f"damper side {key}", getattr(self, key))
        for key in ("messenger_mass_kg_per_m", "messenger_loss_factor"):
            check_positive(f"damper side {key}", getattr(self, key), allow_zero=True)
        if not (isinstance(self.cg_offset_m, (int, float)) and abs(self.cg_offset_m) < self.length_m):
            raise InputError(f"damper side cg_offset_m: must be a number with |e| < length_m, got {self.cg_offset_m!r}")

    def stiffness(self) -> np.ndarray:
        """K [N/m, N, N m] of the cantilever tip (w, theta)."""
        l = self.length_m
        return self.messenger_ei_nm2 / l**3 * np.array([[12.0, -6 * l], [-6 * l, 4 * l * l]])

    def mass(self) -> np.ndarray:
        """M of counterweight plus consistent messenger mass."""
        m, e, l = self.mass_kg, self.cg_offset_m, self.length_m
        rho_a = self.messenger_mass_kg_per_m
        weight = np.array([[m, -m * e], [-m * e, m * e * e + self.inertia_kg_m2]])
        messenger = rho_a * l / 420 * np.array([[156.0, -22 * l], [-22 * l, 4 * l * l]])
        return weight + messenger

    def base_coupling(self) -> np.ndarray:
        """b: generalised forces of a unit rigid translation (module docstring)."""
        m, e, l, rho_a = self.mass_kg, self.cg_offset_m, self.length_m, self.messenger_mass_kg_per_m
        return np.array([m + rho_a * l / 2, -m * e - rho_a * l * l / 12])

    @property
    def total_mass_kg(self) -> float:
        """Counterweight plus messenger [kg]."""
        return self.mass_kg + self.messenger_mass_kg_per_m * self.length_m

    def matrices(self) -> "SideMatrices":
        """The side's M, K, b, total mass and loss factor."""
        return SideMatrices(self.mass(), self.stiffness(), self.base_coupling(), self.total_mass_kg,
                            self.messenger_loss_factor)

    def reduced(self) -> "SideMatrices":
        """Reduced one-DOF model: the side's total mass on a spring tuned to its first resonance.

        The lecture's damped absorber (mass-spring-dashpot) per side, k = m_side w1^2, same loss
        factor; it keeps the first resonance and loses the second (rotational) one.
        """
        w1 = 2 * math.pi * self.matrices().natural_frequencies_hz()[0]
        m = self.total_mass_kg
        return SideMatrices(np.array([[m]]), np.array([[m * w1 * w1]]), np.array([m]), m,
                            self.messenger_loss_factor)


@dataclass(frozen=True, eq=False)
class SideMatrices:
    """Linear model of one damper side: M q'' + C q' + K q = -b u'', clamp force m_side u'' + b^T q''.

    Parameters: mass M, stiffness K, coupling b (SI units), total side mass [kg], loss factor [-].
    """

    mass: np.ndarray
    stiffness: np.ndarray
    coupling: np.ndarray
    total_mass_kg: float
    loss_factor: float

    def natural_frequencies_hz(self) -> np.ndarray:
        """Resonances with the clamp held fixed [Hz] (generalised eigenvalues of K, M)."""
        return np.sqrt(eigh(self.stiffness, self.mass, eigvals_only=True)) / (2 * math.pi)

    def viscous_damping(self) -> np.ndarray:
        """Modal viscous C matching the loss factor at the resonances (zeta_r = eta / 2)."""
        values, vectors = eigh(self.stiffness, self.mass)
        modal = np.diag(self.loss_factor * np.sqrt(values))
        return self.mass @ vectors @ modal @ vectors.T @ self.mass

    def dynamic_matrix(self, omega, damping="hysteretic") -> np.ndarray:
        """D(w) = K (1 + i eta) - w^2 M, or K + i w C - w^2 M for damping="viscous"."""
        if damping == "hysteretic":
            return self.stiffness * (1 + 1j * self.loss_factor) - omega**2 * self.mass
        return self.stiffness + 1j * omega * self.viscous_damping() - omega**2 * self.mass

    def apparent_mass(self, omega, damping="hysteretic") -> complex:
        """F / u'' of the side: m_side + w^2 b^T D^-1 b [kg] (complex)."""
        b = self.coupling
        return self.total_mass_kg + omega**2 * b @ np.linalg.solve(self.dynamic_matrix(omega, damping), b)


@dataclass(frozen=True)
class StockbridgeDamper:
    """A two-sided Stockbridge damper: clamp mass [kg] and two sides."""

    name: str
    clamp_mass_kg: float
    sides: tuple[DamperSide, DamperSide]
    source: str = ""
    reduced: bool = False

    def __post_init__(self):
        check_positive("damper clamp_mass_kg", self.clamp_mass_kg, allow_zero=True)
        if len(self.sides) != 2:
            raise InputError(f"damper sides: a Stockbridge damper has 2 sides, got {len(self.sides)}")

    @property
    def symmetric(self) -> bool:
        return self.sides[0] == self.sides[1]

    @property
    def total_mass_kg(self) -> float:
        return self.clamp_mass_kg + sum(side.total_mass_kg for side in self.sides)

    def side_models(self) -> list[SideMatrices]:
        """The two sides' linear models: 2 DOF each, or 1 DOF each when `reduced`."""
        return [side.reduced() if self.reduced else side.matrices() for side in self.sides]

    def as_reduced(self) -> "StockbridgeDamper":
        """The same damper with the reduced one-DOF-per-side model (DamperSide.reduced)."""
        return StockbridgeDamper(f"{self.name} (1 DOF/side)", self.clamp_mass_kg, self.sides, self.source, True)

    def resonances_hz(self) -> list[list[float]]:
        """Per-side resonances [Hz], clamp held fixed."""
        return [side.natural_frequencies_hz().tolist() for side in self.side_models()]

    def impedance(self, frequency_hz, damping="hysteretic") -> np.ndarray:
        """Clamp impedance Z = F / v [N s/m] (complex) at each frequency [Hz]."""
        freqs = np.atleast_1d(np.asarray(frequency_hz, dtype=float))
        out = np.empty(freqs.shape, dtype=complex)
        for k, f in enumerate(freqs):
            w = 2 * math.pi * f
            out[k] = 1j * w * (self.clamp_mass_kg + sum(s.apparent_mass(w, damping) for s in self.side_models()))
        return out

    def power(self, frequency_hz, velocity_m_s, damping="hysteretic") -> np.ndarray:
        """Power dissipated [W] at clamp velocity amplitude (zero-to-peak) [m/s]: Re(Z) v^2 / 2."""
        return 0.5 * self.impedance(frequency_hz, damping).real * velocity_m_s**2


def damper_from_dict(entry: dict) -> StockbridgeDamper:
    """Build a damper from a catalogue or inline scenario table."""
    try:
        sides = tuple(DamperSide(**side) for side in entry["sides"])
        return StockbridgeDamper(name=entry.get("name", "inline"), clamp_mass_kg=entry["clamp_mass_kg"],
                                 sides=sides, source=entry.get("source", ""))
    except (KeyError, TypeError) as error:
        raise InputError(f"damper: needs clamp_mass_kg and two sides of {DamperSide.__dataclass_fields__.keys()}"
                         f" ({error})") from None


@cache
def damper_catalogue() -> tuple[StockbridgeDamper, ...]:
    """All dampers of absorbers/dampers.toml."""
    with CATALOGUE_PATH.open("rb") as handle:
        return tuple(damper_from_dict(entry) for entry in tomllib.load(handle)["damper"])


def find_damper(name: str) -> StockbridgeDamper:
    """Catalogue damper by name, case-insensitively."""
    for damper in damper_catalogue():
        if damper.name.lower() == name.strip().lower():
            return damper
    raise InputError(f"damper: unknown damper {name!r}; known: {', '.join(d.name for d in damper_catalogue())}")


def iec_sweep(damper: StockbridgeDamper, diameter_m: float, velocity_m_s: float = 0.1, points: int = 200):
    """IEC 61897 characteristic test: 0.18/D to 1.4/D Hz (D in m) at constant clamp velocity.

    Returns frequencies [Hz], impedance [N s/m] (complex) and power [W].
    """
    check_positive("--conductor diameter", diameter_m)
    freqs = np.geomspace(0.18 / diameter_m, 1.4 / diameter_m, points)
    z = damper.impedance(freqs)
    return freqs, z, 0.5 * z.real * velocity_m_s**2
