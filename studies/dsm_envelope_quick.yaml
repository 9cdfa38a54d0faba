# A quick envelope: flutter speed over alpha x phi_st on the initial geometry, with the
# paper's (full) and the classical linearisation side by side.
name: dsm_envelope_quick
description: alpha x phi_st grid, initial geometry, full and classical linearisation
model: models/dsm_ttail_calibrated.yaml
analysis:
  kind: envelope
  alpha_deg: [-4.0, 0.0, 4.0]
  phi_st_deg: [-6.0, 0.0, 6.0, 12.0]
  layout: grid
  geometry: [initial]
  linearization: [full, classical]
settings:
  symmetry: antisymmetric
  n_speeds: 40
  n_modes: 32
  mesh_refinement: 4   # the converged lattice (docs/guide.md, "The T-junction")
executor:
  kind: local
  workers: 2
