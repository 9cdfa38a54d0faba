# The paper's experiment on the reference T-tail, initial geometry (paper Fig. 5): antisymmetric
# flutter speed over angle of attack x stabilizer setting, the ranges a tunnel test uses, the
# setting on a 1-deg grid, with the paper's full linearisation and the classical one.  The
# deformed geometry (Fig. 6) is studies/dsm_envelope_deformed.yaml.
# The model is the calibrated reference T-tail (Tables 1-3 within 5 %, 216 mm); the flutter is
# that of the antisymmetric modes, as in the paper (settings.symmetry).  The lattice is the
# converged one (every panel count times 4: 2880 panels); the critical case is re-run on 48
# modes, on 2, 3, 4 and 5 times the panels and with two other vortex cores.
name: dsm_envelope
description: flutter speed over alpha x phi_st (1-deg grid), initial geometry, full/classical
model: models/dsm_ttail_calibrated.yaml
analysis:
  kind: envelope
  alpha_deg: [-6, -4, -2, 0, 2, 4, 6, 8, 10]
  phi_st_deg: [-12, -11, -10, -9, -8, -7, -6, -5, -4, -3, -2, -1, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9,
               10, 11, 12]
  layout: grid
  geometry: [initial]
  linearization: [full, classical]
settings:
  symmetry: antisymmetric
  speed_max_mps: 60.0
  n_speeds: 40
  n_modes: 32
  damping: 0.01
  mesh_refinement: 4
executor:
  kind: local
  workers: 2
outputs:
  vg_cases: 3
  convergence_modes: 48
  convergence_mesh:
    refinements: [2, 3, 4, 5]
    core_fractions: [0.02, 0.1]
  reference:
    source: "Influence of angle of attack and stabilizer deflection on T empennage flutter (SibNIA DSM): tunnel up to 45 m/s"
    speed_limit_mps: 45.0
    frequency_ranges_hz:
      "theory, phi_st varied": [1.35, 1.45]
      "theory, alpha varied": [1.6, 1.67]
      "test": [1.1, 1.2]
