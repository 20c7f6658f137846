"""Scenario validation and the CLI conventions (exit 2, one line naming the key, --json)."""

import json
import subprocess
import sys

import pytest

from cable.errors import InputError
from span.cli import main
from span.scenario import scenario_from_dict

BASE = {"conductor": {"name": "drake"}, "span": {"length_m": 400.0, "tension_rts": 0.2}}


def _with(section, **changes):
    data = {k: dict(v) for k, v in BASE.items()}
    data.setdefault(section, {}).update(changes)
    return data


def test_valid_scenario_builds_the_expected_tension(drake):
    s = scenario_from_dict(BASE)
    assert s.span.tension_n == pytest.approx(0.2 * drake.rts_n)
    s = scenario_from_dict({"conductor": {"name": "drake"},
                            "span": {"length_m": 400.0, "catenary_parameter_m": 1750.0}})
    assert s.span.tension_n == pytest.approx(1750.0 * drake.mass_kg_per_m * 9.80665)


@pytest.mark.parametrize("data,key", [
    (_with("span", tension_rts=-0.1), "span.tension_rts"),
    (_with("span", tension_rts=float("nan")), "span.tension_rts"),
    (_with("span", tension_rts=1.2), "span.tension_rts"),
    ({"conductor": {"name": "drake"}, "span": {"length_m": 400.0, "tension_n": 0.0}}, "span.tension_n"),
    (_with("span", tension_n=28000.0), "exactly one of"),
    (_with("conductor", name="Unobtainium"), "unknown conductor"),
    (_with("span", length_m=5.0), "span.length_m"),
    (_with("span", colour="red"), "span.colour"),
    (_with("span", ends="welded"), "span.ends"),
    (_with("simulation", duration="long"), "simulation.duration"),
    (_with("conductor", bending_stiffness="medium"), "conductor.bending_stiffness"),
    ({"span": BASE["span"]}, "conductor: missing section"),
])
def test_bad_scenarios_name_the_key(data, key):
    with pytest.raises(InputError, match=key):
        scenario_from_dict(data)


def test_every_problem_is_listed():
    data = {"conductor": {"name": "drake", "colour": 1}, "span": {"length_m": 1.0, "tension_rts": 0.2},
            "wind_tunnel": {}}
    with pytest.raises(InputError) as info:
        scenario_from_dict(data)
    text = str(info.value)
    for key in ("conductor.colour", "span.length_m", "scenario.wind_tunnel"):
        assert key in text
    assert "\n" not in text


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "span.cli", *args], capture_output=True, text=True)


def test_modes_json_and_text(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text('[conductor]\nname = "drake"\n[span]\nlength_m = 50.0\ntension_rts = 0.2\n')
    out = _cli("modes", str(path), "--count", "4", "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert [m["n"] for m in data["modes"]] == [1, 2, 3, 4]
    assert all(abs(m["relative_error"]) < 0.005 for m in data["modes"])
    assert main(["modes", str(path), "--count", "2"]) == 0


def test_conductors_json_lists_sources():
    out = _cli("conductors", "--json")
    rows = json.loads(out.stdout)["conductors"]
    assert len(rows) >= 7 and all(r["source"] for r in rows)


def test_bad_input_exits_2_with_one_line(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('[conductor]\nname = "drake"\n[span]\nlength_m = 400.0\ntension_rts = 1.5\n')
    out = _cli("modes", str(path))
    assert out.returncode == 2
    assert out.stderr.count("\n") == 1 and "span.tension_rts" in out.stderr
    assert "Traceback" not in out.stderr
    out = _cli("modes", str(path), "--count", "0")
    assert out.returncode == 2 and "--count" in out.stderr
    out = _cli("modes", "--no-such-flag")
    assert out.returncode == 2


@pytest.mark.parametrize("command", [[], ["conductors"], ["modes"]])
def test_help_works(command):
    out = _cli(*command, "--help")
    assert out.returncode == 0 and "usage" in out.stdout
