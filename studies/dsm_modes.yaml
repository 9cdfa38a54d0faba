# Natural modes of the reference T-tail (compare with the paper's Tables 1-3).
name: dsm_modes
description: modes and mass breakdown of the calibrated reference T-tail
model: models/dsm_ttail_calibrated.yaml
analysis:
  kind: modes
  count: 16
  phi_st_deg: 0.0
