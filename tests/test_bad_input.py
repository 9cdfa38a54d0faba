"""Bad input and ordinary mistakes through the command line, all held to the same rules.

Each case runs ``tdesign`` as a user would, in a folder of its own, and must: exit with the
documented code (2 bad input, 3 an analysis that cannot be carried out), print exactly one
line on stderr that names the file, the field or the option, print no traceback, write nothing
outside the output folder it was given, and delete nothing of the user's.  The kinds' own
schema errors are in ``test_study.py``, ``test_cli_and_input.py``, ``test_structure_file.py``,
``test_sizing.py`` and ``test_pareto.py`` (about 90 more cases).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml

from tdesign.cli import main

ROOT = Path(__file__).parents[1]
MODEL = ROOT / "studies" / "models" / "dsm_ttail.yaml"
QUICK = ["--speeds", "4", "--modes", "4", "--speed-max", "20"]


def _model(folder: Path, edit=None, name="model.yaml") -> Path:
    data = yaml.safe_load(MODEL.read_text())
    if edit:
        edit(data)
    path = folder / name
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def _study(folder: Path, model: Path, analysis: dict, **extra) -> Path:
    path = folder / "study.yaml"
    path.write_text(yaml.safe_dump({"name": "bad", "model": str(model), "analysis": analysis,
                                    **extra}, sort_keys=False))
    return path


def _no_root(data):
    del data["structure"]["root"]


def _file(folder: Path, name: str, text: str = "") -> Path:
    path = folder / name
    path.write_text(text)
    return path


def _store_with_stray_records(folder: Path) -> Path:
    """A finished modes study whose store then gets a truncated and a stray record."""
    study = _study(folder, MODEL, {"kind": "modes", "count": 4})
    out = folder / "out"
    assert main(["run", str(study), "--out", str(out)]) == 0
    _file(out / "cases", "0123.json", '{"key": "0123", "status": "ok", "outp')
    _file(out / "cases", "notes.json", '["not a case"]')
    return out


def _sizing(folder: Path, **fields) -> Path:
    """A sizing study of the representative T-tail with ``fields`` added to its analysis."""
    analysis = {"kind": "sizing", "alpha_deg": [4.0], "phi_st_deg": [6.0],
                "variables": [{"name": "fin_height", "path": "structure.units.fin.spar.height_m",
                               "min": 0.004, "max": 0.015}], **fields}
    analysis.setdefault("target_speed_mps", 22.0)
    if analysis["target_speed_mps"] is None:
        del analysis["target_speed_mps"]
    return _study(folder, MODEL, analysis)


ACTUATOR = "structure.hinges.elevator.attachments[2].actuator_stiffness_nmprad"

# (name, argv builder (folder -> argv), exit code, words the one line must hold)
CASES = [
    ("V_D of zero", lambda d: ["validate", str(_sizing(d, target_speed_mps=None,
                                                       dive_speed_mps=0.0))], 2,
     ["analysis.dive_speed_mps", "greater than 0"]),
    ("V_D and a different target", lambda d: ["validate", str(_sizing(d, dive_speed_mps=20.0))],
     2, ["dive_speed_mps or target_speed_mps"]),
    ("damping margin of 0.25", lambda d: ["validate", str(_sizing(d, damping_margin=0.25))], 2,
     ["analysis.damping_margin", "less than 0.2"]),
    ("damping margin of 0", lambda d: ["validate", str(_sizing(d, damping_margin=0.0))], 2,
     ["analysis.damping_margin", "greater than 0"]),
    ("damping margin above the structural damping", lambda d: ["validate", str(_sizing(
        d, damping_margin=0.015))], 2, ["analysis.damping_margin", "structural damping 0.01"]),
    ("damping margin with unsteady aerodynamics", lambda d: ["validate", str(_study(
        d, MODEL, yaml.safe_load(_sizing(d, damping_margin=0.005).read_text())["analysis"],
        settings={"aerodynamics": "unsteady"}))], 2,
     ["analysis.damping_margin", "quasi-steady aerodynamics only"]),
    ("failure case naming a missing actuator", lambda d: ["validate", str(_sizing(
        d, failure_cases=[{"name": "lost", "changes": {
            "structure.hinges.elevator.attachments[9].actuator_stiffness_nmprad": 0.0}}]))],
     2, ["analysis.failure_cases[0].changes", "attachments[9]"]),
    ("unknown scaling law", lambda d: ["validate", str(_study(d, ROOT / "studies" / "models" /
                                                              "dsm_ttail_calibrated.yaml", {
        "kind": "sizing", "target_speed_mps": 12.0, "alpha_deg": [4.0], "phi_st_deg": [6.0],
        "variables": [{"section_scale": ["structure.units.fin.spar[0]"], "law": "diameter",
                       "min": 0.5, "max": 2.0}]}))], 2, ["analysis.variables[0].law"]),
    ("case costs without failure cases", lambda d: ["validate", str(_sizing(
        d, case_costs=True))], 2, ["case_costs needs failure_cases"]),
    ("tolerance band on no design variable", lambda d: ["validate", str(_sizing(
        d, tolerances=[{"variable": "elevator_actuator", "band": 0.2}]))], 2,
     ["analysis.tolerances[0].variable", "no design variable named 'elevator_actuator'"]),
    ("tolerance band on a spar", lambda d: ["validate", str(_sizing(
        d, tolerances=[{"variable": "fin_height", "band": 0.2}]))], 2,
     ["analysis.tolerances[0].variable", "not an actuator stiffness or a balance mass"]),
    ("tolerance band of 100 %", lambda d: ["validate", str(_sizing(
        d, tolerances=[{"variable": "fin_height", "band": 1.0}]))], 2,
     ["analysis.tolerances[0].band", "less than 1"]),
    ("--out is a file", lambda d: ["flutter", str(MODEL), *QUICK, "--out",
                                   str(_file(d, "taken"))], 2, ["--out", "is a file"]),
    ("--out under /proc", lambda d: ["flutter", str(MODEL), *QUICK, "--out", "/proc/tdesign"],
     2, ["--out", "cannot write"]),
    ("--out read-only folder", lambda d: ["static", str(MODEL), "--speed", "5", "--out",
                                          "/proc/self/tdesign"], 2, ["--out"]),
    ("run --out is a file", lambda d: ["run", str(_study(d, MODEL, {"kind": "modes"})),
                                       "--out", str(_file(d, "taken"))], 2, ["is a file"]),
    ("--strips into a missing folder", lambda d: ["aero", str(MODEL), "--strips",
                                                  str(d / "missing" / "s.csv")], 2,
     ["--strips", "does not exist"]),
    ("--strips is a folder", lambda d: ["aero", str(MODEL), "--strips", str(d)], 2,
     ["--strips", "folder"]),
    ("static without a root", lambda d: ["static", str(_model(d, _no_root)), "--speed", "5",
                                         "--method", "full"], 2, ["root"]),
    ("modal static without a root", lambda d: ["static", str(_model(d, _no_root)), "--speed",
                                               "5"], 2, ["model.yaml"]),
    ("flutter without a root", lambda d: ["flutter", str(_model(d, _no_root)), *QUICK], 2,
     ["model.yaml"]),
    ("phi_st of 180 deg", lambda d: ["flutter", str(MODEL), "--phi-st-deg", "180"], 2,
     ["--phi-st-deg", "(-89, 89)"]),
    ("alpha of 3600 deg", lambda d: ["aero", str(MODEL), "--alpha-deg", "3600"], 2,
     ["--alpha-deg"]),
    ("beta not a number", lambda d: ["gaf", str(MODEL), "--beta-deg", "north"], 2,
     ["--beta-deg"]),
    ("negative speed", lambda d: ["static", str(MODEL), "--speed", "-5"], 2, ["--speed"]),
    ("zero density", lambda d: ["flutter", str(MODEL), "--density", "0"], 2, ["--density"]),
    ("damping of 1", lambda d: ["flutter", str(MODEL), "--damping", "1"], 2, ["--damping"]),
    ("negative speed limit", lambda d: ["flutter", str(MODEL), "--speed-max", "-1"], 2,
     ["--speed-max"]),
    ("infinite refinement", lambda d: ["aero", str(MODEL), "--refine", "inf"], 2,
     ["--refine"]),
    ("zero modes", lambda d: ["modes", str(MODEL), "--count", "0"], 2, ["--count"]),
    ("deflection of 3600 deg", lambda d: ["aero", str(MODEL), "--deflection", "rudder=3600"],
     2, ["deflections.rudder", "3600 deg"]),
    ("deflection without a value", lambda d: ["aero", str(MODEL), "--deflection", "rudder"],
     2, ["--deflection"]),
    ("unknown control", lambda d: ["aero", str(MODEL), "--deflection", "aileron=2"], 2,
     ["aileron"]),
    ("missing model", lambda d: ["modes", str(d / "nothing.yaml")], 2, ["nothing.yaml"]),
    ("model is a folder", lambda d: ["modes", str(d)], 2, ["user"]),
    ("empty model file", lambda d: ["modes", str(_file(d, "empty.yaml"))], 2, ["empty.yaml"]),
    ("binary model file", lambda d: ["aero", str(_file(d, "b.yaml", "\x00\x01\x02"))], 2,
     ["b.yaml"]),
    ("model is a list", lambda d: ["aero", str(_file(d, "l.yaml", "- 1\n- 2\n"))], 2,
     ["l.yaml"]),
    ("a mesh too large for memory", lambda d: ["aero", str(_file(d, "huge.yaml", (
        ROOT / "studies" / "models" / "rectangular_wing.yaml").read_text().replace(
        "chordwise: 8", "chordwise: 100").replace("spanwise: 24", "spanwise: 1000")))], 2,
     ["huge.yaml", "200000 panels", "GB"]),
    ("rigid section at a missing node", lambda d: ["modes", str(_model(
        d, lambda m: m["structure"]["units"][0]["rigid_sections"][2].update(node=99)))], 2,
     ["rigid_sections[2].node", "model.yaml:"]),
    ("report of a folder that is no output", lambda d: ["report", str(d)], 2,
     ["not a study output"]),
    ("report of a truncated results table", lambda d: (lambda out: (
        _file(out, "results.csv", '"case,kind\n1,"x'), ["report", str(out)])[1])(
        _store_with_stray_records(d)), 2, ["not a readable study output"]),
    ("study with an unknown kind", lambda d: ["validate", str(_study(d, MODEL, {"kind": "cfd"}))],
     2, ["analysis", "cfd"]),
    ("study whose model is missing", lambda d: ["run", str(_study(d, d / "none.yaml",
                                                                  {"kind": "modes"}))], 2,
     ["model"]),
    ("study with a negative worker count", lambda d: ["run", str(_study(
        d, MODEL, {"kind": "modes"})), "--workers", "-2"], 2, ["--workers"]),
    ("study with an unknown top-level key", lambda d: ["validate", str(_study(
        d, MODEL, {"kind": "modes"}, colour="red"))], 2, ["colour"]),
    ("calibration of a field no trial can set", lambda d: ["validate", str(_study(d, MODEL, {
        "kind": "calibration", "frequencies": [{"description": "bending of fin",
                                                "frequency_hz": 2.0}],
        "parameters": [{"path": "structure.units.fin.elements", "min": 2, "max": 9}]}))], 2,
     ["analysis.parameters[0].path", "structure.units.fin.elements",
      "not a model field tdesign can vary"]),
    ("calibration configuration on a mesh field", lambda d: ["validate", str(_study(d, MODEL, {
        "kind": "calibration", "frequencies": [{
            "description": "bending of fin", "frequency_hz": 2.0,
            "configuration": {"surfaces.fin.panels.chordwise": 4}}],
        "parameters": [{"path": "structure.units.fin.spar.height_m", "min": 0.001,
                        "max": 0.1}]}))], 2,
     ["configuration", "surfaces.fin.panels.chordwise", "not a model field"]),
    ("unreachable Dask scheduler", lambda d: ["run", str(_study(
        d, MODEL, {"kind": "modes"})), "--scheduler", "tcp://127.0.0.1:9", "--out",
        str(d / "out")], 2, ["scheduler"]),
]


def _snapshot(folder: Path) -> dict[str, int]:
    return {str(p.relative_to(folder)): p.stat().st_size for p in folder.rglob("*")
            if p.is_file()}


@pytest.mark.parametrize("name, argv, code, words", CASES, ids=[c[0] for c in CASES])
def test_an_ordinary_mistake_is_one_line_and_an_exit_code(name, argv, code, words, tmp_path,
                                                         capsys):
    folder = tmp_path / "user"
    folder.mkdir()
    _file(folder, "mine.txt", "the user's")
    arguments = argv(folder)
    capsys.readouterr()
    before = _snapshot(folder)
    assert main(arguments) == code
    error = capsys.readouterr().err.strip()
    assert len(error.splitlines()) == 1, error
    assert error.startswith("tdesign") and "Traceback" not in error
    for word in words:
        assert word in error, (word, error)
    after = _snapshot(folder)
    # nothing of the user's deleted or changed; anything new is inside the output folder
    assert all(after.get(path) == size for path, size in before.items()), (before, after)
    out = arguments[arguments.index("--out") + 1] if "--out" in arguments else None
    for path in set(after) - set(before):
        assert out and str(folder / path).startswith(out), path


def test_a_stray_or_truncated_record_neither_crashes_the_report_nor_the_next_run(tmp_path,
                                                                                 capsys):
    out = _store_with_stray_records(tmp_path)
    kept = json.loads(next(p for p in (out / "cases").glob("*.json")
                           if p.name not in ("0123.json", "notes.json")).read_text())
    assert main(["report", str(out)]) == 0
    study = tmp_path / "study.yaml"
    assert main(["run", str(study), "--out", str(out)]) == 0
    assert "0 computed, 1 reused" in capsys.readouterr().out       # the finished case kept
    assert (out / "cases" / "notes.json").read_text() == '["not a case"]'
    assert kept["status"] == "ok"


def test_store_records_are_as_readable_as_the_tables(tmp_path):
    out = _store_with_stray_records(tmp_path)
    record = next(p for p in (out / "cases").glob("*.json") if p.name not in
                  ("0123.json", "notes.json"))
    assert record.stat().st_mode & 0o777 == (out / "results.csv").stat().st_mode & 0o777
