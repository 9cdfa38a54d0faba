# The paper's experiment on the reference T-tail: antisymmetric flutter speed against angle of
# attack (phi_st = 0) and against stabilizer setting (alpha = 0), the ranges a tunnel test uses,
# each on the initial geometry (paper Fig. 5) and the deformed geometry (Fig. 6), with the
# paper's full linearisation and the classical one.
# The model is the calibrated reference T-tail (Tables 1-3 within 5 %, 216 mm); the flutter is
# that of the antisymmetric modes, as in the paper (settings.symmetry).
name: dsm_envelope
description: flutter speed vs alpha and phi_st, initial/deformed geometry, full/classical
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
  reference:
    source: "Influence of angle of attack and stabilizer deflection on T empennage flutter (SibNIA DSM): tunnel up to 45 m/s"
    speed_limit_mps: 45.0
    frequency_ranges_hz:
      "theory, phi_st varied": [1.35, 1.45]
      "theory, alpha varied": [1.6, 1.67]
      "test": [1.1, 1.2]
