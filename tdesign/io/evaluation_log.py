"""The evaluation log of a long case: what an interrupted sizing or calibration run replays.

A JSON-lines file beside the case's record in the results store (the store hands the path to the
case; the design code sees only a mapping)."""

from __future__ import annotations

import json
import os
from collections.abc import MutableMapping
from pathlib import Path


class EvaluationLog(MutableMapping):
    """Evaluations by key, kept in memory and appended to a JSON-lines file as they come.

    A line cut short by an interruption is ignored on reading; everything before it is kept.
    """

    def __init__(self, path: str | Path | None) -> None:
        self.path = None if path is None else Path(path)
        self.entries: dict = {}
        if self.path is not None and self.path.exists():
            for line in self.path.read_text().splitlines():
                try:
                    entry = json.loads(line)
                except json.JSONDecodeError:
                    continue
                self.entries[entry["key"]] = entry["evaluation"]

    def __getitem__(self, key):
        return self.entries[key]

    def __setitem__(self, key, value) -> None:
        self.entries[key] = value
        if self.path is not None:
            with self.path.open("a") as stream:
                stream.write(json.dumps({"key": key, "evaluation": value}) + "\n")
                stream.flush()
                os.fsync(stream.fileno())

    def __delitem__(self, key) -> None:
        raise TypeError("evaluations are never deleted")

    def __iter__(self):
        return iter(self.entries)

    def __len__(self) -> int:
        return len(self.entries)
