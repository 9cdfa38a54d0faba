"""The same case gives the same answer in every execution path and thread setting.

BLAS is pinned to one thread inside every path (the command, the study runner's cases, local
workers, Dask workers), so the machine's thread settings cannot move a result: the deformed-
geometry flutter case below (static solves at every speed, the path most sensitive to round-
off) is run by the command with OpenBLAS allowed one and two threads and by a study, and must
agree to 1e-9.  (Local processes against a Dask cluster: ``test_study.py``.)
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml

from tdesign.cli import main

MODEL = Path(__file__).parents[1] / "studies" / "models" / "dsm_ttail.yaml"
CASE = ["--phi-st-deg", "12", "--deformed", "--speed-max", "30", "--speeds", "10",
        "--modes", "8"]


def _command(threads: int) -> dict:
    environment = {**os.environ, "OPENBLAS_NUM_THREADS": str(threads),
                   "OMP_NUM_THREADS": str(threads)}
    run = subprocess.run([sys.executable, "-m", "tdesign.cli", "flutter", str(MODEL), *CASE,
                          "--json"], capture_output=True, text=True, env=environment,
                         timeout=600)
    assert run.returncode == 0, run.stderr
    return json.loads(run.stdout)


def test_a_case_gives_the_same_answer_with_one_or_two_blas_threads_and_in_a_study(tmp_path):
    one, two = _command(1), _command(2)
    assert one["flutter_speed_mps"] is not None
    for key in ("flutter_speed_mps", "flutter_frequency_hz", "static_solves", "iterations"):
        assert two[key] == pytest.approx(one[key], rel=1e-9, abs=0), key
    assert one["divergence_speed_mps"] == two["divergence_speed_mps"]
    study = tmp_path / "study.yaml"
    study.write_text(yaml.safe_dump({
        "name": "same", "model": str(MODEL),
        "analysis": {"kind": "flutter", "phi_st_deg": 12.0, "geometry": "deformed"},
        "settings": {"speed_max_mps": 30.0, "n_speeds": 10, "n_modes": 8}}))
    assert main(["run", str(study), "--out", str(tmp_path / "out")]) == 0
    row = pd.read_csv(tmp_path / "out" / "results.csv").iloc[0]
    assert row.flutter_speed_mps == pytest.approx(one["flutter_speed_mps"], rel=1e-9, abs=0)
    assert row.static_solves == one["static_solves"]
