"""Robustness: the bad-scenario corpus, interrupted and killed runs, blow-up, reproducibility, fuzzing."""

import math
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from cable.errors import InputError
from span.scenario import scenario_from_dict

CORPUS = sorted(Path(__file__).with_name("bad_scenarios").glob("*.toml"))
BASE = Path("scenarios/drake-400m.toml")


def _cli(*args, **kwargs):
    return subprocess.run([sys.executable, "-m", "span.cli", *args], capture_output=True, text=True, **kwargs)


def test_corpus_is_large_enough():
    assert len(CORPUS) >= 25


@pytest.mark.parametrize("path", CORPUS, ids=lambda p: p.stem)
def test_bad_scenario_is_refused_naming_the_key(tmp_path, path):
    expect = path.read_text().splitlines()[0].removeprefix("# expect:").strip()
    out = tmp_path / "out.h5"
    result = _cli("run", str(path), "-o", str(out))
    assert result.returncode == 2
    assert result.stderr.count("\n") == 1 and "Traceback" not in result.stderr
    assert expect in result.stderr
    assert not out.exists() and not Path(str(out) + ".partial").exists()


def _start_long_run(tmp_path):
    out = tmp_path / "long.h5"
    proc = subprocess.Popen([sys.executable, "-m", "span.cli", "run", str(BASE), "-o", str(out),
                             "--set", "simulation.duration_s=100000", "--set", "output.chunk_s=0.5"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    partial = Path(str(out) + ".partial")
    deadline = time.time() + 120
    while time.time() < deadline:
        if partial.exists():
            try:
                with h5py.File(partial, "r", swmr=True) as f:
                    if f["time"].shape[0] > 2000:
                        break
            except (OSError, KeyError):
                pass
        time.sleep(0.2)
    return proc, out, partial


def test_sigkill_leaves_a_readable_partial_file(tmp_path):
    proc, out, partial = _start_long_run(tmp_path)
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    assert not out.exists()
    with h5py.File(partial, "r", swmr=True) as f:  # the writer flag of the killed run is still set
        assert not f.attrs["complete"]
        n = f["time"].shape[0]
        assert n > 2000 and f["clamps/A/strain_lpc"].shape[0] == n
        assert np.all(np.isfinite(f["clamps/A/strain_lpc"][:]))
        assert np.all(np.diff(f["time"][:]) > 0)


def test_sigint_flushes_marks_incomplete_and_exits_130(tmp_path):
    proc, out, partial = _start_long_run(tmp_path)
    proc.send_signal(signal.SIGINT)
    _, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130 and "Traceback" not in stderr
    with h5py.File(partial, "r") as f:
        assert not f.attrs["complete"] and "interrupted" in f.attrs["incomplete_reason"]
    # plot still reads it, with a warning that says so
    result = _cli("plot", str(partial), "-o", str(tmp_path / "p.png"))
    assert result.returncode == 0 and "incomplete" in result.stderr


def test_failed_run_never_clobbers_an_existing_result(tmp_path):
    out = tmp_path / "keep.h5"
    out.write_bytes(b"precious")
    bad = tmp_path / "bad.toml"
    bad.write_text(BASE.read_text().replace("length_m = 400.0", "length_m = 4.0"))
    assert _cli("run", str(bad), "-o", str(out)).returncode == 2
    assert out.read_bytes() == b"precious"


def test_blow_up_stops_with_time_and_place(tmp_path, monkeypatch):
    from cable.solver import SpanSolver
    from span.run import run_scenario
    from span.scenario import load_scenario

    original = SpanSolver.advance

    def poisoned(self, steps, *args, **kwargs):
        result = original(self, steps, *args, **kwargs)
        if self.time_s > 0.3:
            self.y_curr[500] = np.nan
        return result

    monkeypatch.setattr(SpanSolver, "advance", poisoned)
    out = tmp_path / "b.h5"
    with pytest.raises(InputError, match=r"blow-up at t = 0\.\d+ s, x = \d+\.\d+ m"):
        run_scenario(load_scenario(BASE, ["simulation.duration_s=2", "output.chunk_s=0.2"]), out, progress=False)
    with h5py.File(Path(str(out) + ".partial"), "r") as f:
        assert not f.attrs["complete"] and "blow-up" in f.attrs["incomplete_reason"]


def test_same_seed_gives_bit_identical_datasets(tmp_path):
    files = []
    for k in range(2):
        out = tmp_path / f"r{k}.h5"
        assert _cli("run", str(BASE), "-o", str(out), "--set", "simulation.duration_s=2").returncode == 0
        files.append(h5py.File(out, "r"))
    a, b = files
    names = []
    a.visititems(lambda name, obj: names.append(name) if isinstance(obj, h5py.Dataset) else None)
    assert len(names) > 10
    for name in names:
        assert np.array_equal(a[name][:], b[name][:]), name
    other = tmp_path / "seed2.h5"
    _cli("run", str(BASE), "-o", str(other), "--set", "simulation.duration_s=2", "--set", "simulation.seed=2")
    with h5py.File(other, "r") as c:
        assert not np.array_equal(c["clamps/A/strain_lpc"][:], a["clamps/A/strain_lpc"][:])
    a.close(), b.close()


def test_foreign_and_truncated_files_are_refused(tmp_path):
    foreign = tmp_path / "foreign.h5"
    with h5py.File(foreign, "w") as f:
        f["x"] = [1, 2, 3]
    text = tmp_path / "text.h5"
    text.write_text("hello")
    good = tmp_path / "good.h5"
    assert _cli("run", str(BASE), "-o", str(good), "--set", "simulation.duration_s=0.5").returncode == 0
    truncated = tmp_path / "truncated.h5"
    truncated.write_bytes(good.read_bytes()[: good.stat().st_size // 3])
    for path in (foreign, text, truncated, tmp_path / "missing.h5"):
        result = _cli("plot", str(path), "-o", str(tmp_path / "x.png"))
        assert result.returncode == 2 and result.stderr.count("\n") == 1 and "Traceback" not in result.stderr


SUBCOMMANDS = [["run"], ["plot"], ["fatigue"], ["ebm"], ["sweep"], ["compare"], ["modes"], ["conductors"], ["dampers"], ["damper"], ["absorber"],
               ["absorber", "undamped"], ["absorber", "damped"], ["wind"], ["wind", "shedding"],
               ["wind", "power"], ["wind", "curves"], ["wind", "lock-in"]]


@pytest.mark.parametrize("command", SUBCOMMANDS, ids=" ".join)
def test_every_subcommand_has_help_and_refuses_wrong_flags(command):
    assert _cli(*command, "--help").returncode == 0
    wrong = _cli(*command, "--no-such-flag")
    assert wrong.returncode == 2 and "usage" in wrong.stderr and "Traceback" not in wrong.stderr


VALID = {"conductor": {"name": "drake"}, "span": {"length_m": 400.0, "tension_rts": 0.2}}
scalars = st.one_of(st.none(), st.booleans(), st.integers(-10**6, 10**6), st.floats(allow_nan=True),
                    st.text(max_size=8))
values = st.recursive(scalars, lambda inner: st.one_of(st.lists(inner, max_size=3),
                                                        st.dictionaries(st.text(max_size=8), inner, max_size=3)),
                      max_leaves=8)
keys = st.sampled_from(["conductor", "span", "simulation", "self_damping", "dampers", "wind", "output", "x"])
subkeys = st.sampled_from(["name", "length_m", "tension_rts", "tension_n", "catenary_parameter_m", "ends",
                           "duration_s", "max_frequency_hz", "dx_m", "dt_s", "seed", "law", "speed_m_s",
                           "model", "distance_m", "end", "path", "probes_m", "bending_stiffness", "zz"])


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.dictionaries(keys, st.one_of(values, st.dictionaries(subkeys, values, max_size=4),
                                       st.lists(st.dictionaries(subkeys, values, max_size=4), max_size=2)),
                       max_size=5),
       st.booleans())
def test_loader_accepts_or_raises_its_own_error(data, start_valid):
    if start_valid:
        merged = {k: dict(v) for k, v in VALID.items()}
        for key, value in data.items():
            if isinstance(value, dict) and isinstance(merged.get(key), dict):
                merged[key].update(value)
            else:
                merged[key] = value
        data = merged
    try:
        scenario = scenario_from_dict(data)
    except InputError as error:
        assert "\n" not in str(error)
    else:
        assert scenario.span.tension_n > 0 and math.isfinite(scenario.span.length_m)
