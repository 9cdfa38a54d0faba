# Static aeroelastic deformation at phi_st = 12 deg over speed (paper Figs. 3-4: 25.5 m/s).
name: dsm_static
description: stabilizer-tip deflection and section rotations at a nose-up setting
model: models/dsm_ttail_calibrated.yaml
analysis:
  kind: static
  speed_mps: [10.0, 20.0, 25.5, 30.0]
  alpha_deg: 0.0
  phi_st_deg: 12.0
  method: modal
settings:
  n_modes: 20
