"""Safe YAML loading with line numbers, and pydantic errors turned into one-line input errors."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, ValidationError

from ..errors import InputError

Spec = TypeVar("Spec", bound=BaseModel)


class _SafeLoader(yaml.SafeLoader):
    """PyYAML's safe loader with YAML 1.2 floats: ``7.0e10`` and ``1e5`` are numbers.

    (YAML 1.1, PyYAML's default, reads an exponent without a sign as a string -- a trap for
    every Young's modulus written by hand.)  Nothing is ever constructed from tags: the safe
    constructors only.
    """


_SafeLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"""^(?:[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?(?:[eE][-+]?[0-9]+)
                |[-+]?\.[0-9_]+(?:[eE][-+]?[0-9]+)?
                |[-+]?\.(?:inf|Inf|INF)
                |\.(?:nan|NaN|NAN))$""", re.X),
    list("-+0123456789."))
FieldPath = tuple[Any, ...]


MAX_FILE_BYTES = 10_000_000
# nodes of the document with every alias expanded: a real model file has a few thousand; a
# "billion laughs" file of a few hundred bytes expands to billions and would hang the loader
MAX_EXPANDED_NODES = 200_000


class _Budget:
    def __init__(self, path: str) -> None:
        self.left, self.path = MAX_EXPANDED_NODES, path

    def spend(self, node: yaml.Node) -> None:
        self.left -= 1
        if self.left < 0:
            raise InputError(f"more than {MAX_EXPANDED_NODES} values once its aliases are "
                             "expanded (an alias bomb?); expected a plain model or study file",
                             file=self.path, line=node.start_mark.line + 1)


def _line_index(node: yaml.Node, path: FieldPath, lines: dict[FieldPath, int],
                budget: _Budget) -> None:
    """Line of every field path; refuses duplicate keys and alias expansion past the budget."""
    budget.spend(node)
    lines.setdefault(path, node.start_mark.line + 1)
    if isinstance(node, yaml.MappingNode):
        seen: dict = {}
        for key_node, value_node in node.value:
            key = key_node.value
            if key in seen:
                raise InputError(f"duplicate key {key!r} (first on line {seen[key]})",
                                 file=budget.path, line=key_node.start_mark.line + 1,
                                 field=format_field_path(path + (key,)))
            seen[key] = key_node.start_mark.line + 1
            _line_index(value_node, path + (key,), lines, budget)
            lines[path + (key,)] = key_node.start_mark.line + 1
    elif isinstance(node, yaml.SequenceNode):
        for index, item in enumerate(node.value):
            _line_index(item, path + (index,), lines, budget)


def format_field_path(path: FieldPath) -> str:
    """``('surfaces', 0, 'chord_m')`` -> ``surfaces[0].chord_m``."""
    text = ""
    for part in path:
        text += f"[{part}]" if isinstance(part, int) else (("." if text else "") + str(part))
    return text


class YamlDocument:
    """A YAML file loaded with ``yaml.SafeLoader`` (nothing in it is evaluated as code)."""

    def __init__(self, path: str | Path) -> None:
        self.path = str(path)
        try:
            text = Path(path).read_text(encoding="utf-8")
        except FileNotFoundError:
            raise InputError("file not found", file=self.path) from None
        except (OSError, UnicodeDecodeError) as error:
            raise InputError(f"cannot read the file ({error.__class__.__name__})",
                             file=self.path) from None
        if len(text) > MAX_FILE_BYTES:
            raise InputError(f"file of {len(text)} characters; expected at most "
                             f"{MAX_FILE_BYTES}", file=self.path)
        try:
            node = yaml.compose(text, Loader=_SafeLoader)
        except yaml.YAMLError as error:
            mark = getattr(error, "problem_mark", None)
            problem = getattr(error, "problem", None) or str(error).splitlines()[0]
            raise InputError(f"malformed YAML: {problem}", file=self.path,
                             line=None if mark is None else mark.line + 1) from None
        self.lines: dict[FieldPath, int] = {}
        if node is not None:
            # before anything is built from it: duplicate keys and alias bombs refused
            _line_index(node, (), self.lines, _Budget(self.path))
        try:
            self.data = yaml.load(text, Loader=_SafeLoader)
        except yaml.YAMLError as error:   # pragma: no cover (compose found it already)
            raise InputError(f"malformed YAML: {error}", file=self.path) from None
        if not isinstance(self.data, dict):
            raise InputError("expected a mapping of fields at the top level", file=self.path,
                             line=1)

    @classmethod
    def from_data(cls, data: Any, path: str) -> "YamlDocument":
        """A document for data that did not come straight from a file (no line numbers)."""
        document = cls.__new__(cls)
        document.path, document.data, document.lines = str(path), data, {}
        if not isinstance(data, dict):
            raise InputError("expected a mapping of fields at the top level", file=str(path))
        return document

    def line_of(self, path: FieldPath) -> int | None:
        """Line of the deepest existing prefix of ``path`` (none for the document as a
        whole: an error of no field has no line to point at)."""
        if not path:
            return None
        for length in range(len(path), -1, -1):
            line = self.lines.get(tuple(path[:length]))
            if line is not None:
                return line
        return None

    def error(self, message: str, path: FieldPath) -> InputError:
        return InputError(message, file=self.path, field=format_field_path(path) or None,
                          line=self.line_of(path))

    def validate(self, spec_type: type[Spec]) -> Spec:
        """Validate the document against a pydantic model; the first error is raised."""
        try:
            return spec_type.model_validate(self.data)
        except ValidationError as error:
            detail = error.errors()[0]
            raise self.error(_message(detail), _data_path(self.data, detail["loc"])) from None


def _data_path(data: Any, loc: tuple) -> FieldPath:
    """The field path in the document: pydantic's ``loc`` without union tags it inserts."""
    path, node = [], data
    for position, part in enumerate(loc):
        last = position == len(loc) - 1
        # union members are tagged in ``loc`` by their kind or class name, absent from the data
        is_tag = isinstance(node, dict) and part not in node and (
            node.get("kind") == part or (not last and isinstance(part, str)
                                         and part[:1].isupper()))
        if is_tag or (isinstance(part, str) and ("[" in part or part.startswith("function-"))):
            continue
        path.append(part)
        if isinstance(node, dict):
            node = node.get(part)
        elif isinstance(node, list) and isinstance(part, int) and part < len(node):
            node = node[part]
        else:
            node = None
    return tuple(path)


def _message(detail: dict) -> str:
    kind = detail.get("type", "")
    if kind == "extra_forbidden":
        return "unknown field (check the spelling; the field reference is in docs/guide.md)"
    if kind == "missing":
        return "required field is missing"
    message = detail.get("msg", "invalid value")
    message = message.removeprefix("Value error, ")
    value = detail.get("input")
    if kind not in ("missing",) and not isinstance(value, (dict, list)):
        message += f" (got {value!r})"
    return message
