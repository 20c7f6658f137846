"""Reading run and sweep files back: validation of foreign, truncated or incomplete HDF5 files."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import h5py
import numpy as np

from cable.errors import InputError

FORMAT = "stockbridge span run 1"
SWEEP_FORMAT = "stockbridge sweep 1"


def read_hdf5(path) -> h5py.File:
    """Open an HDF5 file read-only. The partial file of a killed run still has its writer flag set
    ("already open for write"): only then is it reopened as an SWMR reader (SWMR reads retry on
    damaged metadata, so they are not used on files that fail for other reasons)."""
    try:
        return h5py.File(path, "r")
    except OSError as error:
        if "already open for write" in str(error):
            try:
                return h5py.File(path, "r", swmr=True)
            except OSError as swmr_error:
                error = swmr_error
        raise InputError(f"{path}: not a readable HDF5 file ({str(error).splitlines()[0]})") from None


def open_result(path, allow_incomplete: bool = True, command: str = "stockbridge") -> h5py.File:
    """Open a run file read-only; refuse foreign or corrupt files, warn on incomplete ones."""
    path = Path(path)
    if not path.exists():
        raise InputError(f"{path}: no such file")
    handle = read_hdf5(path)
    try:
        if handle.attrs.get("format") != FORMAT or "time" not in handle or "clamps" not in handle:
            raise InputError(f"{path}: not a stockbridge run file (no format '{FORMAT}' with /time and /clamps)")
        if not bool(handle.attrs.get("complete", False)):
            reason = handle.attrs.get("incomplete_reason", "the run did not finish")
            if not allow_incomplete:
                raise InputError(f"{path}: incomplete run ({reason})")
            print(f"{command}: warning: {path} is incomplete ({reason}); using the "
                  f"{handle['time'].shape[0]} samples written", file=sys.stderr)
    except InputError:
        handle.close()
        raise
    except (OSError, KeyError) as error:
        handle.close()
        raise InputError(f"{path}: damaged run file ({error})") from None
    return handle


def read_sweep_records(path) -> tuple[dict, list[dict]]:
    """Attributes and case records of a sweep file; foreign or damaged files refused."""
    path = Path(path)
    if not path.exists():
        raise InputError(f"{path}: no such file")
    handle = read_hdf5(path)
    with handle:
        if handle.attrs.get("format") != SWEEP_FORMAT or "cases" not in handle:
            raise InputError(f"{path}: not a stockbridge sweep file")
        try:
            attrs = {k: handle.attrs[k] for k in ("base", "method", "vary")}
            records = []
            for key, group in handle["cases"].items():
                record = {k: (v.item() if isinstance(v, np.generic) else v) for k, v in group.attrs.items()}
                record["params"] = json.loads(record["params"])
                record["id"] = key
                records.append(record)
        except (KeyError, OSError, ValueError) as error:
            raise InputError(f"{path}: damaged sweep file ({error})") from None
    attrs["vary"] = json.loads(attrs["vary"])
    return attrs, records

