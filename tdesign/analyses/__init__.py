"""The analysis kinds, registered in one place.

Each kind is one module (its schema, checks, cases, evaluation, tables and report section);
the study file's ``analysis:`` union, the runner, the workers and the report find a kind here
by its name.  A new kind is a new module and one entry of ``KINDS``.
"""

from __future__ import annotations

from . import aero, calibration, flutter, modes, pareto, sizing, static
from .base import AnalysisKind

KINDS: dict[str, AnalysisKind] = {kind.name: kind for kind in (
    aero.KIND, modes.KIND, static.KIND, flutter.FLUTTER, flutter.ENVELOPE, flutter.SWEEP,
    calibration.KIND, sizing.KIND, pareto.KIND)}


def kind(name: str) -> AnalysisKind:
    """The kind called ``name`` (a case's kind or a study's ``analysis.kind``)."""
    return KINDS[name]


def register(new: AnalysisKind) -> None:
    """Add a kind at run time (a plug-in; a kind of the package is an entry of ``KINDS``).

    The study schema picks it up at once; local worker processes and Dask workers import
    the package's registry, so a kind registered here runs in this process (``workers: 1``).
    """
    if new.name in KINDS and KINDS[new.name] is not new:
        raise ValueError(f"an analysis kind named {new.name!r} is registered already")
    KINDS[new.name] = new
