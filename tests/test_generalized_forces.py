"""Coupling and the linearised generalized forces (eq. 11-12, 16) -- issue 4 verification."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from derivatives import central
from tdesign.aero.flight import FlightCondition
from tdesign.aero.steady import aerodynamic_system, velocities_at_segments
from tdesign.aero.lattice import build_lattice
from tdesign.coupling.generalized import linearisation_base, physical_aero_matrices
from tdesign.coupling.model import AeroelasticModel
from tdesign.geometry.rotation import rotation_vector_matrix
from tdesign.structure.assembly import assemble
from tdesign.structure.modes import modal_analysis
from tdesign.io.model_file import load_model

ROOT = Path(__file__).parents[1]

WING = """
name: spar_wing
surfaces:
  - name: wing
    sections:
      - {leading_edge_m: [0, 0, 0], chord_m: 0.5}
      - {leading_edge_m: [-0.2, 0.05, 2.0], chord_m: 0.3}
    panels: {chordwise: 4, spanwise: 10, spanwise_spacing: uniform}
    controls: [{name: aileron, hinge_chord_fraction: 0.75, span_start: 0.5, span_end: 0.9}]
structure:
  materials:
    al: {youngs_modulus_pa: 7.0e10, shear_modulus_pa: 2.7e10, density_kgpm3: 2700}
  root: {unit: wing, node: 0}
  units:
    - name: wing
      surface: wing
      root_m: [-0.175, 0, 0]
      tip_m: [-0.305, 0.05, 2.0]
      elements: 10
      spar: {width_m: 0.06, height_m: 0.008, material: al}
      rigid_sections:
        - {node: 5, mass_kg: 0.4, cg_offset_m: [-0.05, 0, 0], inertia_kgm2: [1e-3, 2e-3, 2e-3]}
        - {node: 10, mass_kg: 0.2, cg_offset_m: [-0.05, 0, 0], inertia_kgm2: [1e-3, 1e-3, 1e-3]}
    - name: aileron
      surface: wing
      root_m: [-0.3875, 0.025, 1.0]
      tip_m: [-0.4165, 0.045, 1.8]
      elements: 4
      spar: {width_m: 0.02, height_m: 0.006, material: al}
  hinges:
    - control: aileron
      parent: wing
      attachments:
        - {node: 0, parent_node: 5}
        - {node: 2, parent_node: 7, actuator_stiffness_nmprad: 20}
        - {node: 4, parent_node: 9}
"""


def _model(path) -> AeroelasticModel:
    loaded = load_model(path)
    return AeroelasticModel(loaded.spec.name, loaded.geometry, loaded.structure,
                            loaded.core_fraction)


@pytest.fixture(scope="module")
def wing(tmp_path_factory):
    path = tmp_path_factory.mktemp("wing") / "wing.yaml"
    path.write_text(WING)
    model = _model(path)
    assembly = assemble(model.structure)
    return model, assembly, modal_analysis(assembly, 6)


@pytest.fixture(scope="module")
def ttail():
    model = _model(ROOT / "studies" / "models" / "dsm_ttail.yaml").with_setting(
        math.radians(6.0))
    assembly = assemble(model.structure)
    return model, assembly, modal_analysis(assembly, 8)


def _frozen_generalized_force(matrices, normals, vectors, freestream, shapes_at_r,
                              surface_velocity=None, collocation_velocity=None):
    """Lagrangian steady generalized force with the influence coefficients held fixed.

    Independent of the eq. 12 code: solve A G = B on the base matrix with the given normals,
    add the frozen induced velocity at the base filament centres, Zhukovsky on given vectors.
    """
    state = matrices.state
    lattice = state.lattice
    system = aerodynamic_system(lattice)
    rhs = -normals @ freestream
    if collocation_velocity is not None:
        rhs = rhs + np.einsum("nk,nk->n", normals, collocation_velocity)
    ring_gamma = system.solve(rhs)
    gamma = lattice.segment_map @ ring_gamma
    local = freestream + velocities_at_segments(lattice, ring_gamma)
    if surface_velocity is not None:
        local = local - surface_velocity
    forces = np.cross(local, vectors) * gamma[:, None]
    return np.einsum("skn,sk->n", shapes_at_r, forces)


def _at_points(links_matrix, shapes):
    n_points = links_matrix.shape[0] // 3
    return (links_matrix @ shapes).reshape(n_points, 3, -1)


def _rotate_each(vectors, rotations):
    return np.einsum("pij,pj->pi", np.array([rotation_vector_matrix(r) for r in rotations]),
                     vectors)


@pytest.mark.parametrize("case", ["wing", "ttail"])
def test_cq_columns_are_the_derivative_of_the_frozen_steady_forces(case, request):
    model, assembly, modes = request.getfixturevalue(case)
    condition = FlightCondition(1.0, 1.0, math.radians(5.0), math.radians(2.0))
    matrices = physical_aero_matrices(model, condition, "full", assembly)
    generalized = matrices.project(modes.shapes)
    lattice = matrices.state.lattice
    n_dof = assembly.mass.shape[0]
    coupling = matrices.coupling
    shapes_at_r = _at_points(coupling.segments.displacement_matrix(n_dof), modes.shapes)
    phi_p = _at_points(coupling.collocation.rotation_matrix(n_dof), modes.shapes)
    phi_r = _at_points(coupling.segments.rotation_matrix(n_dof), modes.shapes)
    epsilon = 1e-5
    for m in range(modes.shapes.shape[1]):
        values = []
        for sign in (1.0, -1.0):
            normals = _rotate_each(lattice.normals, sign * epsilon * phi_p[:, :, m])
            vectors = _rotate_each(lattice.segment_vectors, sign * epsilon * phi_r[:, :, m])
            values.append(_frozen_generalized_force(matrices, normals, vectors,
                                                    condition.freestream, shapes_at_r))
        difference = (values[0] - values[1]) / (2 * epsilon)
        scale = np.abs(generalized.Cq).max()
        np.testing.assert_allclose(generalized.Cq[:, m], difference, rtol=0, atol=1e-6 * scale)
    # the steady generalized force is the same Lagrangian sum at zero displacement
    np.testing.assert_allclose(generalized.C0, _frozen_generalized_force(
        matrices, lattice.normals, lattice.segment_vectors, condition.freestream, shapes_at_r),
        atol=1e-12 * np.abs(generalized.C0).max())


def test_cqdot_translation_equals_opposite_freestream_change(wing):
    model, assembly, modes = wing
    condition = FlightCondition(1.0, 1.0, math.radians(4.0))
    matrices = physical_aero_matrices(model, condition, "full", assembly)
    n_dof = assembly.mass.shape[0]
    coupling = matrices.coupling
    lattice = matrices.state.lattice
    shapes_at_r = _at_points(coupling.segments.displacement_matrix(n_dof), np.eye(n_dof))
    for direction in (np.array([0.3, -0.2, 0.5]), np.array([math.sin(condition.alpha),
                                                            math.cos(condition.alpha), 0.0])):
        rate = np.zeros(n_dof)
        rate[0::6], rate[1::6], rate[2::6] = direction     # every node translates
        from_matrix = matrices.damping @ rate[matrices.dofs]
        epsilon = 1e-6
        values = [_frozen_generalized_force(matrices, lattice.normals, lattice.segment_vectors,
                                            condition.freestream - s * epsilon * direction,
                                            shapes_at_r[:, :, matrices.dofs])
                  for s in (1.0, -1.0)]
        np.testing.assert_allclose(from_matrix, (values[0] - values[1]) / (2 * epsilon),
                                   atol=1e-6 * np.abs(from_matrix).max())
    # plunge along the lift direction at speed h_dot = an angle-of-attack change -h_dot / U
    lift = np.array([math.sin(condition.alpha), math.cos(condition.alpha), 0.0])
    rate = np.zeros(n_dof)
    rate[0::6], rate[1::6], rate[2::6] = lift
    epsilon = 1e-6
    values = []
    for s in (1.0, -1.0):
        turned = FlightCondition(1.0, 1.0, condition.alpha - s * epsilon).freestream
        values.append(_frozen_generalized_force(matrices, lattice.normals,
                                                lattice.segment_vectors, turned,
                                                shapes_at_r[:, :, matrices.dofs]))
    np.testing.assert_allclose(matrices.damping @ rate[matrices.dofs],
                               (values[0] - values[1]) / (2 * epsilon),
                               atol=1e-6 * np.abs(matrices.damping).max())


def test_classical_and_full_coincide_without_load_and_differ_with_it(ttail):
    model, assembly, modes = ttail
    level = model.with_setting(0.0)
    level_assembly = assemble(level.structure)
    level_modes = modal_analysis(level_assembly, 8)
    zero = FlightCondition(1.0, 1.0, 0.0)
    full = physical_aero_matrices(level, zero, "full", level_assembly).project(level_modes.shapes)
    classical = physical_aero_matrices(level, zero, "classical",
                                       level_assembly).project(level_modes.shapes)
    np.testing.assert_array_equal(full.Cq, classical.Cq)
    np.testing.assert_array_equal(full.Cqdot, classical.Cqdot)
    differences = []
    for alpha_deg in (2.0, 4.0):
        condition = FlightCondition(1.0, 1.0, math.radians(alpha_deg))
        f = physical_aero_matrices(level, condition, "full", level_assembly)
        c = physical_aero_matrices(level, condition, "classical", level_assembly)
        differences.append(np.linalg.norm(f.project(level_modes.shapes).Cq
                                          - c.project(level_modes.shapes).Cq))
    assert differences[0] > 1e-3 * np.linalg.norm(full.Cq)
    # the induced-drag terms are linear in the steady load at small angles
    assert differences[1] / differences[0] == pytest.approx(2.0, rel=0.05)


def test_symmetric_and_antisymmetric_blocks_decouple_at_zero_sideslip(ttail):
    model, assembly, modes = ttail
    generalized = physical_aero_matrices(model, FlightCondition(1, 1, math.radians(4.0)),
                                         "full", assembly).project(modes.shapes)
    symmetric = np.array([label.symmetry == "symmetric" for label in modes.labels])
    assert symmetric.any() and (~symmetric).any()
    for matrix in (generalized.Cq, generalized.Cqdot):
        scale = np.abs(matrix).max()
        assert np.abs(matrix[np.ix_(symmetric, ~symmetric)]).max() < 1e-10 * scale
        assert np.abs(matrix[np.ix_(~symmetric, symmetric)]).max() < 1e-10 * scale
    assert np.abs(generalized.C0[~symmetric]).max() < 1e-10 * np.abs(generalized.C0).max()
    # sideslip couples them
    slip = physical_aero_matrices(model, FlightCondition(1, 1, math.radians(4.0),
                                                         math.radians(3.0)), "full",
                                  assembly).project(modes.shapes)
    assert np.abs(slip.Cq[np.ix_(symmetric, ~symmetric)]).max() > 1e-4 * np.abs(slip.Cq).max()


def test_speed_and_density_scaling_is_exact(wing):
    from tdesign.aero.linearised import linearised_forces
    from tdesign.aero.steady import solve_steady
    model, assembly, modes = wing
    matrices = physical_aero_matrices(model, FlightCondition(1, 1, math.radians(3.0)), "full",
                                      assembly)
    lattice = matrices.state.lattice
    system = aerodynamic_system(lattice)
    rng = np.random.default_rng(1)
    columns = [rng.normal(size=(n, 3, 2)) for n in (lattice.n_rings, lattice.n_rings,
                                                   lattice.n_segments, lattice.n_segments)]
    unit = linearised_forces(system, matrices.state, *columns)
    fast = solve_steady(system, FlightCondition(37.0, 0.8, math.radians(3.0)))
    scaled = linearised_forces(system, fast, *columns)
    np.testing.assert_allclose(scaled.stiffness, 0.8 * 37.0**2 * unit.stiffness, rtol=1e-10,
                               atol=1e-12 * np.abs(scaled.stiffness).max())
    np.testing.assert_allclose(scaled.damping, 0.8 * 37.0 * unit.damping, rtol=1e-10,
                               atol=1e-12 * np.abs(scaled.damping).max())
    c0, cq, cqdot = matrices.project(modes.shapes).at(37.0, 0.8)
    np.testing.assert_allclose(cq, 0.8 * 37.0**2 * matrices.project(modes.shapes).Cq)


def _nonlinear_derivative(model, condition, modes, assembly):
    """Cq by hand: central differences of the steady forces with the lattice rebuilt on the
    displaced geometry (influence coefficients not frozen), modes at the reference points."""
    from tdesign.aero.steady import solve_steady
    matrices = physical_aero_matrices(model, condition, "full", assembly)
    n_dof = assembly.mass.shape[0]
    shapes_at_r = _at_points(matrices.coupling.segments.displacement_matrix(n_dof), modes.shapes)
    base = matrices.state.lattice
    epsilon = 1e-4
    derivative = np.zeros((modes.shapes.shape[1],) * 2)
    for m in range(modes.shapes.shape[1]):
        values = []
        for sign in (1.0, -1.0):
            lattice = matrices.coupling.deformed_lattice(base, assembly,
                                                         sign * epsilon * modes.shapes[:, m])
            state = solve_steady(aerodynamic_system(lattice), matrices.condition)
            values.append(np.einsum("skn,sk->n", shapes_at_r, state.segment_forces))
        derivative[:, m] = (values[0] - values[1]) / (2 * epsilon)
    return derivative


def _gap(model, condition, n_modes, linearization="full"):
    """Relative (Frobenius) gap between a linearisation's Cq and the exact one."""
    assembly = assemble(model.structure)
    modes = modal_analysis(assembly, n_modes)
    exact = linearisation_base(model, condition, "exact", assembly).linearise(modes.shapes)[0]
    cq = linearisation_base(model, condition, linearization, assembly).linearise(
        modes.shapes)[0]
    return np.linalg.norm(cq - exact) / np.linalg.norm(exact)


def test_exact_linearisation_is_the_derivative_of_the_nonlinear_forces(ttail):
    model, assembly, modes = ttail
    condition = FlightCondition(1, 1, math.radians(4.0), math.radians(2.0))
    base = linearisation_base(model, condition, "exact", assembly)
    exact = base.exact_stiffness(modes.shapes)
    scale = np.linalg.norm(exact)
    # independent of the step (truncation and round-off both below 1e-6) ...
    for step in (3e-6, 3e-5):
        assert np.linalg.norm(base.exact_stiffness(modes.shapes, step) - exact) < 1e-6 * scale
    # ... and the same as the derivative taken by hand
    by_hand = _nonlinear_derivative(model, condition, modes, assembly)
    assert np.linalg.norm(by_hand - exact) < 1e-5 * scale
    # its damping part is eq. 12's (velocities act on the base geometry)
    full = linearisation_base(model, condition, "full", assembly).linearise(modes.shapes)
    np.testing.assert_allclose(base.linearise(modes.shapes)[1], full[1], rtol=1e-12)


def test_corrected_eq12_is_exact_for_a_rigid_rotation_with_the_wake(ttail):
    """Eq. 12 freezes the steady induced velocity in space; under a rigid rotation of a loaded
    lattice it turns with the lattice, ``rho G0 (phi x V_ind) x L``.  With that term and the
    wake turned along, the derivative is exact; eq. 12 alone is not."""
    from tdesign.aero.steady import solve_steady
    from tdesign.geometry.rotation import rotation_matrix
    model, assembly, _ = ttail
    condition = FlightCondition(1, 1, math.radians(4.0))
    positions = assembly.positions
    rotations = []
    for axis in np.eye(3):
        motion = np.zeros((positions.shape[0], 6))
        motion[:, :3] = np.cross(axis, positions - positions[0])
        motion[:, 3:] = axis
        rotations.append(motion.ravel())
    rotations = np.array(rotations).T
    base = linearisation_base(model, condition, "full", assembly)
    moving = base.coupling.segments.displacement_matrix(base.n_dof) @ rotations
    turned = np.zeros((3, 3))
    h = 1e-5
    def rotated(k: int, angle: float) -> np.ndarray:
        # the lattice turned rigidly about axis k with its wake turned along
        lattice = base.rebuild(angle * rotations[:, k])
        wake = rotation_matrix(np.eye(3)[k], angle) @ lattice.wake_direction
        lattice = build_lattice(lattice.mesh, wake, lattice.core_fraction,
                                lattice.segment_twins)
        state = solve_steady(aerodynamic_system(lattice), base.condition)
        return moving.T @ state.segment_forces.reshape(-1)

    for k in range(3):
        turned[:, k] = central(lambda angle: rotated(k, angle), h)
    corrected = linearisation_base(model, condition, "corrected", assembly).linearise(
        rotations)[0]
    eq12 = base.linearise(rotations)[0]
    scale = np.abs(turned).max()
    assert np.abs(corrected - turned).max() < 1e-6 * scale
    assert np.abs(eq12 - turned).max() > 1e-3 * scale


def test_what_eq12_leaves_out_measured_bounds(wing, ttail):
    # Measured (see README): isolated wing 0.7 % whatever the load; T-tail 1.5 % nearly
    # unloaded, 2.5 % at alpha = 5 deg and 4.6 % at phi_st = 8 deg.  (With nearest-node links
    # the deformed lattice and eq. 12's point motions disagreed and these were 2.2, 1.2, 16
    # and 12 %.)  The bounds keep the figures from growing unnoticed.
    wing_model = wing[0]
    for alpha_deg in (0.5, 5.0):
        gap = _gap(wing_model, FlightCondition(1, 1, math.radians(alpha_deg)), 6)
        assert 0.002 < gap < 0.015
    level = ttail[0].with_setting(0.0)
    assert _gap(level, FlightCondition(1, 1, math.radians(0.5)), 8) < 0.03
    loaded = _gap(level, FlightCondition(1, 1, math.radians(5.0)), 8)
    assert 0.01 < loaded < 0.05
    turned = _gap(ttail[0].with_setting(math.radians(8.0)), FlightCondition(1, 1, 0.0), 8)
    assert 0.02 < turned < 0.08


def test_coincident_edge_filaments_are_twins_and_change_nothing_at_rest():
    from tdesign import steady_analysis
    model = _model(ROOT / "studies" / "models" / "dsm_ttail.yaml")
    state, loads = steady_analysis(model.geometry, FlightCondition(20, 1.2, math.radians(4)))
    lattice = state.lattice
    twins = lattice.segment_twins
    assert len(twins) > 0
    surfaces = lattice.surface_names
    ring_surface = lattice.ring_surface[lattice.segment_rings[:, 0]]
    kinds = {(surfaces[ring_surface[i]], surfaces[ring_surface[j]]) for i, j in twins}
    # rudder block edges, the touching stabilizer (and elevator) roots, fin tip under the root
    assert ("fin", "fin") in kinds
    assert ("stabilizer_right", "stabilizer_left") in kinds
    assert ("fin", "stabilizer_right") in kinds
    # a twin gives nothing at its partner's centre at rest: the correction is exactly zero
    from tdesign.aero.biot_savart import pairwise_segment_velocities
    seen = pairwise_segment_velocities(lattice.segment_centres[twins[:, 0]],
                                       lattice.segment_cores[twins[:, 0]],
                                       lattice.segment_start[twins[:, 1]],
                                       lattice.segment_end[twins[:, 1]])
    assert np.abs(seen).max() < 1e-9


def test_gaf_cli(capsys):
    import json
    from tdesign.cli import main
    dsm = str(ROOT / "studies" / "models" / "dsm_ttail.yaml")
    assert main(["gaf", dsm, "--alpha-deg", "4", "--phi-st-deg", "6", "--modes", "3",
                 "--json"]) == 0
    full = json.loads(capsys.readouterr().out)
    assert np.array(full["Cq"]).shape == (3, 3) and len(full["C0"]) == 3
    assert main(["gaf", dsm, "--alpha-deg", "4", "--phi-st-deg", "6", "--modes", "3",
                 "--linearization", "classical", "--json"]) == 0
    classical = json.loads(capsys.readouterr().out)
    assert not np.allclose(full["Cq"], classical["Cq"])
    assert main(["gaf", dsm, "--modes", "2"]) == 0
    assert "Cqdot" in capsys.readouterr().out
    assert main(["gaf", str(ROOT / "studies" / "models" / "ttail_aero.yaml")]) == 2
    assert "no `structure:` part" in capsys.readouterr().err
    assert main(["gaf", dsm, "--linearization", "linear"]) == 2
    assert "invalid choice" in capsys.readouterr().err
