# NASTRAN's own compressible flutter test case: the NASA 15-degree swept wing (MSC pt145, COSMIC
# D10-02) at Mach 0.45 and rho 1.1833 kg/m^3, three modes, no structural damping, the doublet
# lattice with the p-k method (NASTRAN's PK at fixed Mach and density).  Published: 152.5 m/s at
# 140.1 Hz (MSC, KE), 153.0 m/s at 139.7 Hz (COSMIC, PK).
name: nasa_15deg_flutter
description: NASA 15-degree swept wing, M 0.45, the NASTRAN test problem's flutter point
model: models/nasa_15deg_swept_wing.yaml
analysis:
  kind: flutter
  alpha_deg: 0.0
  phi_st_deg: 0.0
  geometry: initial
  linearization: classical
settings:
  aerodynamics: unsteady
  density_kgpm3: 1.1833
  speed_max_mps: 250.0
  n_speeds: 50
  n_modes: 3
  damping: 0.0
  unsteady:
    mach: 0.45
