"""Parameter paths: addressing a field of the model file from a study.

A path is the field's place in the model file, segments separated by dots.  A segment after a
list selects an element by its ``name`` (or ``control`` for hinges, ``unit`` for joints), or by
position with ``[i]``:

    structure.units.fin.spar.height_m
    structure.hinges.rudder.attachments[1].actuator_stiffness_nmprad
    structure.units.elevator.balance_masses[0].mass_kg
    surfaces.stabilizer.setting.angle_deg
    structure.units.fin.rigid_sections[*].mass_kg        (every rigid section of the fin)

The model is validated again after every change, so a path that lands on a field that does not
exist, or a value out of range, is refused with the field named.
"""

from __future__ import annotations

import copy
import re

_SEGMENT = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)((?:\[(?:\d+|\*)\])*)$")
EVERY = "*"
_SELECTORS = ("name", "control", "unit")


class OverrideError(Exception):
    def __init__(self, path: str, message: str) -> None:
        self.path = path
        super().__init__(message)


def path_steps(path: str) -> list:
    """The segments of a parameter path: names, list positions (int) and ``*``."""
    steps: list = []
    for segment in path.split("."):
        match = _SEGMENT.match(segment)
        if not match:
            raise OverrideError(path, f"malformed parameter path segment {segment!r}")
        steps.append(match.group(1))
        steps.extend(EVERY if i == EVERY else int(i)
                     for i in re.findall(r"\[(\d+|\*)\]", match.group(2)))
    return steps


def _select(node, step, path: str, where: str):
    if isinstance(node, dict):
        if step not in node:
            raise OverrideError(path, f"no field {step!r} at {where or 'the top level'} "
                                f"(fields: {', '.join(map(str, node)) or 'none'})")
        return node[step]
    if isinstance(node, list):
        if isinstance(step, int):
            if step >= len(node):
                raise OverrideError(path, f"{where} has {len(node)} entries, no [{step}]")
            return node[step]
        for item in node:
            if isinstance(item, dict) and any(item.get(key) == step for key in _SELECTORS):
                return item
        names = [str(item.get(k)) for item in node if isinstance(item, dict) for k in _SELECTORS
                 if k in item]
        raise OverrideError(path, f"no entry named {step!r} in {where} (entries: "
                            f"{', '.join(names) or 'none'})")
    raise OverrideError(path, f"{where} is a value, not a group of fields")


def _set(node, steps: list, value, path: str, where: str) -> None:
    step = steps[0]
    if step == EVERY:
        if not isinstance(node, list) or not node:
            raise OverrideError(path, f"{where or 'the top level'} is not a list to take [*] of")
        for index, item in enumerate(node):
            if len(steps) == 1:
                node[index] = value
            else:
                _set(item, steps[1:], value, path, f"{where}[{index}]")
        return
    if len(steps) == 1:
        if isinstance(node, dict):
            if step in node and isinstance(node[step], (dict, list)):
                raise OverrideError(path, f"{path} is a group of fields, not a number")
            node[step] = value
        elif isinstance(node, list) and isinstance(step, int) and step < len(node):
            node[step] = value
        else:
            raise OverrideError(path, f"cannot set {path}: {where} holds no field {step!r}")
        return
    child = _select(node, step, path, where)
    _set(child, steps[1:], value, path,
         f"{where}[{step}]" if isinstance(step, int) else (f"{where}.{step}" if where
                                                           else step))


def apply_overrides(data: dict, overrides: dict[str, float]) -> dict:
    """A deep copy of model-file ``data`` with each path set to its value (``[*]``: every
    entry of a list)."""
    result = copy.deepcopy(data)
    for path, value in overrides.items():
        _set(result, path_steps(path), value, path, "")
    return result


def read_value(data: dict, path: str):
    """The value at ``path`` in model-file ``data`` (an :class:`OverrideError` if none)."""
    node, where = data, ""
    for step in path_steps(path):
        if step == EVERY:          # the value of the first entry stands for all
            step = 0
        node = _select(node, step, path, where)
        where = f"{where}.{step}" if not isinstance(step, int) else f"{where}[{step}]"
    if isinstance(node, (dict, list)):
        raise OverrideError(path, f"{path} is a group of fields, not a number")
    return node


def concrete_paths(data: dict, path: str) -> list[str]:
    """``path`` with every ``[*]`` expanded into the positions of its list in ``data``."""
    steps = path_steps(path)
    if EVERY not in steps:
        return [path]
    found: list[str] = []

    def walk(node, rest: list, text: str) -> None:
        if not rest:
            found.append(text)
            return
        step = rest[0]
        if step == EVERY:
            if not isinstance(node, list) or not node:
                raise OverrideError(path, f"{text or 'the top level'} is not a list to take "
                                    "[*] of")
            for index, item in enumerate(node):
                walk(item, rest[1:], f"{text}[{index}]")
            return
        child = _select(node, step, path, text)
        walk(child, rest[1:], f"{text}[{step}]" if isinstance(step, int)
             else (f"{text}.{step}" if text else step))

    walk(data, steps, "")
    return found


def scaled_fields(data: dict, paths: list[str], factor: float) -> dict[str, float]:
    """{concrete path: its value in ``data`` times ``factor``} for every field of ``paths``."""
    changes: dict[str, float] = {}
    for path in paths:
        for field in concrete_paths(data, path):
            value = read_value(data, field)
            if not isinstance(value, (int, float)) or isinstance(value, bool):
                raise OverrideError(path, f"{field} is not a number to scale")
            changes[field] = float(value) * factor
    return changes
