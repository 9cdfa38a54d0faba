"""A new analysis kind is one module and one registry entry: the guide's example kind,
registered at run time, runs as a study and agrees with the ``modes`` kind."""

from __future__ import annotations

import importlib.util
import json
import re
import sys
from pathlib import Path

import pytest

from tdesign.analyses import KINDS, register
from tdesign.cli import main
from tdesign.study.runner import run_study
from tdesign.study.study_file import load_study

ROOT = Path(__file__).parents[1]
MODEL = ROOT / "studies" / "models" / "dsm_ttail.yaml"


def _example_module(tmp_path: Path):
    guide = (ROOT / "docs" / "guide.md").read_text()
    code = re.search(r"<!-- example kind -->\n```python\n(.*?)```", guide, re.S).group(1)
    path = tmp_path / "mass_kind.py"
    path.write_text(code)
    spec = importlib.util.spec_from_file_location("mass_kind", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules["mass_kind"] = module     # as an import would: pydantic resolves names there
    spec.loader.exec_module(module)
    return module


@pytest.fixture
def mass_kind(tmp_path):
    module = _example_module(tmp_path)
    register(module.KIND)
    yield module.KIND
    del KINDS[module.KIND.name]
    del sys.modules["mass_kind"]


def _study(tmp_path: Path, name: str, analysis: str) -> Path:
    path = tmp_path / f"{name}.yaml"
    path.write_text(f"name: {name}\nmodel: {MODEL}\nanalysis: {analysis}\n")
    return path


def test_an_unregistered_kind_is_refused_in_one_line(tmp_path, capsys):
    path = _study(tmp_path, "m", "{kind: mass}")
    assert main(["validate", str(path)]) == 2
    error = capsys.readouterr().err.strip()
    assert len(error.splitlines()) == 1 and "analysis" in error and "mass" in error


def test_the_example_kind_runs_as_a_study_and_agrees_with_the_modes_kind(tmp_path, mass_kind,
                                                                         capsys):
    modes = run_study(load_study(_study(tmp_path, "modes", "{kind: modes, count: 4}")),
                      tmp_path / "modes_out")
    mass = run_study(load_study(_study(tmp_path, "mass", "{kind: mass}")),
                     tmp_path / "mass_out")
    assert mass.table.total_kg.iloc[0] == pytest.approx(
        modes.table.total_mass_kg.iloc[0], rel=1e-12)
    fin = run_study(load_study(_study(tmp_path, "fin", "{kind: mass, units: [fin]}")),
                    tmp_path / "fin_out")
    record = next((tmp_path / "modes_out" / "cases").glob("*.json")).read_text()
    breakdown = {row["unit"]: row["total_kg"]
                 for row in json.loads(record)["outputs"]["mass_breakdown"]}
    assert fin.table.total_kg.iloc[0] == pytest.approx(breakdown["fin"], rel=1e-12)
    assert fin.table.total_kg.iloc[0] < mass.table.total_kg.iloc[0]
    # its report section and the command line see it like any other kind
    assert main(["run", str(_study(tmp_path, "cli", "{kind: mass}")), "--out",
                 str(tmp_path / "cli_out")]) == 0
    assert f"mass {mass.table.total_kg.iloc[0]:.4g} kg" in (
        tmp_path / "cli_out" / "report.md").read_text()
    # an unknown field of the new kind is refused like any other
    bad = _study(tmp_path, "bad", "{kind: mass, unit: [fin]}")
    assert main(["validate", str(bad)]) == 2
    assert "unit" in capsys.readouterr().err
