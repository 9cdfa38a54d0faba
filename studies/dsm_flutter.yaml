# One flutter point on the deformed geometry (paper Fig. 6 style).
name: dsm_flutter
description: antisymmetric flutter at phi_st = 12 deg, alpha = 0, deformed geometry
model: models/dsm_ttail_calibrated.yaml
analysis:
  kind: flutter
  alpha_deg: 0.0
  phi_st_deg: 12.0
  geometry: deformed
  linearization: full
settings:
  symmetry: antisymmetric
  speed_max_mps: 60.0
  n_speeds: 40
  n_modes: 32
  damping: 0.01
