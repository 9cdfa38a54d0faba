"""Study files, the runner, the results store, the executors (issue 7)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from figures import assert_drawn_figure
from tdesign.analyses import KINDS
from tdesign.cli import main

ROOT = Path(__file__).parents[1]
MODEL = ROOT / "studies" / "models" / "dsm_ttail.yaml"
QUICK_SETTINGS = {"n_speeds": 24, "n_modes": 8, "speed_max_mps": 60.0}


def write_study(directory: Path, analysis: dict, **extra) -> Path:
    study = {"name": extra.pop("name", "test_study"), "model": str(MODEL),
             "analysis": analysis, "settings": extra.pop("settings", QUICK_SETTINGS), **extra}
    path = directory / "study.yaml"
    path.write_text(yaml.safe_dump(study, sort_keys=False))
    return path


ENVELOPE = {"kind": "envelope", "alpha_deg": [0.0, 4.0], "phi_st_deg": [0.0, 6.0, 12.0],
            "geometry": ["initial"], "linearization": ["full"]}


def results(out: Path) -> pd.DataFrame:
    return pd.read_csv(out / "results.csv").drop(columns=["seconds"])


# ---------------------------------------------------------------- the studies of studies/

def coarse_copy(study_path: Path, directory: Path) -> Path:
    """The repository's study with its model path made absolute and its grids thinned."""
    study = yaml.safe_load(study_path.read_text())
    study["model"] = str((study_path.parent / study["model"]).resolve())
    own = study.get("settings", {})
    # the tunnel model's studies to 40 m/s; a full-scale case (the NASA wing flutters at
    # 153 m/s) keeps its own range
    study["settings"] = {**own, "n_speeds": 12, "n_modes": 6,
                         "speed_max_mps": own["speed_max_mps"]
                         if own.get("speed_max_mps", 0.0) > 100.0 else 40.0}
    analysis = study["analysis"]
    for key in ("alpha_deg", "phi_st_deg", "speed_mps"):
        if isinstance(analysis.get(key), list):
            analysis[key] = analysis[key][-2:]
    if analysis.get("kind") == "sweep":
        for parameter in analysis.get("parameters", []):
            parameter["values"] = parameter.get("values", [])[-2:] or None
    if analysis.get("kind") == "calibration":     # a token search and polish
        analysis.update(max_evaluations=2, n_modes=12)
        if analysis.get("global_search"):
            analysis["global_search"].update(generations=1, population=1)
    study["settings"]["mesh_refinement"] = 1.0      # the model file's own lattice
    mesh = (study.get("outputs") or {}).get("convergence_mesh")
    if mesh:                                          # the checks on two coarse lattices
        mesh["refinements"] = [1.0, 2.0]
    if analysis.get("kind") == "sizing":      # one quick driver, the variables as written
        analysis.update(drivers=analysis["drivers"][:1], deformed_drivers=[],
                        max_iterations=8, basis_updates=1, n_speeds=12)
    if analysis.get("kind") == "pareto":      # two points of each front, one chain
        analysis.update(max_iterations=8, basis_updates=1, n_speeds=12, chains=1,
                        repair_rounds=1)
        if analysis.get("required_speeds_mps"):
            analysis["required_speeds_mps"] = analysis["required_speeds_mps"][-2:]
        if analysis.get("actuator_sweep"):
            analysis["actuator_sweep"]["max_nmprad"] = analysis["actuator_sweep"][
                "max_nmprad"][-2:]
    study.setdefault("executor", {})["workers"] = 1
    path = directory / study_path.name
    path.write_text(yaml.safe_dump(study, sort_keys=False))
    return path


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(p.name for p in (ROOT / "studies").glob("*.yaml")))
def test_every_study_of_the_repository_runs(name, tmp_path, capsys):
    path = coarse_copy(ROOT / "studies" / name, tmp_path)
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0, capsys.readouterr().err
    table = pd.read_csv(out / "results.csv")
    # a sizing (or Pareto) run cut down to eight iterations on six modes may end short of
    # its target; nothing fails
    assert len(table) >= 1 and set(table.status) <= {"ok", "no_flutter", "diverged",
                                                     "infeasible", "unmatched"}
    # every case carries the numbers of its kind: the first scalar output is a finite
    # number wherever the case found what it looks for
    kind = KINDS[yaml.safe_load(path.read_text())["analysis"]["kind"]]
    first = table[kind.scalar_outputs[0]]
    found = table.status.isin(["ok", "infeasible", "unmatched"])
    assert found.any() and np.isfinite(pd.to_numeric(first[found], errors="coerce")).all()
    assert pd.read_parquet(out / "results.parquet").shape == table.shape
    assert "<table" in (out / "report.html").read_text()
    assert "| case |" in (out / "report.md").read_text()


# ---------------------------------------------------------------- store, resume, executors

def test_rerun_reuses_every_case_and_a_changed_study_is_refused(tmp_path, capsys):
    path = write_study(tmp_path, ENVELOPE)
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0
    first = results(out)
    stamps = {p.name: p.stat().st_mtime_ns for p in (out / "cases").glob("*.json")}
    assert len(stamps) == 6
    capsys.readouterr()
    assert main(["run", str(path), "--out", str(out)]) == 0
    assert "0 computed, 6 reused" in capsys.readouterr().out
    assert stamps == {p.name: p.stat().st_mtime_ns for p in (out / "cases").glob("*.json")}
    pd.testing.assert_frame_equal(first, results(out))
    changed = write_study(tmp_path, {**ENVELOPE, "alpha_deg": [0.0, 2.0]})
    assert main(["run", str(changed), "--out", str(out)]) == 2
    assert "changed" in capsys.readouterr().err
    # --fresh discards the store's own files and nothing else
    keep = out / "cases" / "notes.txt"
    keep.write_text("mine")
    assert main(["run", str(changed), "--out", str(out), "--fresh"]) == 0
    assert sorted(pd.read_csv(out / "results.csv").alpha_deg.unique()) == [0.0, 2.0]
    assert keep.read_text() == "mine"
    assert len(list((out / "cases").glob("*.json"))) == len(pd.read_csv(out / "results.csv"))


def test_a_cases_folder_tdesign_did_not_write_is_never_used_or_deleted(tmp_path, capsys):
    user = tmp_path / "userdir"
    (user / "cases").mkdir(parents=True)
    (user / "cases" / "important.txt").write_text("do not delete")
    path = write_study(tmp_path, ENVELOPE)
    for extra in ([], ["--fresh"]):
        assert main(["run", str(path), "--out", str(user), *extra]) == 2
        error = capsys.readouterr().err.strip()
        assert "no tdesign manifest" in error and len(error.splitlines()) == 1
    assert (user / "cases" / "important.txt").read_text() == "do not delete"
    assert sorted(p.name for p in user.rglob("*")) == ["cases", "important.txt"]


def test_a_second_run_into_a_folder_being_written_is_refused_naming_the_holder(tmp_path,
                                                                             capsys):
    from tdesign.study.store import ResultsStore

    path = write_study(tmp_path, ENVELOPE)
    out = tmp_path / "out"
    with ResultsStore(out).lock():          # a run in progress (an OS lock, as another
        assert main(["run", str(path), "--out", str(out)]) == 2   # process would hold)
        error = capsys.readouterr().err.strip()
        assert len(error.splitlines()) == 1 and "another tdesign run" in error
        assert f"pid {os.getpid()}" in error
        assert not (out / "cases").exists()
    assert main(["run", str(path), "--out", str(out)]) == 0     # released: it runs


@pytest.mark.slow
def test_a_study_killed_mid_run_resumes_without_recomputing(tmp_path):
    path = write_study(tmp_path, {**ENVELOPE, "phi_st_deg": [0.0, 3.0, 6.0, 9.0, 12.0]})
    out = tmp_path / "killed"
    process = subprocess.Popen([sys.executable, "-m", "tdesign.cli", "run", str(path), "--out",
                                str(out)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 240
    while time.time() < deadline:
        done = list((out / "cases").glob("*.json")) if (out / "cases").exists() else []
        if len(done) >= 3:
            break
        time.sleep(0.05)
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    before = {p.name: (p.stat().st_mtime_ns, p.read_text()) for p in (out / "cases").glob("*.json")}
    assert 3 <= len(before) < 10, "the kill must land mid-run"
    assert main(["run", str(path), "--out", str(out)]) == 0
    after = {p.name: (p.stat().st_mtime_ns, p.read_text()) for p in (out / "cases").glob("*.json")}
    assert len(after) == 10
    assert all(after[name] == before[name] for name in before)     # nothing recomputed
    reference = tmp_path / "uninterrupted"
    assert main(["run", str(path), "--out", str(reference)]) == 0
    pd.testing.assert_frame_equal(results(out), results(reference))


def test_failing_and_numerical_outcomes_are_recorded_and_the_study_carries_on(tmp_path):
    sweep = {"kind": "sweep", "design": "full_factorial",
             "parameters": [{"path": "structure.hinges.rudder.attachments[1]."
                                     "actuator_stiffness_nmprad", "values": [60.0, -5.0]}],
             "alpha_deg": [0.0], "phi_st_deg": [12.0]}
    path = write_study(tmp_path, sweep, settings={**QUICK_SETTINGS, "speed_max_mps": 8.0})
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 3      # a failed case: exit 3
    table = pd.read_csv(out / "results.csv")
    by_value = table.set_index("structure.hinges.rudder.attachments[1]."
                               "actuator_stiffness_nmprad")
    assert by_value.loc[60.0, "status"] == "no_flutter"           # nothing below 8 m/s
    assert by_value.loc[-5.0, "status"] == "error"
    assert "actuator_stiffness_nmprad" in by_value.loc[-5.0, "message"]


@pytest.mark.slow
def test_local_processes_and_a_dask_cluster_give_identical_tables(tmp_path):
    from distributed import LocalCluster

    path = write_study(tmp_path, ENVELOPE)
    local = tmp_path / "local"
    assert main(["run", str(path), "--out", str(local), "--workers", "2"]) == 0
    serial = tmp_path / "serial"
    assert main(["run", str(path), "--out", str(serial), "--workers", "1"]) == 0
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        remote = tmp_path / "dask"
        assert main(["run", str(path), "--out", str(remote), "--scheduler",
                     cluster.scheduler_address]) == 0
    pd.testing.assert_frame_equal(results(local), results(remote))
    pd.testing.assert_frame_equal(results(local), results(serial))


def test_report_rebuilds_from_the_folder(tmp_path, capsys):
    path = write_study(tmp_path, ENVELOPE)
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0
    (out / "report.html").unlink()
    assert main(["report", str(out)]) == 0
    page = (out / "report.html").read_text()
    assert "figures/envelope_curves.png" in page and "<table" in page
    assert_drawn_figure(out / "figures" / "envelope_curves.png")
    assert main(["report", str(tmp_path / "nothing")]) == 2


# ---------------------------------------------------------------- bad input

BAD_STUDIES = {
    "malformed yaml": ("model: [unclosed\n", None),
    "not a mapping": ("- 1\n- 2\n", None),
    "unknown key": ({"analysis": ENVELOPE, "colour": "red"}, "colour"),
    "missing model": ({"model": None, "analysis": ENVELOPE}, "model"),
    "model not found": ({"model": "nowhere.yaml", "analysis": ENVELOPE}, "model"),
    "missing analysis": ({"analysis": None}, "analysis"),
    "unknown kind": ({"analysis": {"kind": "wind_tunnel"}}, "analysis"),
    "wrong type": ({"analysis": {**ENVELOPE, "alpha_deg": ["abc"]}}, "analysis.alpha_deg[0]"),
    "angle out of range": ({"analysis": {**ENVELOPE, "alpha_deg": [95.0]}},
                           "analysis.alpha_deg[0]"),
    "empty grid": ({"analysis": {**ENVELOPE, "phi_st_deg": []}}, "analysis.phi_st_deg"),
    "unknown override path": ({"analysis": ENVELOPE,
                               "overrides": {"structure.units.tail.spar.height_m": 0.01}},
                              "overrides.structure.units.tail.spar.height_m"),
    "override into a value": ({"analysis": ENVELOPE,
                               "overrides": {"structure.units.fin.spar.height_m.x": 1.0}},
                              "overrides"),
    "negative stiffness": ({"analysis": ENVELOPE, "overrides": {
        "structure.hinges.rudder.attachments[1].actuator_stiffness_nmprad": -3.0}},
        "actuator_stiffness_nmprad"),
    "sweep unknown path": ({"analysis": {"kind": "sweep", "parameters": [
        {"path": "structure.units.fin.spar.depth_m", "values": [0.01]}]}},
        "analysis.parameters[0].path"),
    "sweep lhs bounds": ({"analysis": {"kind": "sweep", "design": "latin_hypercube",
                                       "parameters": [{"path": "structure.units.fin.spar."
                                                               "height_m", "min": 0.02,
                                                       "max": 0.01}]}}, "analysis"),
    "sweep without values": ({"analysis": {"kind": "sweep", "parameters": [
        {"path": "structure.units.fin.spar.height_m"}]}}, "analysis"),
    "dask without scheduler": ({"analysis": ENVELOPE, "executor": {"kind": "dask"}},
                               "executor"),
    "zero workers": ({"analysis": ENVELOPE, "executor": {"workers": 0}}, "executor.workers"),
    "unknown deflection": ({"analysis": {"kind": "flutter", "deflections_deg":
                                         {"aileron": 2.0}}}, "analysis.deflections_deg.aileron"),
    "path in the name": ({"name": "../escape", "analysis": ENVELOPE}, "name"),
    "reserved kind": ({"analysis": {"kind": "sizing"}}, "analysis"),
    "speed range": ({"analysis": ENVELOPE, "settings": {"speed_max_mps": 10.0,
                                                        "speed_min_mps": 20.0}}, "settings"),
    "zero modes": ({"analysis": ENVELOPE, "settings": {"n_modes": 0}}, "settings.n_modes"),
    "dense sweep to a negative speed": ({"analysis": ENVELOPE, "settings": {
        "dense_sweep_to_mps": -12.0}}, "settings.dense_sweep_to_mps"),
    "bad geometry word": ({"analysis": {**ENVELOPE, "geometry": ["bent"]}},
                          "analysis.geometry[0]"),
    "unsafe tag": ("name: !!python/object/apply:os.system ['echo hacked']\n", None),
    "symmetry word": ({"analysis": ENVELOPE, "settings": {"symmetry": "both"}},
                      "settings.symmetry"),
    "symmetry with sideslip": ({"analysis": {"kind": "flutter", "beta_deg": 2.0},
                                "settings": {"symmetry": "antisymmetric"}}, "settings.symmetry"),
}


@pytest.mark.parametrize("case", sorted(BAD_STUDIES))
def test_bad_study_input(case, tmp_path, capsys):
    content, field = BAD_STUDIES[case]
    path = tmp_path / "bad_study.yaml"
    if isinstance(content, str):
        path.write_text(content)
    else:
        study = {"name": "bad", "model": str(MODEL), "settings": QUICK_SETTINGS, **content}
        path.write_text(yaml.safe_dump({k: v for k, v in study.items() if v is not None}))
    for command in ("validate", "run"):
        assert main([command, str(path), *(["--out", str(tmp_path / "o")]
                                           if command == "run" else [])]) == 2
        err = capsys.readouterr().err.strip()
        assert err.count("\n") == 0 and "Traceback" not in err
        assert str(path) in err
        if field:
            assert field in err, err
    assert not (tmp_path / "o" / "cases").exists()
    assert len(BAD_STUDIES) >= 20


def test_outputs_stay_inside_the_output_folder(tmp_path):
    path = write_study(tmp_path, ENVELOPE, name="plain.name-1")
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0
    outside = {p for p in tmp_path.rglob("*") if p.is_file()} - {
        p for p in out.rglob("*") if p.is_file()} - {path}
    assert not outside


def test_a_case_record_holds_inputs_outputs_timing_status_and_hashes(tmp_path):
    import json as json_module
    path = write_study(tmp_path, {**ENVELOPE, "alpha_deg": [0.0], "phi_st_deg": [12.0]})
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0
    (record_path,) = (out / "cases").glob("*.json")
    record = json_module.loads(record_path.read_text())
    assert record["inputs"]["parameters"]["phi_st_deg"] == 12.0
    assert record["status"] == "ok" and record["seconds"] > 0
    assert record["outputs"]["flutter_speed_mps"] > 0
    manifest = json_module.loads((out / "manifest.json").read_text())
    assert record["model_hash"] == manifest["model_hash"] and record_path.stem == record["key"]


def test_envelope_report_summarises_the_spread_against_published_figures(tmp_path):
    analysis = {"kind": "envelope", "alpha_deg": [0.0, 4.0, 8.0], "phi_st_deg": [4.0, 8.0, 12.0],
                "layout": "cross", "alpha_ref_deg": 0.0, "phi_st_ref_deg": 4.0,
                "geometry": ["initial"], "linearization": ["full", "classical"]}
    reference = {"source": "paper", "speed_limit_mps": 45.0,
                 "frequency_ranges_hz": {"test": [1.1, 1.2]}}
    path = write_study(tmp_path, analysis, outputs={"reference": reference})
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0
    summary = pd.read_csv(out / "envelope_summary.csv")
    alpha = summary[(summary.varied == "alpha")].set_index("linearization")
    # the classical linearisation cannot see alpha at all; the paper's does
    assert alpha.loc["classical", "spread_mps"] == pytest.approx(0.0, abs=1e-9)
    assert alpha.loc["full", "spread_pct"] > 5.0
    text = (out / "report.md").read_text()
    assert "within the tested 45 m/s" in text and "published: test 1.1-1.2 Hz" in text
    full = alpha.loc["full"]
    assert (f"full linearisation {full.vf_first_mps:.1f} -> {full.vf_last_mps:.1f} m/s, "
            f"spread {full.spread_mps:.1f} m/s") in text
    assert "classical 0.0 m/s (0 %)" in text
    assert ("a nose-up angle of attack lowers the critical speed" in text) == \
        (full.vf_last_mps < full.vf_first_mps)


def test_flutter_frequencies_are_grouped_by_mechanism():
    from tdesign.analyses.envelope_report import frequency_clusters

    found = frequency_clusters(np.array([8.9, 1.2, 1.31, 10.6, 1.17, 8.7]))
    assert found == [(1.17, 1.31, 3), (8.7, 10.6, 3)]
    assert frequency_clusters(np.array([])) == []
    assert frequency_clusters(np.array([2.0, 3.5]), gap=1.5) == [(2.0, 2.0, 1), (3.5, 3.5, 1)]


@pytest.mark.slow
def test_calibration_reaches_its_targets_and_writes_a_model_that_reproduces_them(tmp_path,
                                                                                capsys):
    from test_structure_file import SMALL
    from tdesign.structure.modes import modal_analysis
    from tdesign.io.model_file import load_model

    model_path = tmp_path / "small.yaml"
    model_path.write_text(SMALL)
    base = modal_analysis(load_model(model_path).structure, 6)
    bending = float([f for f, l in zip(base.frequencies_hz, base.labels)
                     if l.description == "bending of fin"][0])
    rotation = float([f for f, l in zip(base.frequencies_hz, base.labels)
                      if l.description == "rotation of rudder"][0])
    targets = [{"symmetry": "antisymmetric", "description": "bending of fin",
                "frequency_hz": 1.3 * bending},
               {"symmetry": "any", "description": "rotation of rudder",
                "frequency_hz": 0.8 * rotation}]
    study = {"name": "calibrate", "model": str(model_path), "analysis": {
        "kind": "calibration", "n_modes": 6, "frequencies": targets,
        "parameters": [{"path": "structure.units.fin.spar.height_m", "min": 0.005, "max": 0.03},
                       {"path": "structure.hinges.rudder.attachments[1]."
                                "actuator_stiffness_nmprad", "min": 1.0, "max": 100.0}]}}
    path = tmp_path / "calibration.yaml"
    path.write_text(yaml.safe_dump(study, sort_keys=False))
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0, capsys.readouterr().err
    calibrated = modal_analysis(load_model(out / "calibrated_model.yaml").structure, 6)
    found: dict = {}
    for f, label in zip(calibrated.frequencies_hz, calibrated.labels):
        found.setdefault(label.description, f)       # the first mode of each kind
    assert found["bending of fin"] == pytest.approx(1.3 * bending, rel=1e-4)
    assert found["rotation of rudder"] == pytest.approx(0.8 * rotation, rel=1e-4)
    table = pd.read_csv(out / "calibration_frequencies.csv")
    assert table.error_pct.abs().max() < 0.01
    assert set(pd.read_csv(out / "results.csv").status) == {"ok"}
    # a target no mode of its description can meet is a result, not a failure: `unmatched`
    targets.append({"symmetry": "any", "description": "torsion of stabilizer",
                    "frequency_hz": 5.0})
    study["analysis"]["max_evaluations"] = 2
    path.write_text(yaml.safe_dump(study, sort_keys=False))
    assert main(["run", str(path), "--out", str(tmp_path / "unmatched")]) == 0
    assert set(pd.read_csv(tmp_path / "unmatched" / "results.csv").status) == {"unmatched"}


@pytest.mark.slow
def test_a_scale_parameter_keeps_the_distribution_and_the_global_search_finds_it(tmp_path,
                                                                                capsys):
    """A `scale` parameter multiplies a group of fields by one factor; differential evolution
    followed by the least-squares polish reaches the target; the factor is reported."""
    from test_structure_file import SMALL
    from tdesign.structure.modes import modal_analysis
    from tdesign.io.model_file import load_model
    from tdesign.io.yaml_io import YamlDocument

    model_path = tmp_path / "small.yaml"
    model_path.write_text(SMALL)

    def bending(path):
        modes = modal_analysis(load_model(path).structure, 6)
        return float([f for f, l in zip(modes.frequencies_hz, modes.labels)
                      if l.description == "bending of fin"][0])

    group = ["structure.units.fin.rigid_sections[*].mass_kg",
             "structure.units.fin.rigid_sections[*].inertia_kgm2[*]"]
    study = {"name": "calibrate_scale", "model": str(model_path), "analysis": {
        "kind": "calibration", "n_modes": 6,
        "frequencies": [{"symmetry": "antisymmetric", "description": "bending of fin",
                         "frequency_hz": 0.85 * bending(model_path)}],
        "parameters": [{"name": "fin_masses", "scale": group, "min": 0.2, "max": 20.0}],
        "global_search": {"generations": 4, "population": 5, "seed": 1}}}
    path = tmp_path / "calibration.yaml"
    path.write_text(yaml.safe_dump(study, sort_keys=False))
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0, capsys.readouterr().err
    assert bending(out / "calibrated_model.yaml") == pytest.approx(
        study["analysis"]["frequencies"][0]["frequency_hz"], rel=1e-4)
    before = YamlDocument(model_path).data["structure"]["units"][0]["rigid_sections"][0]
    after = YamlDocument(out / "calibrated_model.yaml").data["structure"]["units"][0][
        "rigid_sections"][0]
    factors = np.array([after["mass_kg"] / before["mass_kg"]] + [
        a / b for a, b in zip(after["inertia_kgm2"], before["inertia_kgm2"])])
    assert factors == pytest.approx(factors[0], rel=1e-9) and factors[0] > 1.2
    record = next(json.loads(p.read_text()) for p in (out / "cases").glob("*.json"))
    assert record["outputs"]["searched"]["fin_masses"] == pytest.approx(factors[0], rel=1e-9)
    report = (out / "report.md").read_text()
    assert "1 of 1 frequencies within 5 %" in report and "fin_masses" in report
    assert_drawn_figure(out / "figures" / "calibration.png")
    # interrupted at its last evaluation: the re-run replays every evaluation from the log
    log = next((out / "cases").glob("*.evaluations.jsonl"))
    lines = log.read_text().count("\n")
    assert lines > 20
    next(p for p in (out / "cases").glob("*.json")).unlink()
    assert main(["run", str(path), "--out", str(out)]) == 0
    assert log.read_text().count("\n") == lines
    again = next(json.loads(p.read_text()) for p in (out / "cases").glob("*.json"))
    assert again["outputs"]["searched"] == record["outputs"]["searched"]
    # a factor's range must hold 1 (where it starts), and a parameter is a path or a scale
    for change in ({"min": 2.0}, {"path": "structure.units.fin.spar.height_m"}):
        study["analysis"]["parameters"] = [{"name": "fin_masses", "scale": group, "min": 0.2,
                                            "max": 20.0, **change}]
        path.write_text(yaml.safe_dump(study, sort_keys=False))
        assert main(["validate", str(path)]) == 2
        assert "analysis.parameters[0]" in capsys.readouterr().err


def test_the_guided_stage_moves_each_frequency_by_the_parameter_named_for_it(tmp_path,
                                                                          capsys):
    """Each target scales the parameter that mainly sets it: the fin bending the fin spar's
    height (f ~ h^1.5 with the rigid masses fixed), the rudder rotation its actuator (f ~
    k^0.5); without any least-squares step the stage alone lands within 1 %."""
    from test_structure_file import SMALL
    from tdesign.structure.modes import modal_analysis
    from tdesign.io.model_file import load_model

    model_path = tmp_path / "small.yaml"
    model_path.write_text(SMALL)

    def first(path):
        modes = modal_analysis(load_model(path).structure, 6)
        found: dict = {}
        for f, label in zip(modes.frequencies_hz, modes.labels):
            found.setdefault(label.description, float(f))
        return found

    base = first(model_path)
    targets = [{"symmetry": "antisymmetric", "description": "bending of fin",
                "frequency_hz": 1.3 * base["bending of fin"], "tuned_by": "height",
                "tuned_power": 1.5},
               {"symmetry": "any", "description": "rotation of rudder",
                "frequency_hz": 0.8 * base["rotation of rudder"], "tuned_by": "actuator"}]
    study = {"name": "calibrate_guided", "model": str(model_path), "analysis": {
        "kind": "calibration", "n_modes": 6, "frequencies": targets, "max_evaluations": 1,
        "guided_steps": 12, "guided_damping": 0.8,
        "parameters": [{"name": "height", "path": "structure.units.fin.spar.height_m",
                        "min": 0.005, "max": 0.03},
                       {"name": "actuator", "path": "structure.hinges.rudder.attachments[1]."
                                                    "actuator_stiffness_nmprad",
                        "min": 1.0, "max": 100.0}]}}
    path = tmp_path / "calibration.yaml"
    path.write_text(yaml.safe_dump(study, sort_keys=False))
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0, capsys.readouterr().err
    after = first(out / "calibrated_model.yaml")
    assert after["bending of fin"] == pytest.approx(targets[0]["frequency_hz"], rel=0.01)
    assert after["rotation of rudder"] == pytest.approx(targets[1]["frequency_hz"], rel=0.01)
    assert after["bending of fin"] != pytest.approx(base["bending of fin"], rel=0.1)
    targets[0]["tuned_by"] = "thickness"
    path.write_text(yaml.safe_dump(study, sort_keys=False))
    assert main(["validate", str(path)]) == 2
    assert "frequencies[0].tuned_by: no parameter named 'thickness'" in capsys.readouterr().err


def test_modes_the_published_spectrum_does_not_list_are_found_and_counted(tmp_path):
    """`complete`: the targets list every mode of their symmetry up to the highest; a mode
    no target took below it is reported and adds log(top / f) to the residual."""
    from test_structure_file import SMALL
    from tdesign.structure.modes import modal_analysis
    from tdesign.design.calibration import FrequencyTarget, matched_modes
    from tdesign.io.model_file import load_model

    model_path = tmp_path / "small.yaml"
    model_path.write_text(SMALL)
    modes = modal_analysis(load_model(model_path).structure, 6)
    antisymmetric = [float(f) for f, l in zip(modes.frequencies_hz, modes.labels)
                     if l.symmetry == "antisymmetric"]
    second_bending = [float(f) for f, l in zip(modes.frequencies_hz, modes.labels)
                      if l.description == "bending of fin"][1]
    target = FrequencyTarget("antisymmetric", "bending of fin", second_bending)
    extras: list = []
    pairs = matched_modes(load_model(model_path).structure, [target], 6, extras)
    assert pairs[0][1] == pytest.approx(second_bending, rel=1e-12)
    below = [f for f in antisymmetric if f < second_bending]
    assert len(below) == 2                      # first bending and torsion of the fin
    assert extras == [("symmetric", 0.0, []), ("antisymmetric", second_bending,
                                                pytest.approx(below, rel=1e-12))]


def overall_scale(units=("fin", "rudder", "stabilizer", "elevator")) -> list[str]:
    """Every stiffness and mass of the reference model: the materials, the rigid sections,
    the balance masses and the actuator springs."""
    material = "structure.materials.aluminium"
    paths = [f"{material}.youngs_modulus_pa", f"{material}.shear_modulus_pa",
             f"{material}.density_kgpm3",
             "structure.hinges.rudder.attachments[1].actuator_stiffness_nmprad",
             "structure.hinges.elevator.attachments[2].actuator_stiffness_nmprad",
             "structure.units.rudder.balance_masses[*].mass_kg",
             "structure.units.elevator.balance_masses[*].mass_kg"]
    for unit in units:
        paths += [f"structure.units.{unit}.rigid_sections[*].mass_kg",
                  f"structure.units.{unit}.rigid_sections[*].inertia_kgm2[*]"]
    return paths


@pytest.mark.slow
def test_the_static_target_sets_the_overall_scale_that_frequencies_cannot_see(tmp_path,
                                                                             capsys):
    """Multiplying every stiffness and mass by one factor leaves the frequencies as they
    are and divides the static deflection by it: `fit_by` finds that factor after the
    frequency fit; a group that is not an overall scale is refused."""
    from tdesign.structure.modes import modal_analysis
    from tdesign.io.model_file import load_model

    def spectrum(path):
        modes = modal_analysis(load_model(path).structure, 8)
        return {l.description + l.symmetry: f for f, l in zip(modes.frequencies_hz[::-1],
                                                              modes.labels[::-1])}

    before = spectrum(MODEL)
    rotation = before["rotation of rudderantisymmetric"]
    study = {"name": "calibrate_static", "model": str(MODEL), "analysis": {
        "kind": "calibration", "n_modes": 8, "max_evaluations": 20,
        "frequencies": [{"symmetry": "antisymmetric", "description": "rotation of rudder",
                         "frequency_hz": float(0.9 * rotation)}],
        "parameters": [{"path": "structure.hinges.rudder.attachments[1]."
                                "actuator_stiffness_nmprad", "min": 5.0, "max": 200.0},
                       {"name": "overall", "scale": overall_scale(), "min": 0.2, "max": 5.0}],
        "static": {"speed_mps": 25.5, "phi_st_deg": 12.0, "surface": "stabilizer_right",
                   "component": "dy_m", "target_m": 0.08, "method": "modal",
                   "fit_by": "overall"}},
        "settings": {"n_modes": 12}}
    path = tmp_path / "calibration.yaml"
    path.write_text(yaml.safe_dump(study, sort_keys=False))
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0, capsys.readouterr().err
    record = next(json.loads(p.read_text()) for p in (out / "cases").glob("*.json"))
    assert record["outputs"]["static"]["computed_m"] == pytest.approx(0.08, rel=2e-3)
    factor = record["outputs"]["searched"]["overall"]
    assert 0.5 < factor < 0.9          # the model deflects 57 mm: softer and lighter
    after = spectrum(out / "calibrated_model.yaml")
    assert after["rotation of rudderantisymmetric"] == pytest.approx(0.9 * rotation,
                                                                     rel=1e-4)
    assert after["bending of finantisymmetric"] == pytest.approx(
        before["bending of finantisymmetric"], rel=1e-5)   # moved only by the rudder
    capsys.readouterr()
    assert main(["static", str(out / "calibrated_model.yaml"), "--phi-st-deg", "12",
                 "--speed", "25.5", "--modes", "12", "--json"]) == 0
    tips = json.loads(capsys.readouterr().out)["tip_displacements"]
    assert [t["dy_m"] for t in tips if t["surface"] == "stabilizer_right"][0] == \
        pytest.approx(0.08, rel=2e-3)
    assert "static tip displacement 80.0 mm against 80.0 mm" in (out / "report.md").read_text()
    # leaving out the stabilizer's masses makes it no overall scale
    study["analysis"]["parameters"][1]["scale"] = overall_scale(("fin", "rudder", "elevator"))
    path.write_text(yaml.safe_dump(study, sort_keys=False))
    assert main(["validate", str(path)]) == 2
    assert "analysis.static.fit_by" in capsys.readouterr().err


def test_parameter_paths_select_by_name_position_and_every_entry():
    from tdesign.io.overrides import OverrideError, apply_overrides, read_value
    data = yaml.safe_load(MODEL.read_text())
    changed = apply_overrides(data, {
        "structure.units.fin.rigid_sections[*].mass_kg": 0.5,
        "structure.units.stabilizer.rigid_sections[*].inertia_kgm2[2]": 0.01,
        "structure.hinges.rudder.attachments[1].actuator_stiffness_nmprad": 77.0})
    fin = [u for u in changed["structure"]["units"] if u["name"] == "fin"][0]
    assert {r["mass_kg"] for r in fin["rigid_sections"]} == {0.5}
    stabilizer = [u for u in changed["structure"]["units"] if u["name"] == "stabilizer"][0]
    assert {r["inertia_kgm2"][2] for r in stabilizer["rigid_sections"]} == {0.01}
    assert read_value(changed, "structure.hinges.rudder.attachments[1]."
                               "actuator_stiffness_nmprad") == 77.0
    assert read_value(data, "structure.units.fin.rigid_sections[*].mass_kg") != 0.5  # a copy
    with pytest.raises(OverrideError, match="no entry named 'tail'"):
        apply_overrides(data, {"structure.units.tail.spar.height_m": 0.01})
    with pytest.raises(OverrideError, match="group of fields"):
        apply_overrides(data, {"structure.units.fin.spar": 0.01})


@pytest.mark.slow
def test_a_calibration_target_can_be_measured_on_another_configuration(tmp_path, capsys):
    """Table 3's first row is measured with the elevator hinge free: a target with a
    `configuration` is matched on the spectrum of the model so changed, the others on the
    model itself."""
    from test_structure_file import SMALL
    from tdesign.structure.modes import modal_analysis
    from tdesign.io.model_file import load_model, model_from_data
    from tdesign.io.overrides import apply_overrides

    free = {"structure.hinges.rudder.attachments[1].actuator_stiffness_nmprad": 0.0}
    model_path = tmp_path / "small.yaml"
    model_path.write_text(SMALL)

    def first(path_or_data, description):
        structure = (load_model(path_or_data).structure if isinstance(path_or_data, Path)
                     else model_from_data(path_or_data, "x").structure)
        modes = modal_analysis(structure, 6)
        return float([f for f, l in zip(modes.frequencies_hz, modes.labels)
                      if l.description == description][0])

    from tdesign.io.yaml_io import YamlDocument

    data = YamlDocument(model_path).data
    free_bending = first(apply_overrides(data, free), "bending of fin")
    study = {"name": "calibrate_free", "model": str(model_path), "analysis": {
        "kind": "calibration", "n_modes": 6,
        "frequencies": [{"symmetry": "antisymmetric", "description": "bending of fin",
                         "frequency_hz": 1.2 * free_bending, "configuration": free}],
        "parameters": [{"path": "structure.units.fin.spar.height_m", "min": 0.005,
                        "max": 0.03}]}}
    path = tmp_path / "calibration.yaml"
    path.write_text(yaml.safe_dump(study, sort_keys=False))
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0, capsys.readouterr().err
    calibrated = YamlDocument(out / "calibrated_model.yaml").data
    assert first(apply_overrides(calibrated, free), "bending of fin") == pytest.approx(
        1.2 * free_bending, rel=1e-4)
    with_actuator = first(out / "calibrated_model.yaml", "bending of fin")
    assert with_actuator != pytest.approx(1.2 * free_bending, rel=1e-4)
    # a configuration path is checked like any other
    study["analysis"]["frequencies"][0]["configuration"] = {"structure.units.nose.mass": 1.0}
    path.write_text(yaml.safe_dump(study, sort_keys=False))
    assert main(["validate", str(path)]) == 2
    assert "analysis.frequencies[0].configuration" in capsys.readouterr().err


def test_control_twist_and_control_rotation_are_told_apart():
    """Table 3: elevator torsion between its attachments vs rotation on its actuator."""
    from tdesign.structure.modes import modal_analysis
    from tdesign.io.model_file import load_model

    modes = modal_analysis(load_model(MODEL).structure, 40)
    descriptions = {label.description for label in modes.labels}
    assert {"rotation of elevator", "torsion of elevator"} <= descriptions
    for i, label in enumerate(modes.labels):     # the label is the largest energy share
        shares = {d: modes.share(d)[i] for d in modes.energy_shares}
        assert max(shares, key=shares.get) == label.description
        assert sum(shares.values()) == pytest.approx(1.0)


@pytest.mark.parametrize("margin", [None, 0.1])
def test_a_description_must_lead_by_the_margin_to_cost_nothing(tmp_path, monkeypatch, margin):
    """A mode labelled as the target wants still costs runner-up share - own share + margin
    while its lead is below the margin, so a calibration does not stop where two
    descriptions tie (the label would flip under the smallest change).  With a margin of 0.1
    the small model's fin torsion (lead 0.06 over fin bending) pays."""
    from test_structure_file import SMALL
    from tdesign.structure.modes import modal_analysis
    from tdesign.design import calibration
    from tdesign.io.model_file import load_model

    if margin is not None:
        monkeypatch.setattr(calibration, "LABEL_MARGIN", margin)
    margin = calibration.LABEL_MARGIN
    model_path = tmp_path / "small.yaml"
    model_path.write_text(SMALL)
    modes = modal_analysis(load_model(model_path).structure, 6)
    paid = []
    for j, label in enumerate(modes.labels):
        shares = sorted((float(modes.share(d)[j]) for d in modes.energy_shares), reverse=True)
        target = calibration.FrequencyTarget(label.symmetry, label.description,
                                             float(modes.frequencies_hz[j]))
        (_, frequency, description, mismatch), = calibration.match_modes(modes, [target])
        assert frequency == pytest.approx(modes.frequencies_hz[j]) and description == \
            label.description
        assert mismatch == pytest.approx(max(margin - (shares[0] - shares[1]), 0.0),
                                         abs=1e-12)
        paid.append(mismatch > 0)
    assert any(paid) == (margin > 0.061)


def test_sizing_refuses_a_flutter_symmetry(tmp_path, capsys):
    """Sizing and Pareto studies search flutter of all modes: a symmetry setting would be
    silently ignored, so it is refused."""
    from tdesign.io.yaml_io import YamlDocument

    study = YamlDocument(ROOT / "studies" / "dsm_sizing_representative.yaml").data
    study["model"] = str(ROOT / "studies" / "models" / "dsm_ttail.yaml")
    study["settings"] = {**study.get("settings", {}), "symmetry": "antisymmetric"}
    path = tmp_path / "sizing.yaml"
    path.write_text(yaml.safe_dump(study, sort_keys=False))
    assert main(["validate", str(path)]) == 2
    error = capsys.readouterr().err
    assert "settings.symmetry" in error and "expected `all`" in error


def test_envelope_comparison_reports_the_deformed_geometry_change():
    from tdesign.analyses.envelope_report import envelope_comparison, envelope_summary

    rows = []
    for alpha, initial, deformed in ((-4.0, 20.0, 22.0), (0.0, 18.0, 18.0), (4.0, 16.0, 12.0)):
        for geometry, speed in (("initial", initial), ("deformed", deformed)):
            rows.append({"alpha_deg": alpha, "phi_st_deg": 0.0, "linearization": "full",
                         "geometry": geometry, "flutter_speed_mps": speed,
                         "flutter_frequency_hz": 1.2})
    table = pd.DataFrame(rows)
    lines = envelope_comparison(envelope_summary(table), table)
    assert lines[0].startswith("angle of attack -4 to 4 deg") and "20.0 -> 16.0 m/s" in lines[0]
    assert "lowers the critical speed" in lines[0]
    # +10 %, 0 %, -25 %: mean -5 %
    assert lines[-1] == ("deformed against initial geometry (full linearisation, 3 points): "
                         "critical speed -5.0 % on average, from -25.0 % (alpha 4, phi_st 0 "
                         "deg) to +10.0 % (alpha -4, phi_st 0 deg)")


def test_modal_convergence_check_reruns_the_critical_case_on_more_modes(tmp_path, capsys):
    """outputs.convergence_modes: the lowest-speed case again on more modes, as a stored case
    (a second run reuses it); its speed is what flutter_analysis gives on that basis."""
    import math

    from tdesign.aero.flight import condition_from_degrees
    from tdesign.aeroelastic.analysis import FlutterSettings, flutter_analysis
    from tdesign.io.model_file import load_model

    analysis = {"kind": "envelope", "alpha_deg": [0.0, 10.0], "phi_st_deg": [0.0],
                "layout": "grid", "geometry": ["initial"], "linearization": ["full"]}
    settings = {**QUICK_SETTINGS, "n_modes": 8}
    path = write_study(tmp_path, analysis, settings=settings,
                       outputs={"convergence_modes": 14})
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0
    check = pd.read_csv(out / "modal_convergence.csv").iloc[0]
    table = pd.read_csv(out / "results.csv")
    assert check.flutter_speed_mps == pytest.approx(table.flutter_speed_mps.min(), rel=1e-12)
    model = load_model(MODEL).aeroelastic().with_setting(math.radians(check.phi_st_deg))
    direct = flutter_analysis(model, condition_from_degrees(check.alpha_deg), FlutterSettings(
        speed_max=settings.get("speed_max_mps", 60.0), n_speeds=settings.get("n_speeds", 60),
        n_modes=14))
    # same search; the case runs with single-threaded BLAS, this call need not
    assert check.check_speed_mps == pytest.approx(direct.flutter_speed, rel=1e-6)
    assert check.change_pct == pytest.approx(
        100 * (check.check_speed_mps / check.flutter_speed_mps - 1), rel=1e-12)
    assert abs(check.change_pct) > 0.1          # 8 modes are not converged here
    assert "modal convergence, case" in (out / "report.md").read_text()
    capsys.readouterr()
    assert main(["run", str(path), "--out", str(out)]) == 0
    assert "case " not in capsys.readouterr().err          # nothing recomputed
    path = write_study(tmp_path, analysis, settings=settings, outputs={"convergence_modes": 8})
    assert main(["validate", str(path)]) == 2
    assert "outputs.convergence_modes: expected more modes" in capsys.readouterr().err
    path = write_study(tmp_path, {"kind": "modes"}, settings=settings,
                       outputs={"convergence_modes": 14})
    assert main(["validate", str(path)]) == 2
    assert "no flutter case to check" in capsys.readouterr().err


def test_richardson_estimate_recovers_a_known_limit_and_order():
    from tdesign.analyses.convergence import richardson

    for order in (1.0, 2.0, 1.5):
        refinements = (1.0, 2.0, 3.0, 4.0)
        values = [10.0 + 3.0 / r**order for r in refinements]
        limit, observed = richardson(refinements, values)
        assert limit == pytest.approx(10.0, rel=1e-10)
        assert observed == pytest.approx(order, rel=1e-8)
    # oscillating changes: no asymptotic range, no estimate
    assert richardson((1, 2, 3), (10.0, 11.0, 10.5)) == (None, None)


def test_progress_counts_work_not_cases_and_is_a_bar_only_on_a_terminal():
    """Two cases, one nine times the other's work: after the light one the log line says 10 %
    of the work, not half of the cases; a terminal gets a tqdm bar (with a case's report from
    inside on its status), a log one line per finished case and no bar."""
    import io

    from tdesign.study.cases import case_work
    from tdesign.study.progress import Progress

    log = io.StringIO()
    progress = Progress(10.0, stream=log, bar=False)
    progress.done({"index": 0, "status": "ok"}, 1.0)
    progress.inner("design 3, 11.2 kg")           # nothing in a log
    assert "[ 10.0 % of the work] case 0 (1 done): ok" in log.getvalue()
    progress.add(5.0)
    progress.done({"index": 1, "status": "ok"}, 9.0)
    assert "[ 66.7 % of the work] case 1 (2 done)" in log.getvalue()
    assert len(log.getvalue().splitlines()) == 2
    terminal = io.StringIO()
    bar = Progress(4.0, stream=terminal, bar=True)
    bar.inner("slsqp initial: design 3")
    bar.done({"index": 0, "status": "ok"}, 1.0)
    bar.close()
    assert "1/4 work" in terminal.getvalue() and "case 0: ok" in terminal.getvalue()
    # the weights: a refined lattice and a deformed sweep cost more than a flutter case
    settings = {"mesh_refinement": 2.0}
    flutter = {"kind": "flutter", "parameters": {"geometry": "initial"}, "settings": settings}
    deformed = {**flutter, "parameters": {"geometry": "deformed"}}
    assert case_work(flutter) == 4.0 and case_work(deformed) == 64.0


def test_local_workers_report_from_inside_their_cases(tmp_path):
    """A sizing run in a local worker process reports its designs to the parent through a
    queue (the progress bar's status), as one in the tdesign process does directly."""
    from tdesign.study.cases import case_payload
    from tdesign.study.executors import run_cases
    from tdesign.study.study_file import load_study

    source = ROOT / "studies" / "dsm_sizing_representative.yaml"
    study_data = yaml.safe_load(source.read_text())
    study_data["model"] = str(source.parent / study_data["model"])
    analysis = study_data["analysis"]
    analysis.update(drivers=["slsqp"], deformed_drivers=[], max_iterations=2,
                    basis_updates=0, alpha_deg=[4.0], phi_st_deg=[6.0])
    study_data.pop("outputs", None)
    study_data["settings"] = {**study_data.get("settings", {}), "n_modes": 6}
    path = tmp_path / "sizing.yaml"
    path.write_text(yaml.safe_dump(study_data))
    study = load_study(path)
    from tdesign.analyses import kind

    cases = kind("sizing").cases(study)
    heard, records = [], []
    run_cases([case_payload(study, c) for c in cases], 2, None, records.append,
              inner=heard.append)
    assert len(records) == 1 and records[0]["status"] in ("ok", "infeasible")
    assert heard and all(text.startswith("case 0: slsqp initial: design ") for text in heard)
    assert len(heard) == len(records[0]["outputs"]["history"])


@pytest.mark.parametrize("workers", [1, 2])
def test_the_costliest_ready_case_starts_first_and_follow_ups_run_with_the_rest(tmp_path,
                                                                               workers):
    """Of the cases ready, the one heading the costliest chain starts first (in this
    process the order is exact): a (1) with c (10) waiting for it goes before b (5), where
    the cost alone would start b; a case that waits for another starts when that one is
    done; the payloads a finished case asks for (``follow``) run in the same call, once
    each, before it returns, and ahead of the cases not started yet however cheap they are
    (d, 0.5, right after a).  By cost alone the order would be b, a, c, d."""
    from tdesign.analyses import kind
    from tdesign.study.cases import case_payload
    from tdesign.study.executors import run_cases
    from tdesign.study.study_file import load_study

    study = load_study(write_study(tmp_path, {"kind": "modes", "count": 3}))
    base = case_payload(study, kind("modes").cases(study)[0])
    cost = {"a": 1.0, "b": 5.0, "c": 10.0, "d": 0.5}
    payloads = {name: {**base, "key": name} for name in cost}
    order = []
    run_cases([payloads[n] for n in "abc"], workers, None, lambda r: order.append(r["key"]),
              after={"c": "a"}, work=lambda p: cost[p["key"]],
              follow=lambda r: [payloads["d"]] if r["key"] in ("a", "b") else [])
    assert sorted(order) == ["a", "b", "c", "d"]        # d asked for twice, run once
    if workers == 1:
        assert order == ["a", "d", "c", "b"]
    assert order.index("c") > order.index("a")


def test_a_run_killed_outright_leaves_no_worker_behind(tmp_path):
    """SIGKILL gives a run no chance to stop its pool: its local workers and the reports'
    manager notice their parent is gone and end, rather than wait on their pipes for ever."""
    import psutil

    path = write_study(tmp_path, {**ENVELOPE, "phi_st_deg": [0.0, 3.0, 6.0, 9.0, 12.0]},
                       executor={"workers": 2})
    out = tmp_path / "killed"
    process = subprocess.Popen([sys.executable, "-m", "tdesign.cli", "run", str(path), "--out",
                                str(out)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 240
    while time.time() < deadline:
        if (out / "cases").exists() and any((out / "cases").glob("*.json")):
            break
        time.sleep(0.05)
    helpers = psutil.Process(process.pid).children(recursive=True)
    assert len(helpers) >= 2          # two workers (and the manager, the resource tracker)
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    _, alive = psutil.wait_procs(helpers, timeout=20)
    assert not alive, [p.cmdline()[-1][:60] for p in alive]
