"""Argument types and output checks of the ``tdesign`` command: every value refused in one
line naming the option and the range it needs (the study schema's ranges), every output path
checked before an analysis runs."""

from __future__ import annotations

import argparse
import math
import os
import tempfile
from pathlib import Path

from ..errors import InputError

EXIT_OK, EXIT_INPUT, EXIT_ANALYSIS = 0, 2, 3


class Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit code 2, no usage dump
        self.exit(EXIT_INPUT, f"{self.prog}: error: {message} (see `{self.prog} --help`)\n")


def deflection(text: str) -> tuple[str, float]:
    name, sep, value = text.partition("=")
    try:
        angle = float(value)
    except ValueError:
        angle = math.nan
    if not sep or not name or not math.isfinite(angle):
        raise argparse.ArgumentTypeError(f"expected NAME=DEGREES, got {text!r}")
    return name, angle


def count(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a whole number >= 1, got {text!r}")
    return value


def whole(low: int, high: int, what: str):
    """An argparse type: a whole number in [low, high], refused in one line."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            value = low - 1
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"expected {what}, a whole number in [{low}, "
                                             f"{high}], got {text!r}")
        return value
    return parse


def refinement(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and 0.0 < value <= 8.0):
        raise argparse.ArgumentTypeError(f"expected a factor in (0, 8], got {text!r}")
    return value


def refine_option(command) -> None:
    command.add_argument("--refine", type=refinement, default=1.0, metavar="F",
                         help="every panel count of the model times F (default 1)")


def ranged(low: float, high: float, what: str, open_low: bool = True):
    """An argparse type: a finite number in (low, high) (``[low, high)`` if not
    ``open_low``), refused in one line naming the range -- the study schema's ranges."""
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        above = value > low if open_low else value >= low
        if not (math.isfinite(value) and above and value < high):
            bracket = "(" if open_low else "["
            raise argparse.ArgumentTypeError(f"expected {what} in {bracket}{low:g}, {high:g}), "
                                             f"got {text!r}")
        return value
    return parse


angle = ranged(-89.0, 89.0, "an angle (deg)")
positive = ranged(0.0, math.inf, "a number")


def writable_folder(text: str | None, option: str = "--out") -> Path | None:
    """The output folder ``text``, made and probed before any analysis runs: a path that is a
    file, or a folder that cannot be made or written, is an input error naming the option."""
    if text is None:
        return None
    path = Path(text)
    try:
        if path.exists() and not path.is_dir():
            raise InputError(f"{option} {text}: is a file, expected a folder")
        path.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=path):
            pass
    except OSError as error:
        raise InputError(f"{option} {text}: cannot write there "
                         f"({error.strerror or error})") from None
    return path


def writable_file(text: str | None, option: str) -> Path | None:
    """An output file ``text`` whose folder exists and can be written (checked before the
    analysis)."""
    if text is None:
        return None
    path = Path(text)
    if path.is_dir():
        raise InputError(f"{option} {text}: is a folder, expected a file name")
    if not path.parent.is_dir():
        raise InputError(f"{option} {text}: folder {str(path.parent)!r} does not exist")
    if not os.access(path.parent, os.W_OK):
        raise InputError(f"{option} {text}: folder {str(path.parent)!r} is not writable")
    return path


def mach_option(command: argparse.ArgumentParser, default: float = 0.0) -> None:
    """``--mach``: the freestream Mach number of every aerodynamic model (0 <= M < 1)."""
    command.add_argument("--mach", type=ranged(0.0, 1.0, "a subsonic Mach number", False),
                         default=default, help="freestream Mach number, 0 <= M < 1: "
                         "Prandtl-Glauert in the vortex lattice, the doublet lattice's "
                         "kernel (default %(default)g)")


def unsteady_options(command: argparse.ArgumentParser, defaults: dict) -> None:
    """``--aerodynamics`` and the Q(k) table's options, ranged as in the study schema
    (``defaults``: its ``settings.unsteady``)."""
    command.add_argument("--aerodynamics", choices=("quasi_steady", "unsteady"),
                         default="quasi_steady", help="quasi_steady (eq. 16, default) or "
                         "unsteady (doublet lattice plus the load terms)")
    command.add_argument("--reduced-frequency-max",
                         type=ranged(0.0, 10.000001, "a reduced frequency (at most 10)"),
                         default=defaults["reduced_frequency_max"],
                         help="largest k = omega b / U of the Q(k) table (default %(default)g)")
    command.add_argument("--reduced-frequencies", type=whole(4, 64, "a table size"),
                         default=defaults["n_reduced_frequencies"],
                         help="table size (default %(default)d)")
    mach_option(command, defaults["mach"])
    command.add_argument("--rfa-lags", type=whole(0, 12, "a lag count"),
                         default=defaults["rfa_lags"],
                         help="lags of the rational approximation (default %(default)d)")
    command.add_argument("--rfa-tolerance", type=ranged(0.0, 1.0, "a fit tolerance"),
                         default=defaults["rfa_tolerance"],
                         help="largest fit error accepted (default %(default)g)")


def unsteady_values(args: argparse.Namespace) -> dict:
    """The table's settings from the parsed options."""
    return {"reduced_frequency_max": args.reduced_frequency_max,
            "n_reduced_frequencies": args.reduced_frequencies, "mach": args.mach,
            "rfa_lags": args.rfa_lags, "rfa_tolerance": args.rfa_tolerance}
