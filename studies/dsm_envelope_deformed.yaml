# The paper's experiment on the reference T-tail with the static deformation (paper Fig. 6)
# beside the initial geometry (Fig. 5): antisymmetric flutter speed against angle of attack
# (phi_st = 0) and against stabilizer setting (alpha = 0), with the paper's full linearisation
# and the classical one.  Every trial speed of a deformed-geometry case needs its own static
# equilibrium (some 60 lattice builds a case), so this study runs on the model file's own
# lattice (1 x, 192 panels) and states the mesh error of its critical case.
# The model is the calibrated reference T-tail (Tables 1-3 within 5 %, 216 mm); the flutter is
# that of the antisymmetric modes, as in the paper (settings.symmetry).  The critical case is
# re-run on 48 modes, on 2 and 3 times the panels and with two other vortex cores.
name: dsm_envelope_deformed
description: flutter speed vs alpha and phi_st, deformed and initial geometry, full/classical
model: models/dsm_ttail_calibrated.yaml
analysis:
  kind: envelope
  alpha_deg: [-6, -4, -2, 0, 2, 4, 6, 8, 10]
  phi_st_deg: [-12, -9, -6, -3, 0, 3, 6, 9, 12]
  layout: cross
  alpha_ref_deg: 0
  phi_st_ref_deg: 0
  geometry: [initial, deformed]
  linearization: [full, classical]
settings:
  symmetry: antisymmetric
  speed_max_mps: 60.0
  n_speeds: 40
  n_modes: 32
  damping: 0.01
executor:
  kind: local
  workers: 2
outputs:
  vg_cases: 3
  convergence_modes: 48
  convergence_mesh:
    refinements: [1, 2, 3]
    core_fractions: [0.02, 0.1]
  reference:
    source: "Influence of angle of attack and stabilizer deflection on T empennage flutter (SibNIA DSM): tunnel up to 45 m/s"
    speed_limit_mps: 45.0
    frequency_ranges_hz:
      "theory, phi_st varied": [1.35, 1.45]
      "theory, alpha varied": [1.6, 1.67]
      "test": [1.1, 1.2]
