"""The command line: results on good input, one clear line and exit code 2 on bad input."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from figures import assert_drawn_figure
from tdesign.cli import main

ROOT = Path(__file__).parents[1]
WING = ROOT / "studies" / "models" / "rectangular_wing.yaml"

GOOD_SURFACE = """
surfaces:
  - name: wing
    sections:
      - {leading_edge_m: [0, 0, -2], chord_m: 1.0}
      - {leading_edge_m: [0, 0, 2], chord_m: 1.0}
    panels: {chordwise: 2, spanwise: 4}
"""


def test_aero_json_has_the_documented_fields(capsys):
    code = main(["aero", str(WING), "--alpha-deg", "4", "--beta-deg", "0", "--speed", "30",
                 "--density", "1.225", "--json"])
    assert code == 0
    result = json.loads(capsys.readouterr().out)
    for key in ("CL", "CY", "CD_induced_nearfield", "CD_induced_trefftz", "force_N",
                "moment_Nm", "n_panels"):
        assert key in result
    assert result["n_panels"] == 2 * 8 * 24
    assert 0.30 < result["CL"] < 0.33          # 4.59 /rad * 4 deg on the A = 8 wing
    lift_from_force = result["force_N"][1]      # body y at small alpha ~ lift
    assert lift_from_force == pytest.approx(result["lift_N"], rel=0.01)


def test_aero_deflection_and_strip_table(tmp_path, capsys):
    strips = tmp_path / "strips.csv"
    main(["aero", str(WING), "--speed", "30", "--json"])
    clean = json.loads(capsys.readouterr().out)["CL"]
    assert main(["aero", str(WING), "--speed", "30", "--deflection", "flap=5",
                 "--strips", str(strips), "--json"]) == 0
    flapped = json.loads(capsys.readouterr().out)["CL"]
    assert flapped > clean + 0.1
    table = pd.read_csv(strips)
    assert set(table.surface) == {"wing_right", "wing_left"} and len(table) == 48
    assert (table.cl > 0).all()


def test_run_writes_table_figure_and_summary(tmp_path, capsys):
    out = tmp_path / "polar"
    assert main(["run", str(ROOT / "studies" / "rectangular_wing_polar.yaml"), "--out",
                 str(out)]) == 0
    table = pd.read_csv(out / "results.csv")
    assert list(table.alpha_deg) == [-4, -2, 0, 2, 4, 6, 8]
    slope = np.polyfit(np.radians(table.alpha_deg), table.CL, 1)[0]
    assert slope == pytest.approx(4.59, rel=0.02)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["cases"] == 7 and summary["status"] == {"ok": 7}
    assert_drawn_figure(out / "figures" / "polar.png")
    assert "polar" in (out / "report.md").read_text()


BAD_MODELS = {
    "zero chord": (GOOD_SURFACE.replace("chord_m: 1.0}", "chord_m: 0.0}", 1),
                   "surfaces[0].sections[0].chord_m"),
    "negative chord": (GOOD_SURFACE.replace("chord_m: 1.0}", "chord_m: -0.5}", 1),
                       "surfaces[0].sections[0].chord_m"),
    "one section": (GOOD_SURFACE.replace("      - {leading_edge_m: [0, 0, 2], chord_m: 1.0}\n",
                                         ""), "surfaces[0].sections"),
    "zero panels": (GOOD_SURFACE.replace("chordwise: 2", "chordwise: 0"),
                    "surfaces[0].panels.chordwise"),
    "nan": (GOOD_SURFACE.replace("[0, 0, 2]", "[0, .nan, 2]"),
            "surfaces[0].sections[1].leading_edge_m[1]"),
    "inf": (GOOD_SURFACE.replace("chord_m: 1.0}", "chord_m: .inf}", 1),
            "surfaces[0].sections[0].chord_m"),
    "control outside": (GOOD_SURFACE + "    controls: [{name: f, hinge_chord_fraction: 0.7, "
                                       "span_start: 0.5, span_end: 1.4}]\n",
                        "surfaces[0].controls[0].span_end"),
    "hinge outside": (GOOD_SURFACE + "    controls: [{name: f, hinge_chord_fraction: 1.0}]\n",
                      "surfaces[0].controls[0].hinge_chord_fraction"),
    "unknown key": (GOOD_SURFACE.replace("panels:", "panel_count: 3\n    panels:"),
                    "surfaces[0].panel_count"),
    "coincident sections": (GOOD_SURFACE.replace("[0, 0, 2]", "[-1, 0, -2]"),
                            "surfaces[0].sections[1].leading_edge_m"),
    "string number": (GOOD_SURFACE.replace("chord_m: 1.0}", "chord_m: one}", 1),
                      "surfaces[0].sections[0].chord_m"),
    "malformed": ("surfaces: [\n  - name: x\n", None),
    "not a mapping": ("- 1\n- 2\n", None),
    "no surfaces": ("name: empty\nsurfaces: []\n", "surfaces"),
}


@pytest.mark.parametrize("case", sorted(BAD_MODELS))
def test_bad_model_gives_one_line_with_file_and_field(case, tmp_path, capsys):
    text, field = BAD_MODELS[case]
    path = tmp_path / "bad_model.yaml"
    path.write_text(text)
    assert main(["aero", str(path), "--speed", "10"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and str(path) in err
    if field is not None:
        assert field in err, err


def test_missing_model_file_and_bad_options(tmp_path, capsys):
    assert main(["aero", str(tmp_path / "nowhere.yaml")]) == 2
    assert "file not found" in capsys.readouterr().err
    assert main(["aero", str(WING), "--deflection", "aileron=3"]) == 2
    assert "no control surface named aileron" in capsys.readouterr().err
    assert main(["aero", str(WING), "--alpha-deg", "95"]) == 2
    assert "--alpha-deg" in capsys.readouterr().err
    assert main(["aero", str(WING), "--speed", "-3"]) == 2
    assert "speed" in capsys.readouterr().err


def test_bad_study_names_the_study_field(tmp_path, capsys):
    study = tmp_path / "study.yaml"
    study.write_text("model: missing.yaml\nanalysis: {kind: aero, speed_mps: 10, alpha_deg: [0]}\n")
    assert main(["validate", str(study)]) == 2
    assert "study.yaml:1: model:" in capsys.readouterr().err
    (tmp_path / "m.yaml").write_text(GOOD_SURFACE)
    study.write_text("model: m.yaml\nanalysis: {kind: wind_tunnel}\n")
    assert main(["validate", str(study)]) == 2
    assert "analysis" in capsys.readouterr().err
    study.write_text("model: m.yaml\nanalysis: {kind: aero, speed_mps: 10, alpha_deg: []}\n")
    assert main(["run", str(study), "--out", str(tmp_path / "o")]) == 2
    assert "analysis.alpha_deg" in capsys.readouterr().err


def test_process_exit_code_and_no_traceback(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(GOOD_SURFACE.replace("chord_m: 1.0}", "chord_m: -1}", 1))
    process = subprocess.run([sys.executable, "-m", "tdesign.cli", "aero", str(path)],
                             capture_output=True, text=True, timeout=120)
    assert process.returncode == 2
    assert "Traceback" not in process.stderr and process.stderr.count("\n") == 1


def test_yaml_is_loaded_safely(tmp_path, capsys):
    path = tmp_path / "evil.yaml"
    path.write_text("name: !!python/object/apply:os.system ['echo pwned']\n" + GOOD_SURFACE)
    assert main(["aero", str(path)]) == 2
    assert "malformed YAML" in capsys.readouterr().err


def test_an_alias_bomb_and_duplicate_keys_are_refused_in_one_line(tmp_path, capsys):
    """A 400-byte 'billion laughs' file used to hang `tdesign aero`; a repeated key was
    silently overwritten by the later one."""
    lines = ['a: &a ["x","x","x","x","x","x","x","x","x"]']
    for previous, name in zip("abcdefgh", "bcdefghi"):
        lines.append(f"{name}: &{name} [" + ",".join([f"*{previous}"] * 9) + "]")
    bomb = tmp_path / "bomb.yaml"
    bomb.write_text("\n".join(lines) + "\n")
    assert len(bomb.read_bytes()) < 500
    assert main(["aero", str(bomb)]) == 2
    error = capsys.readouterr().err.strip()
    assert "alias bomb" in error and str(bomb) in error and len(error.splitlines()) == 1
    duplicate = tmp_path / "duplicate.yaml"
    duplicate.write_text(WING.read_text() + "name: another\n")
    assert main(["aero", str(duplicate)]) == 2
    error = capsys.readouterr().err.strip()
    assert "duplicate key 'name' (first on line" in error and len(error.splitlines()) == 1
