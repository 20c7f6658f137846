"""`stockbridge dampers`, `damper` and the --plot outputs of the absorber commands."""

import json
import subprocess
import sys

import pytest


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "span.cli", *args], capture_output=True, text=True)


def test_dampers_and_damper_json(tmp_path):
    rows = json.loads(_cli("dampers", "--json").stdout)["dampers"]
    assert {r["name"] for r in rows} >= {"sdm", "Z5"}
    plot = tmp_path / "z5.png"
    out = _cli("damper", "Z5", "--conductor", "cardinal", "--json", "--plot", str(plot))
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["test"]["band_hz"] == pytest.approx([0.18 / 0.03038, 1.4 / 0.03038])
    assert len(data["power_w"]) == len(data["frequency_hz"]) and plot.stat().st_size > 10_000


@pytest.mark.parametrize("args,flag", [
    (["damper", "nope"], "damper"),
    (["damper", "sdm", "--velocity", "-1"], "--velocity"),
    (["damper", "sdm", "--conductor", "nope"], "conductor"),
    (["absorber", "damped", "--primary-mass", "0", "--primary-frequency-hz", "3", "--absorber-mass", "1"],
     "--primary-mass"),
    (["absorber", "damped", "--primary-mass", "10", "--absorber-mass", "1"], "--primary-frequency"),
])
def test_bad_flags_exit_2_with_one_line(args, flag):
    out = _cli(*args)
    assert out.returncode == 2 and out.stderr.count("\n") == 1 and flag in out.stderr


def test_absorber_plots_are_written(tmp_path):
    figure = tmp_path / "fig.png"
    out = _cli("absorber", "undamped", "--primary-mass", "1", "--primary-frequency-hz", "1", "--force",
               "39.4784176", "--force-frequency-hz", "1", "--max-absorber-amplitude", "1",
               "--avoid-band-hz", "0.9", "1.1", "--plot", str(figure))
    assert out.returncode == 0 and "0.618 Hz and 1.618 Hz" in out.stdout and figure.exists()
    out = _cli("absorber", "damped", "--primary-mass", "200", "--primary-frequency-rad-s", "130",
               "--absorber-mass", "20", "--plot", str(tmp_path / "d.png"))
    assert out.returncode == 0 and (tmp_path / "d.png").exists()


@pytest.mark.parametrize("command", [["dampers"], ["damper"], ["absorber"], ["absorber", "undamped"],
                                     ["absorber", "damped"]])
def test_help(command):
    assert _cli(*command, "--help").returncode == 0
