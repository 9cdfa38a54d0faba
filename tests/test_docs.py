"""Every field of the model and study schemas is documented (the README or docs/guide.md),
every verification row names tests that exist, and the README's example runs."""

from __future__ import annotations

import typing
from pathlib import Path

import pytest
from pydantic import BaseModel

from tdesign.io.model_file import ModelSpec
from tdesign.analyses import KINDS
from tdesign.study.study_file import StudySpec

README = (Path(__file__).parents[1] / "README.md").read_text()
GUIDE = (Path(__file__).parents[1] / "docs" / "guide.md").read_text()


def _field_names(model: type[BaseModel]) -> set[str]:
    names = set()
    for name, info in model.model_fields.items():
        names.add(name)
        for arg in [info.annotation, *typing.get_args(info.annotation)]:
            for inner in [arg, *typing.get_args(arg)]:
                if isinstance(inner, type) and issubclass(inner, BaseModel):
                    names |= _field_names(inner)
    return names


def test_every_schema_field_is_documented():
    fields = _field_names(ModelSpec) | _field_names(StudySpec)
    for kind in KINDS.values():      # the analysis union: every registered kind's schema
        fields |= _field_names(kind.schema)
    missing = sorted(name for name in fields if f"{name}" not in README + GUIDE)
    assert not missing, missing
    assert "leading_edge_m" in fields and "vortex_core_fraction" in fields
    assert "repair_rounds" in fields and "guided_damping" in fields


def test_every_verification_row_names_tests_that_exist():
    page = (Path(__file__).parents[1] / "docs" / "verification.md").read_text()
    rows = [line for line in page.splitlines() if line.startswith("| ")][2:]
    assert len(rows) >= 60
    tests = Path(__file__).parent
    for row in rows:
        named = [cell.strip().strip("`") for cell in row.rstrip(" |").rsplit("|", 1)[1].split("<br>")]
        assert named and all("::" in name for name in named), row
        for name in named:
            file, function = name.strip().split("::")
            assert f"def {function}(" in (tests / file).read_text(), name


def test_the_readme_python_example_gives_the_pinned_flutter_speed(capsys, monkeypatch):
    """The README's Python block, up to the study run (that half is the study tests'), from
    the project folder: the calibrated T-tail's antisymmetric flutter on x4 and 32 modes."""
    import re

    code = re.search(r"\*\*Python\.\*\*.*?```python\n(.*?)```", README, re.S).group(1)
    flutter_half = code.split("study = run_study")[0]
    monkeypatch.chdir(Path(__file__).parents[1])
    namespace: dict = {}
    exec(compile(flutter_half, "README.md", "exec"), namespace)
    result = namespace["result"]
    assert result.flutter_speed == pytest.approx(23.548, rel=1e-3)
    assert result.flutter_frequency_hz == pytest.approx(1.25, rel=0.02)
    assert str(result.flutter_speed) in capsys.readouterr().out
