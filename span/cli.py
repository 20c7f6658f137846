"""The `stockbridge` command line.

Conventions for every subcommand: `--help`; `--json` prints one JSON document on stdout; ranges are
written start:stop:count (inclusive, like numpy.linspace); bad input exits with status 2 and one line
on stderr naming the key or flag and what is allowed, never a traceback.
"""

from __future__ import annotations

import argparse
import json
import sys

from cable.errors import InputError

from .absorber_commands import register_absorber
from .commands import register_conductors, register_modes
from .damper_commands import register_dampers
from .ebm_commands import register_ebm
from .fatigue_commands import register_fatigue
from .run_commands import register_run
from .sweep_commands import register_sweep
from .wind_commands import register_wind

#: Every subcommand's registration function.
REGISTRY = [register_run, register_sweep, register_ebm, register_fatigue, register_modes, register_conductors, register_dampers, register_absorber,
            register_wind]


class _Parser(argparse.ArgumentParser):
    """argparse with the project's one-line error format (exit status 2)."""

    def error(self, message):
        self.print_usage(sys.stderr)
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="stockbridge", description="Aeolian vibration of overhead conductors and "
                     "Stockbridge dampers.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser, metavar="COMMAND")
    for register in REGISTRY:
        register(sub)
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        result = args.handler(args)
    except InputError as error:
        print(f"stockbridge {args.command}: error: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"stockbridge {args.command}: interrupted", file=sys.stderr)
        return 130
    if getattr(args, "json", False):
        json.dump(result.data, sys.stdout, indent=2)
        sys.stdout.write("\n")
    else:
        print(result.text)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
