"""Conductor catalogue: lookup, and stiffness bounds from the stranding against published values."""

import math
import tomllib

import pytest

from cable.conductor import (CATALOGUE_PATH, Conductor, Layer, catalogue, find_conductor, pitch_radii,
                             stranding_stiffness)
from cable.errors import InputError


def test_names_match_case_insensitively():
    assert find_conductor("ACSR Drake") is find_conductor("drake") is find_conductor("  DRAKE ")
    assert find_conductor("aster 570").name == "AAAC Aster 570"


def test_catalogue_has_the_required_conductors():
    names = {c.name for c in catalogue()}
    for wanted in ("ACSR Drake", "ACSR Condor", "ACSR Cardinal", "ACSR Tern", "ACSR Bersfort",
                   "AAAC Aster 570"):
        assert wanted in names
    assert any(name.startswith("OPGW") for name in names)
    for c in catalogue():
        assert c.source and 0 < c.ei_min_nm2 < c.ei_max_nm2 and c.outer_wire_diameter_m < c.diameter_m


def test_drake_stiffness_bounds_match_physics_sheet(drake):
    # shared/reference/physics.md: Drake EI_min ~44, EI_max ~1580 N m^2 (strand sums)
    assert drake.ei_min_nm2 == pytest.approx(44, rel=0.03)
    assert drake.ei_max_nm2 == pytest.approx(1580, rel=0.03)
    assert drake.layer_count == 2 and drake.outer_wire_diameter_m == pytest.approx(4.442e-3)


def test_stranding_reproduces_published_diameters():
    # stacking the catalogue's layers must give each conductor's published overall diameter
    with CATALOGUE_PATH.open("rb") as handle:
        entries = tomllib.load(handle)["conductor"]
    for entry in entries:
        layers = tuple(Layer(**layer) for layer in entry["layers"])
        diameter = 2 * pitch_radii(layers)[1]
        assert diameter == pytest.approx(entry["diameter_m"], rel=0.01), entry["name"]


def test_single_wire_stiffness_is_exact():
    # one round wire: EI = E pi d^4 / 64 for both bounds
    ei_min, ei_max = stranding_stiffness((Layer("aluminium", 1, 0.01, 70e9),))
    assert ei_min == ei_max == pytest.approx(70e9 * math.pi * 1e-8 / 64)


def test_aster_uses_source_values():
    aster = find_conductor("aster")
    assert (aster.ei_min_nm2, aster.ei_max_nm2) == (28.28, 2155.0)


def test_unknown_and_invalid():
    with pytest.raises(InputError, match="conductor.name"):
        find_conductor("Unobtainium")
    with pytest.raises(InputError, match="diameter_m"):
        Conductor("x", -1, 1, 1, 1, 2, 0.001, 1, 1)
