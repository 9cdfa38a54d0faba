"""The results store: one JSON file per finished case, written atomically as it finishes.

Layout of an output folder::

    manifest.json        study name, hashes of the study and of the model, tdesign version
    study.yaml           copy of the study file as run
    cases/<key>.json     one finished case: inputs, outputs, timing, status, key
    cases/<key>.evaluations.jsonl   the evaluations of a long case (sizing, calibration) so
                         far, replayed when the interrupted case runs again

A case file appears complete or not at all (written to a temporary file, flushed, then renamed),
so a study killed at any moment loses at most the cases in flight.  One run writes a folder at a
time: ``.lock`` holds an exclusive lock (released by the system when the process ends, however
it ends) and names its holder for the run that is refused.  Re-running the same study
skips every case whose file exists; a different study or model is refused unless ``fresh``.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
import socket
import tempfile
import time
from pathlib import Path

from .. import __version__
from ..errors import InputError


class ResultsStore:
    def __init__(self, directory: str | Path) -> None:
        self.directory = Path(directory)
        self.cases_dir = self.directory / "cases"

    @contextlib.contextmanager
    def lock(self):
        """Hold the folder for this run; another run into it is refused naming the holder."""
        self.directory.mkdir(parents=True, exist_ok=True)
        path = self.directory / ".lock"
        stream = open(path, "a+")
        try:
            fcntl.flock(stream, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            stream.seek(0)
            holder = stream.read().strip() or "another process"
            stream.close()
            raise InputError(f"another tdesign run is writing this folder ({holder}): wait "
                             "for it to finish or use another --out folder",
                             file=str(self.directory)) from None
        try:
            stream.seek(0)
            stream.truncate()
            stream.write(f"pid {os.getpid()} on {socket.gethostname()} since "
                         f"{time.strftime('%Y-%m-%d %H:%M:%S')}")
            stream.flush()
            yield self
        finally:
            stream.close()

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
        self.refuse_foreign()
        if fresh and self.cases_dir.exists():
            self._discard()
        self.cases_dir.mkdir(parents=True, exist_ok=True)
        _atomic_write(self.manifest_path, json.dumps({
            "study": study_name, "study_hash": study_hash, "model_hash": model_hash,
            "tdesign_version": __version__}, indent=2) + "\n")
        _atomic_write(self.directory / "study.yaml", study_text)

    def refuse_foreign(self) -> None:
        """A ``cases/`` folder that no tdesign run made: never write into it, never delete
        it (checked before the lock is taken, so such a folder is left untouched)."""
        if self.cases_dir.exists() and not self._owned():
            raise InputError("this folder has a cases/ folder but no tdesign manifest "
                             "(manifest.json): it was not written by `tdesign run`, so its "
                             "cases are neither used nor deleted; choose another --out folder",
                             file=str(self.directory))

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
            if isinstance(record, dict) and isinstance(record.get("key"), str):
                records[record["key"]] = record    # a stray JSON file is not a case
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


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


_UMASK = _umask()


def _atomic_write(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(handle, "w") as stream:
            stream.write(text)
            stream.flush()
            os.fsync(stream.fileno())
        # mkstemp makes the file private (0600); a case record is read like the tables beside
        # it, so it gets the permissions any file written here gets (0666 less the umask)
        os.chmod(temporary, 0o666 & ~_UMASK)
        os.replace(temporary, path)
    except BaseException:
        if os.path.exists(temporary):
            os.unlink(temporary)
        raise
