"""The project's one input-error type, and the positive-number check every constructor uses.

Every validation failure anywhere in the project (scenario files, dataclass constructors, command
flags) raises `InputError` with a one-line message that starts with the key path or flag at fault and
says what is allowed. The CLI turns it into exit status 2 without a traceback.
"""

import math


class InputError(ValueError):
    """Invalid user input: the message names the key or flag and what is allowed."""


def check_positive(name: str, value, allow_zero: bool = False) -> float:
    """`value` as a float if it is a finite real number > 0 (>= 0 with allow_zero), else InputError
    naming `name`."""
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if not ok or value < 0 or (value == 0 and not allow_zero):
        raise InputError(f"{name}: must be a number {'>=' if allow_zero else '>'} 0, got {value!r}")
    return float(value)
