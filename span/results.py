"""Reading run files back: validation of foreign, truncated or incomplete HDF5 files."""

from __future__ import annotations

import sys
from pathlib import Path

import h5py

from cable.errors import InputError

FORMAT = "stockbridge span run 1"


def open_result(path, allow_incomplete: bool = True, command: str = "stockbridge") -> h5py.File:
    """Open a run file read-only; refuse foreign or corrupt files, warn on incomplete ones."""
    path = Path(path)
    if not path.exists():
        raise InputError(f"{path}: no such file")
    try:
        handle = h5py.File(path, "r")
    except OSError as error:
        raise InputError(f"{path}: not a readable HDF5 file ({error})") from None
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
