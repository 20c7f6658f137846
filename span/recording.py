"""HDF5 output of a span run, written chunk by chunk (h5py).

Layout (units in each dataset's `units` attribute; time is a dimension scale of every time series):

    /                       attrs: scenario (TOML as run), software_version, created, complete
    /time                   s
    /clamps/A/strain_lpc    microstrain  outer-wire bending strain at the last point of contact
    /clamps/A/strain_89mm   microstrain  Poffenberger-Swart strain implied by y_b: 2 K y_b / E_a
    /clamps/A/yb_89mm       m            displacement 89 mm from the clamp, relative to it
    /clamps/B/...           the same at x = L
    /dampers/<name>/clamp_force      N   force of the damper on the conductor
    /dampers/<name>/energy_in        J   energy delivered to the damper since the start (at /energy/time)
    /probes/displacement    m            (time, probe); attrs positions_m
    /energy/time, wind_input, self_damping, damper_dissipation, stored     J, cumulative, per chunk
    /envelope               m            max |y| per node so far; attrs x_m

Writing goes to `<target>.partial` beside the target, in HDF5's single-writer / multiple-reader
(SWMR) mode with every chunk flushed: the file on disk is consistent at every moment, so a run killed
even with SIGKILL leaves it readable, with every flushed chunk and complete = false. `finish()`
marks it complete and renames it onto the target, so a failed run never clobbers an existing
result. (SWMR forbids new attributes, so the closing attributes are set after reopening.)
"""

from __future__ import annotations

import os
from datetime import datetime, timezone
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import h5py
import numpy as np

from cable.errors import InputError

COMPRESSION = {"compression": "gzip", "compression_opts": 1, "shuffle": True}
CONVENTIONS = {
    "strain_lpc": "instantaneous bending strain (d/2) y''(0); amplitudes taken from it are zero-to-peak",
    "strain_89mm": "Poffenberger-Swart: sigma_a = K Y_b with Y_b peak-to-peak, so strain(t) = 2 K y_b(t) / E_a",
    "yb_89mm": "instantaneous displacement at 89 mm relative to the clamp; Y_b (peak-to-peak) = 2 x amplitude",
}


def software_version() -> str:
    try:
        return version("stockbridge")
    except PackageNotFoundError:  # pragma: no cover - running from a source tree
        return "unknown"


def partial_path(target: Path) -> Path:
    """The temporary file a run writes before it is complete."""
    return target.with_name(target.name + ".partial")


class Recorder:
    """Appends the time series of a run to HDF5, one chunk at a time."""

    def __init__(self, target, scenario_text, clamp_names, damper_names, probe_positions, x_m, rows_per_chunk):
        self.target = Path(target)
        self.path = partial_path(self.target)
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self.file = h5py.File(self.path, "w", libver="latest")
        except OSError as error:
            raise InputError(f"output.path: cannot write {self.path} ({error})") from None
        f = self.file
        f.attrs.update({"scenario": scenario_text, "software_version": software_version(),
                        "created": datetime.now(timezone.utc).isoformat(), "complete": False,
                        "format": "stockbridge span run 1"})
        chunk = (max(int(rows_per_chunk), 1),)
        self.time = f.create_dataset("time", (0,), dtype="f8", maxshape=(None,), chunks=chunk, **COMPRESSION)
        self.time.attrs["units"] = "s"
        self.time.make_scale("time")
        self.series = {}
        for end in clamp_names:
            for key, units in (("strain_lpc", "microstrain"), ("strain_89mm", "microstrain"), ("yb_89mm", "m")):
                ds = self._series(f"clamps/{end}/{key}", units, chunk)
                ds.attrs["convention"] = CONVENTIONS[key]
        for name in damper_names:
            self._series(f"dampers/{name}/clamp_force", "N", chunk).attrs["sign"] = \
                "force of the damper on the conductor, positive upward"
        self.probes = f.create_dataset("probes/displacement", (0, len(probe_positions)), dtype="f8",
                                       maxshape=(None, len(probe_positions)),
                                       chunks=(chunk[0], max(len(probe_positions), 1)), **COMPRESSION)
        self.probes.attrs.update({"units": "m", "positions_m": np.asarray(probe_positions, dtype=float)})
        self.probes.dims[0].attach_scale(self.time)
        self.series["probes/displacement"] = self.probes
        energy = f.create_group("energy")
        energy.attrs["balance"] = "stored - stored(0) = wind_input - self_damping - damper_dissipation"
        self.energy = {}
        for key in ("time", "wind_input", "self_damping", "damper_dissipation", "stored"):
            ds = energy.create_dataset(key, (0,), dtype="f8", maxshape=(None,), chunks=(256,))
            ds.attrs["units"] = "s" if key == "time" else "J"
            self.energy[key] = ds
        self.energy["time"].make_scale("energy time")
        for key in ("wind_input", "self_damping", "damper_dissipation", "stored"):
            self.energy[key].dims[0].attach_scale(self.energy["time"])
        self.damper_energy = {}
        for name in damper_names:
            ds = f.create_dataset(f"dampers/{name}/energy_in", (0,), dtype="f8", maxshape=(None,), chunks=(256,))
            ds.attrs["units"] = "J"
            ds.dims[0].attach_scale(self.energy["time"])
            self.damper_energy[name] = ds
        self.envelope = f.create_dataset("envelope", data=np.zeros(len(x_m)))
        self.envelope.attrs.update({"units": "m", "x_m": np.asarray(x_m, dtype=float)})
        f.attrs["incomplete_reason"] = "the run has not finished"
        f.attrs["summary"] = ""
        f.swmr_mode = True

    def _series(self, name, units, chunk):
        ds = self.file.create_dataset(name, (0,), dtype="f8", maxshape=(None,), chunks=chunk, **COMPRESSION)
        ds.attrs["units"] = units
        ds.dims[0].attach_scale(self.time)
        self.series[name] = ds
        return ds

    @staticmethod
    def _append(ds, values):
        values = np.asarray(values)
        start = ds.shape[0]
        ds.resize(start + values.shape[0], axis=0)
        ds[start:] = values

    def write_chunk(self, time_s, series: dict, energy: dict, damper_energy: dict, envelope=None):
        """Append one chunk of time series and the cumulative energies at its end; flush."""
        self._append(self.time, time_s)
        for name, values in series.items():
            self._append(self.series[name], values)
        for key, value in energy.items():
            self._append(self.energy[key], [value])
        for name, value in damper_energy.items():
            self._append(self.damper_energy[name], [value])
        if envelope is not None:
            self.envelope[:] = envelope
        self.file.flush()

    def _close_with(self, **attrs):
        self.file.close()
        with h5py.File(self.path, "r+") as f:
            f.attrs.update(attrs)

    def close_incomplete(self, reason: str):
        """Close with complete = false and the reason (the partial file stays)."""
        self._close_with(complete=False, incomplete_reason=reason)

    def finish(self, summary_json: str):
        """Mark complete, close, and move the file onto the target."""
        self._close_with(complete=True, incomplete_reason="", summary=summary_json)
        os.replace(self.path, self.target)
