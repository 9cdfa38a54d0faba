# The NASA 15-degree swept-wing stick model (Model D of NASA TN D-1824, Yates and Bennett), as
# MSC's test problem pt145 and the COSMIC NASTRAN demo D10-02 model it, built from the decks'
# figures (shared/reference/nasa-15deg-swept-wing.md) and converted to SI: ten beam elements of
# 0.572 in along the 15-degree swept axis (E 10.4e6 psi, G 3.9e6 psi, A 0.07175 in^2, I1
# 9.83e-6 in^4, J 36.8e-6 in^4, 2.61e-4 lbf s^2/in^4: EI 0.29339, GJ 0.41188 N m^2,
# 0.12912 kg/m), clamped at the root; torsional inertias 2.8e-6 lbf s^2 in (3.164e-7 kg m^2)
# about the beam axis at nodes 1-9 and half of it at the tip (the CMASS2 on R2), a millionth
# of it about the other axes (every rotation carries mass); the deck's in-plane and axial
# freedoms (removed there) held by a stiff in-plane bending (1e4 x EI); the beam's own
# torsional inertia a millionth of the point ones (NASTRAN's bar has none).  One surface
# without an image (the deck's AERO card has no symmetry), 6 spanwise x 4 chordwise boxes,
# streamwise chord 2.0706 in, leading edge swept 15 deg.  Written by a script from these
# figures (see git history).  Published: modes 39.961 / 236.414 / 250.442 Hz; flutter at Mach
# 0.45, rho 1.1833 kg/m^3, no structural damping: 152.5 m/s at 140.1 Hz (MSC, KE) and
# 153.0 m/s at 139.7 Hz (COSMIC, PK).
name: nasa_15deg_swept_wing
description: 'NASA TN D-1824 Model D: the 15-degree swept wing stick model of MSC pt145 and COSMIC
  D10-02 (10 bars on the swept axis, torsional inertias, 6 x 4 boxes)'
reference:
  area_m2: 0.0073808059222296
  chord_m: 0.052593240000000006
  span_m: 0.14033754
  moment_point_m: [0.0, 0.0, 0.0]
surfaces:
- name: wing
  sections:
  - leading_edge_m: [0.026296620000000003, 0.0, 0.0]
    chord_m: 0.052593240000000006
  - leading_edge_m: [-0.011307318, 0.0, 0.14033754]
    chord_m: 0.052593240000000006
  panels: {chordwise: 4, spanwise: 6, spanwise_spacing: uniform}
structure:
  units:
  - name: wing
    surface: wing
    root_m: [0.0, 0.0, 0.0]
    tip_m: [-0.03760330142485503, 0.0, 0.14033743144988617]
    chord_axis: [-0.9659258262890683, 0.0, -0.25881904510252074]
    elements: 10
    spar: {EI_flap_Nm2: 0.29338689204524326, EI_chord_Nm2: 2933.8689204524326, GJ_Nm2: 0.411875799615906,
      EA_N: 3319262.969307385, mass_per_length_kgpm: 0.1291163961398406, polar_inertia_per_length_kgm: 2.177451140337307e-11}
    rigid_sections:
    - node: 1
      mass_kg: 1.0e-09
      cg_offset_m: [0.0, 0.0, 0.0]
      inertia_kgm2:
      - [2.1192251943964125e-08, -0.0, -7.908938031933168e-08]
      - [-0.0, 3.163575212773267e-13, 0.0]
      - [-7.908938031933166e-08, 0.0, 2.951659020484051e-07]
    - node: 2
      mass_kg: 1.0e-09
      cg_offset_m: [0.0, 0.0, 0.0]
      inertia_kgm2:
      - [2.1192251943964125e-08, -0.0, -7.908938031933168e-08]
      - [-0.0, 3.163575212773267e-13, 0.0]
      - [-7.908938031933166e-08, 0.0, 2.951659020484051e-07]
    - node: 3
      mass_kg: 1.0e-09
      cg_offset_m: [0.0, 0.0, 0.0]
      inertia_kgm2:
      - [2.1192251943964125e-08, -0.0, -7.908938031933168e-08]
      - [-0.0, 3.163575212773267e-13, 0.0]
      - [-7.908938031933166e-08, 0.0, 2.951659020484051e-07]
    - node: 4
      mass_kg: 1.0e-09
      cg_offset_m: [0.0, 0.0, 0.0]
      inertia_kgm2:
      - [2.1192251943964125e-08, -0.0, -7.908938031933168e-08]
      - [-0.0, 3.163575212773267e-13, 0.0]
      - [-7.908938031933166e-08, 0.0, 2.951659020484051e-07]
    - node: 5
      mass_kg: 1.0e-09
      cg_offset_m: [0.0, 0.0, 0.0]
      inertia_kgm2:
      - [2.1192251943964125e-08, -0.0, -7.908938031933168e-08]
      - [-0.0, 3.163575212773267e-13, 0.0]
      - [-7.908938031933166e-08, 0.0, 2.951659020484051e-07]
    - node: 6
      mass_kg: 1.0e-09
      cg_offset_m: [0.0, 0.0, 0.0]
      inertia_kgm2:
      - [2.1192251943964125e-08, -0.0, -7.908938031933168e-08]
      - [-0.0, 3.163575212773267e-13, 0.0]
      - [-7.908938031933166e-08, 0.0, 2.951659020484051e-07]
    - node: 7
      mass_kg: 1.0e-09
      cg_offset_m: [0.0, 0.0, 0.0]
      inertia_kgm2:
      - [2.1192251943964125e-08, -0.0, -7.908938031933168e-08]
      - [-0.0, 3.163575212773267e-13, 0.0]
      - [-7.908938031933166e-08, 0.0, 2.951659020484051e-07]
    - node: 8
      mass_kg: 1.0e-09
      cg_offset_m: [0.0, 0.0, 0.0]
      inertia_kgm2:
      - [2.1192251943964125e-08, -0.0, -7.908938031933168e-08]
      - [-0.0, 3.163575212773267e-13, 0.0]
      - [-7.908938031933166e-08, 0.0, 2.951659020484051e-07]
    - node: 9
      mass_kg: 1.0e-09
      cg_offset_m: [0.0, 0.0, 0.0]
      inertia_kgm2:
      - [2.1192251943964125e-08, -0.0, -7.908938031933168e-08]
      - [-0.0, 3.163575212773267e-13, 0.0]
      - [-7.908938031933166e-08, 0.0, 2.951659020484051e-07]
    - node: 10
      mass_kg: 1.0e-09
      cg_offset_m: [0.0, 0.0, 0.0]
      inertia_kgm2:
      - [1.0596284150742702e-08, -0.0, -3.954469015966584e-08]
      - [-0.0, 3.163575212773267e-13, 0.0]
      - [-3.954469015966583e-08, 0.0, 1.475831092029632e-07]
  root: {unit: wing, node: 0}
