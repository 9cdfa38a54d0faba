# Quasi-steady and unsteady aerodynamics side by side (issue 18): the reference T-tail's
# antisymmetric flutter along alpha at phi_st = 0 and along phi_st at alpha = 0, with the
# paper's (full) and the classical linearisation; the unsteady forces are the doublet lattice
# on the same panels plus the load terms (docs/guide.md, "Unsteady aerodynamics").  The report
# compares the two case by case and says whether the angle effects keep their size.  On the
# model's own lattice: the doublet lattice's table costs 2 s a setting there, 36 s on x2.
name: dsm_envelope_unsteady
description: alpha and phi_st branches, quasi-steady and unsteady aerodynamics, full and classical
model: models/dsm_ttail_calibrated.yaml
analysis:
  kind: envelope
  alpha_deg: [-2.0, 0.0, 2.0, 4.0, 6.0, 8.0]
  phi_st_deg: [-6.0, -3.0, 0.0, 3.0, 6.0, 9.0, 12.0]
  layout: cross
  geometry: [initial]
  linearization: [full, classical]
  aerodynamics: [quasi_steady, unsteady]
settings:
  symmetry: antisymmetric
  n_speeds: 40
  n_modes: 32
outputs:
  reference:
    source: "Influence of angle of attack and stabilizer deflection on T empennage flutter (SibNIA DSM): tunnel up to 45 m/s"
    speed_limit_mps: 45.0
    frequency_ranges_hz:
      "theory, phi_st varied": [1.35, 1.45]
      "theory, alpha varied": [1.6, 1.67]
      "test": [1.1, 1.2]
executor:
  kind: local
  workers: 2
