"""The one error hierarchy of tdesign.

Input errors name the file, the line (where known) and the field path, and say what was expected;
the CLI prints ``str(error)`` on one line and exits with code 2.  Numerical outcomes such as static
divergence, no convergence or "no flutter below the speed limit" are *results* carrying their
iteration history (``StaticResult``, ``FlutterResult``), not exceptions; the classes below are for
things that prevent an analysis from running at all.
"""

from __future__ import annotations


class TdesignError(Exception):
    """Base class of every error raised on purpose by tdesign."""


class InputError(TdesignError):
    """Bad user input: a file, the field path inside it, and what was expected.

    Parameters
    ----------
    message : what was expected, or what is wrong, in plain words.
    file : path of the offending file as the user gave it (``None`` for command-line input).
    field : dotted field path, e.g. ``surfaces[0].sections[1].chord_m``.
    line : 1-based line in ``file`` where the field starts, when known.
    """

    def __init__(self, message: str, *, file: str | None = None, field: str | None = None,
                 line: int | None = None) -> None:
        self.message = message
        self.file = file
        self.field = field
        self.line = line
        super().__init__(self.__str__())

    def __str__(self) -> str:
        where = ""
        if self.file is not None:
            where = self.file + (f":{self.line}" if self.line is not None else "") + ": "
        what = f"{self.field}: " if self.field else ""
        return (where + what + self.message).replace("\n", " ")

    def located(self, *, file: str | None = None, field_prefix: str | None = None,
                line: int | None = None) -> "InputError":
        """Return a copy with a file and/or an outer field path added (innermost wins)."""
        field_path = self.field
        if field_prefix:
            field_path = field_prefix if not field_path else (
                field_prefix + ("" if field_path.startswith("[") else ".") + field_path)
        return type(self)(self.message, file=self.file or file, field=field_path,
                          line=self.line if self.line is not None else line)


class GeometryError(InputError):
    """Degenerate or inconsistent geometry (zero-area panels, coincident sections, ...)."""


class StructureError(InputError):
    """Inconsistent structural model (unknown node, zero-length hinge axis, mechanism, ...)."""


class AnalysisError(TdesignError):
    """An analysis that cannot give a trustworthy answer for its inputs (a crossing outside
    the reduced-frequency table it could build, a state-space model whose critical speed is
    not a speed): one line for the user, never a number in a table."""
