"""NASTRAN's own compressible flutter test case (issue 29): the NASA 15-degree swept-wing stick
model (NASA TN D-1824 Model D; MSC pt145, COSMIC D10-02), built as a tdesign model from the
decks' figures, against the modes and the M 0.45 flutter both NASTRANs publish, and swept in
Mach at the case's density (compressible theory: the flutter frequency falls with Mach)."""

from __future__ import annotations

from dataclasses import replace

import pandas as pd
import pytest

from tdesign.aero.flight import condition_from_degrees
from tdesign.aeroelastic.analysis import FlutterSettings, flutter_analysis
from tdesign.cli import main
from tdesign.io.model_file import load_model
from tdesign.structure.assembly import assemble
from tdesign.structure.modes import modal_analysis

WING = "studies/models/nasa_15deg_swept_wing.yaml"
STUDY = "studies/nasa_15deg_flutter.yaml"
DENSITY = 1.1833          # kg/m^3: the decks' density ratio 0.967 of RHOREF 1.145e-7 lbf s^2/in^4
MODES_HZ = (39.961, 236.414, 250.442, 701.40)    # both NASTRAN versions' output
PUBLISHED = {"MSC, KE": (152.5, 140.1), "COSMIC, PK": (153.0, 139.7)}   # m/s, Hz at M 0.45


@pytest.fixture(scope="module")
def wing():
    return load_model(WING).aeroelastic()


def _flutter(model, mach: float):
    settings = FlutterSettings(n_modes=3, damping=0.0, density=DENSITY, speed_max=250.0,
                               n_speeds=50, linearization="classical", aerodynamics="unsteady")
    settings = replace(settings, unsteady=replace(settings.unsteady, mach=mach))
    return flutter_analysis(model, condition_from_degrees(0.0, mach=mach), settings)


def test_the_modes_are_nastrans_within_half_a_per_cent(wing):
    """Ten consistent-mass beam elements, as the decks' CBARs (measured: 39.9615 / 236.413 /
    250.442 / 701.401 Hz, the decks' to 1e-5)."""
    modes = modal_analysis(assemble(wing.structure), 4)
    frequencies = modes.omega / (2 * 3.141592653589793)
    for found, published in zip(frequencies, MODES_HZ):
        assert found == pytest.approx(published, rel=0.005)
    assert [label.description for label in modes.labels[:3]] == [
        "bending of wing", "torsion of wing", "bending of wing"]


def test_the_mach_045_flutter_is_nastrans_within_one_and_a_half_per_cent(wing):
    """Doublet lattice at M 0.45 with the p-k method (measured 153.1 m/s at 139.1 Hz: +0.4 /
    +0.1 % in speed, -0.7 / -0.4 % in frequency against MSC / COSMIC); the RFA state space the
    same to 0.1 %."""
    result = _flutter(wing, 0.45)
    assert result.stability.kind == "flutter" and "torsion" in result.critical_mode
    for speed, frequency in PUBLISHED.values():
        assert result.flutter_speed == pytest.approx(speed, rel=0.015)
        assert result.flutter_frequency_hz == pytest.approx(frequency, rel=0.015)
    assert result.extra["rfa_flutter_speed_mps"] == pytest.approx(result.flutter_speed,
                                                                  rel=0.002)
    assert result.extra["table_extensions"] == 0


def test_the_flutter_frequency_falls_with_mach(wing):
    """M 0 ... 0.9 at the case's density: 150.8, 145.7, 139.1, 129.1, 108.5, 92.3 Hz at M 0,
    0.3, 0.45, 0.6, 0.8, 0.9 (measured), monotone as compressible theory demands; the speed
    changes far less (151.7 ... 153.1 ... 140.6 m/s)."""
    frequencies, speeds = [], []
    for mach in (0.0, 0.3, 0.45, 0.6, 0.8, 0.9):
        result = _flutter(wing, mach)
        frequencies.append(result.flutter_frequency_hz)
        speeds.append(result.flutter_speed)
    assert all(a > b for a, b in zip(frequencies, frequencies[1:]))
    assert frequencies[-1] < 0.7 * frequencies[0]
    assert max(speeds) / min(speeds) < 1.15


def test_the_study_file_runs_the_nastran_point(tmp_path, capsys):
    """``tdesign run studies/nasa_15deg_flutter.yaml``: the same point through the study path
    (its Mach from ``settings.unsteady.mach``, in the vortex and the doublet lattice alike)."""
    assert main(["run", STUDY, "--out", str(tmp_path / "out")]) == 0
    capsys.readouterr()
    row = pd.read_csv(tmp_path / "out" / "results.csv").iloc[0]
    assert row.status == "ok"
    assert row.flutter_speed_mps == pytest.approx(153.0, rel=0.015)
    assert row.flutter_frequency_hz == pytest.approx(139.7, rel=0.015)
