"""The results store: one JSON file per finished case, written atomically as it finishes.

Layout of an output folder::

    manifest.json        study name, hashes of the study and of the model, tdesign version
    study.yaml           copy of the study file as run
    cases/<key>.json     one finished case: inputs, outputs, timing, status, key
    cases/<key>.evaluations.jsonl   the evaluations of a long case (sizing, calibration) so
                         far, replayed when the interrupted case runs again

A case file appears complete or not at all (written to a temporary file, flushed, then renamed),
so a study killed at any moment loses at most the cases in flight.  Re-running the same study
skips every case whose file exists; a different study or model is refused unless ``fresh``.
"""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import MutableMapping
from pathlib import Path

from .. import __version__
from ..errors import InputError


class ResultsStore:
    def __init__(self, directory: str | Path) -> None:
        self.directory = Path(directory)
        self.cases_dir = self.directory / "cases"

    @property
    def manifest_path(self) -> Path:
        return self.directory / "manifest.json"

    def open(self, study_name: str, study_hash: str, model_hash: str, study_text: str,
             fresh: bool = False) -> None:
        """Create the store, or check that an existing one belongs to the same study."""
        if self.manifest_path.exists() and not fresh:
            manifest = json.loads(self.manifest_path.read_text())
            changed = [what for what, key, value in (
                ("study", "study_hash", study_hash), ("model", "model_hash", model_hash))
                if manifest.get(key) != value]
            if changed:
                raise InputError(f"the {' and '.join(changed)} changed since the results in "
                                 "this folder were computed: re-run with --fresh to discard "
                                 "them, or use another --out folder", file=str(self.directory))
        if self.cases_dir.exists() and not self._owned():
            # a `cases/` folder that no tdesign run made: never write into it, never delete it
            raise InputError("this folder has a cases/ folder but no tdesign manifest "
                             "(manifest.json): it was not written by `tdesign run`, so its "
                             "cases are neither used nor deleted; choose another --out folder",
                             file=str(self.directory))
        if fresh and self.cases_dir.exists():
            self._discard()
        self.cases_dir.mkdir(parents=True, exist_ok=True)
        _atomic_write(self.manifest_path, json.dumps({
            "study": study_name, "study_hash": study_hash, "model_hash": model_hash,
            "tdesign_version": __version__}, indent=2) + "\n")
        _atomic_write(self.directory / "study.yaml", study_text)

    def _owned(self) -> bool:
        """Whether the folder carries a manifest that ``tdesign run`` wrote."""
        try:
            manifest = json.loads(self.manifest_path.read_text())
        except (OSError, json.JSONDecodeError):
            return False
        return isinstance(manifest, dict) and {"study_hash", "model_hash",
                                               "tdesign_version"} <= set(manifest)

    def _discard(self) -> None:
        """Delete the files the store writes (case records, evaluation logs, their temporary
        files) and nothing else: a file a user put there stays."""
        for path in self.cases_dir.iterdir():
            name = path.name
            ours = path.is_file() and (
                name.endswith(".json") or name.endswith(".evaluations.jsonl")
                or (name.startswith(".") and name.endswith(".tmp")))
            if ours:
                path.unlink()

    def finished(self) -> dict[str, dict]:
        """Finished case records by key (unreadable partial files are ignored)."""
        records = {}
        for path in sorted(self.cases_dir.glob("*.json")):
            try:
                record = json.loads(path.read_text())
            except (OSError, json.JSONDecodeError):
                continue
            records[record["key"]] = record
        return records

    def record(self, record: dict) -> None:
        """Store one finished case atomically."""
        _atomic_write(self.cases_dir / f"{record['key']}.json",
                      json.dumps(record, sort_keys=True, default=_plain) + "\n")


def _plain(value):
    try:
        return value.item()        # numpy scalars
    except AttributeError:
        return str(value)


def _atomic_write(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(handle, "w") as stream:
            stream.write(text)
            stream.flush()
            os.fsync(stream.fileno())
        os.replace(temporary, path)
    except BaseException:
        if os.path.exists(temporary):
            os.unlink(temporary)
        raise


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
