# Representative DSM of a civil T-tail with explicit spar sections: the starting point of the
# calibration study (studies/dsm_calibration.yaml).  Geometry, units, attachments, actuator
# stations and rigid sections are those of dsm_ttail.yaml (representative, see its header).
# What differs, and why:
#   * fin, stabilizer and elevator spars are given by their section properties (EI out of
#     plane, EI in plane, GJ, mass and polar inertia per length), five spanwise segments each,
#     tapering linearly root to tip, instead of solid rectangles: the paper's Tables 1-3 put
#     the in-plane modes of fin and stabilizer (1.83, 2.56 Hz) below their out-of-plane ones
#     (4.42 Hz for the stabilizer), which a flat solid rectangle (EI_chord >> EI_flap) cannot
#     give, and ask for more torsional stiffness than a solid rectangle has for its bending;
#   * the fin-tip rigid section carries the T-junction fairing (0.6 kg, roll and yaw inertia
#     0.3 kg m^2) that sets the antisymmetric stabilizer modes against the fin's;
#   * the elevator actuator is softer (8 N m/rad: the paper's elevator rotation is 10.55 Hz);
#   * the rudder spar is given by the section properties of its 30 x 6 mm aluminium rectangle
#     (the same numbers), so that the calibration's overall scale leaves the material alone;
#   * the rudder and elevator fittings slide along the hinge line (`slides: true`) except the
#     one with the actuator: with every fitting fixed, control spar and surface spar form a
#     frame so stiff in plane that the stabilizer has no second in-plane mode below 40 Hz,
#     where the paper has one at 10.3 Hz.
# The numbers are the starting point the calibration scales.  The first guesses (a 0.6 kg
# junction, stabilizer GJ 23 N m^2 at the root, an 8 N m/rad elevator actuator, evenly spread
# rigid-section masses: see git history) were revised once, to the result of the calibration
# from them rounded to two significant figures per parameter group: the stabilizer is about
# five times stiffer in torsion (its first torsion was near 3 Hz, the paper's is 11.8-11.9 Hz),
# its bending stiffness falls about nine-fold root to tip (the symmetric bending pair is 2.6
# times apart), most of its mass sits at mid-span, fin and junction are heavier.  From the
# original guesses the calibration's outcome hung on the smallest change of its inputs (15 of
# 15 frequencies within 5 % in one run, 7 of 15 after a change of 1e-7 in one input); from
# these it ends within 5 % whatever the settings or a perturbation of the start (docs/guide.md).
name: dsm_ttail_sections
description: 'representative T-tail DSM with explicit spar sections: the starting point of the calibration'
reference:
  area_m2: 1.7
  chord_m: 0.55
  span_m: 2.2
  moment_point_m: [-1.0, 1.0, 0.0]
surfaces:
- name: fin
  sections:
  - leading_edge_m: [0.0, 0.0, 0.0]
    chord_m: 1.0
  - leading_edge_m: [-0.75, 1.0, 0.0]   # the stabilizer's root chord: the junction's edges coincide at zero setting
    chord_m: 0.55
  panels: {chordwise: 6, spanwise: 10, spanwise_spacing: uniform}
  controls:
  - {name: rudder, hinge_chord_fraction: 0.7, span_start: 0.1, span_end: 0.9}
- name: stabilizer
  mirror: true
  sections:
  - leading_edge_m: [-0.75, 1.0, 0.0]
    chord_m: 0.55
  - leading_edge_m: [-1.3851, 1.0, 1.1]
    chord_m: 0.2475
  panels: {chordwise: 6, spanwise: 10, spanwise_spacing: uniform}
  controls:
  - {name: elevator, hinge_chord_fraction: 0.7, span_start: 0.05, span_end: 1.0}   # starts outboard of the fin fairing
  setting:
    pivot_m: [-0.94, 1.0, 0.0]
    axis: [0.0, 0.0, 1.0]
    angle_deg: 0.0
junctions:
# The fin's tip follows the stabilizer's root chord at every setting (the fairing): the
# lattice stays watertight as the stabilizer turns (docs/guide.md, "The T-junction").
- surface: fin
  edge: tip
  meets: stabilizer
  meets_edge: root
  fairing_span_fraction: 0.1
structure:
  materials:
    aluminium: {youngs_modulus_pa: 70000000000.0, shear_modulus_pa: 26500000000.0, density_kgpm3: 2700.0}
  root: {unit: fin, node: 0}
  units:
  - name: fin
    surface: fin
    root_m: [-0.4, 0.0, 0.0]
    tip_m: [-0.94, 1.0, 0.0]
    chord_axis: [-1.0, 0.0, 0.0]
    elements: 10
    spar:
    - {EI_flap_Nm2: 123.5, EI_chord_Nm2: 444.0, GJ_Nm2: 228.9, EA_N: 37000000.0, mass_per_length_kgpm: 0.296,
      polar_inertia_per_length_kgm: 3.7e-05, elements: 2}
    - {EI_flap_Nm2: 107.0, EI_chord_Nm2: 384.8, GJ_Nm2: 198.4, EA_N: 37000000.0, mass_per_length_kgpm: 0.296,
      polar_inertia_per_length_kgm: 3.7e-05, elements: 2}
    - {EI_flap_Nm2: 437.5, EI_chord_Nm2: 325.6, GJ_Nm2: 167.9, EA_N: 37000000.0, mass_per_length_kgpm: 0.296,
      polar_inertia_per_length_kgm: 3.7e-05, elements: 2}
    - {EI_flap_Nm2: 358.0, EI_chord_Nm2: 266.4, GJ_Nm2: 137.4, EA_N: 37000000.0, mass_per_length_kgpm: 0.296,
      polar_inertia_per_length_kgm: 3.7e-05, elements: 2}
    - {EI_flap_Nm2: 278.4, EI_chord_Nm2: 207.2, GJ_Nm2: 106.8, EA_N: 37000000.0, mass_per_length_kgpm: 0.296,
      polar_inertia_per_length_kgm: 3.7e-05, elements: 2}
    rigid_sections:
    - node: 0
      mass_kg: 0.3191
      cg_offset_m: [-0.05, 0, 0]
      inertia_kgm2: [6.648e-05, 0.02659, 0.02666]
    - node: 1
      mass_kg: 0.6382
      cg_offset_m: [-0.048, 0, 0]
      inertia_kgm2: [0.0005319, 0.04902, 0.04955]
    - node: 2
      mass_kg: 0.6382
      cg_offset_m: [-0.046, 0, 0]
      inertia_kgm2: [0.0005319, 0.04502, 0.04555]
    - node: 3
      mass_kg: 0.6382
      cg_offset_m: [-0.044, 0, 0]
      inertia_kgm2: [0.0005319, 0.04119, 0.04172]
    - node: 4
      mass_kg: 0.6382
      cg_offset_m: [-0.042, 0, 0]
      inertia_kgm2: [0.0005319, 0.03753, 0.03806]
    - node: 5
      mass_kg: 0.6382
      cg_offset_m: [-0.04, 0, 0]
      inertia_kgm2: [0.0005319, 0.03404, 0.03457]
    - node: 6
      mass_kg: 0.6382
      cg_offset_m: [-0.038, 0, 0]
      inertia_kgm2: [0.0005319, 0.03072, 0.03125]
    - node: 7
      mass_kg: 0.6382
      cg_offset_m: [-0.036, 0, 0]
      inertia_kgm2: [0.0005319, 0.02757, 0.0281]
    - node: 8
      mass_kg: 0.6382
      cg_offset_m: [-0.034, 0, 0]
      inertia_kgm2: [0.0005319, 0.02459, 0.02513]
    - node: 9
      mass_kg: 0.6382
      cg_offset_m: [-0.032, 0, 0]
      inertia_kgm2: [0.0005319, 0.02179, 0.02232]
    - node: 10
      mass_kg: 1.554
      cg_offset_m: [-0.03, 0, 0]
      inertia_kgm2: [0.07548, 0.111, 0.00481]
  - name: rudder
    surface: fin
    root_m: [-0.74202, 0.1, 0.0]
    tip_m: [-1.07818, 0.9, 0.0]
    chord_axis: [-1.0, 0.0, 0.0]
    elements: 8
    spar: {EI_flap_Nm2: 13.99, EI_chord_Nm2: 349.6, GJ_Nm2: 18.51, EA_N: 4662000.0, mass_per_length_kgpm: 0.1798,
      polar_inertia_per_length_kgm: 1.403e-05}
    rigid_sections:
    - node: 0
      mass_kg: 0.00925
      cg_offset_m: [-0.1152, 0, 0]
      inertia_kgm2: [1.927e-06, 6.394e-05, 6.586e-05]
    - node: 1
      mass_kg: 0.0185
      cg_offset_m: [-0.1104, 0, 0]
      inertia_kgm2: [1.542e-05, 0.0001174, 0.0001329]
    - node: 2
      mass_kg: 0.0185
      cg_offset_m: [-0.1056, 0, 0]
      inertia_kgm2: [1.542e-05, 0.0001074, 0.0001229]
    - node: 3
      mass_kg: 0.0185
      cg_offset_m: [-0.1008, 0, 0]
      inertia_kgm2: [1.542e-05, 9.79e-05, 0.0001133]
    - node: 4
      mass_kg: 0.0185
      cg_offset_m: [-0.096, 0, 0]
      inertia_kgm2: [1.542e-05, 8.88e-05, 0.0001042]
    - node: 5
      mass_kg: 0.0185
      cg_offset_m: [-0.0912, 0, 0]
      inertia_kgm2: [1.542e-05, 8.014e-05, 9.556e-05]
    - node: 6
      mass_kg: 0.0185
      cg_offset_m: [-0.0864, 0, 0]
      inertia_kgm2: [1.542e-05, 7.193e-05, 8.734e-05]
    - node: 7
      mass_kg: 0.0185
      cg_offset_m: [-0.0816, 0, 0]
      inertia_kgm2: [1.542e-05, 6.416e-05, 7.957e-05]
    - node: 8
      mass_kg: 0.00925
      cg_offset_m: [-0.0768, 0, 0]
      inertia_kgm2: [1.927e-06, 2.842e-05, 3.034e-05]
    balance_masses:
    - {node: 6, mass_kg: 0.0, arm_m: 0.06}
  - name: stabilizer
    surface: stabilizer
    mirror: true
    root_m: [-0.97, 1.0, 0.0]
    tip_m: [-1.4841, 1.0, 1.1]
    chord_axis: [-1.0, 0.0, 0.0]
    elements: 10
    spar:
    - {EI_flap_Nm2: 165.1, EI_chord_Nm2: 32.68, GJ_Nm2: 40.52, EA_N: 37000000.0, mass_per_length_kgpm: 0.185,
      polar_inertia_per_length_kgm: 1.85e-05, elements: 2}
    - {EI_flap_Nm2: 136.4, EI_chord_Nm2: 27.0, GJ_Nm2: 34.61, EA_N: 37000000.0, mass_per_length_kgpm: 0.185,
      polar_inertia_per_length_kgm: 1.85e-05, elements: 2}
    - {EI_flap_Nm2: 12.21, EI_chord_Nm2: 5.861, GJ_Nm2: 28.69, EA_N: 37000000.0, mass_per_length_kgpm: 0.185,
      polar_inertia_per_length_kgm: 1.85e-05, elements: 2}
    - {EI_flap_Nm2: 8.954, EI_chord_Nm2: 4.298, GJ_Nm2: 22.78, EA_N: 37000000.0, mass_per_length_kgpm: 0.185,
      polar_inertia_per_length_kgm: 1.85e-05, elements: 2}
    - {EI_flap_Nm2: 5.698, EI_chord_Nm2: 2.735, GJ_Nm2: 16.87, EA_N: 37000000.0, mass_per_length_kgpm: 0.185,
      polar_inertia_per_length_kgm: 1.85e-05, elements: 2}
    rigid_sections:
    - node: 0
      mass_kg: 0.01036
      cg_offset_m: [-0.009075, 0, 0]
      inertia_kgm2: [2.612e-06, 0.0001846, 0.0002873]
    - node: 1
      mass_kg: 0.02072
      cg_offset_m: [-0.008576, 0, 0]
      inertia_kgm2: [2.089e-05, 0.0003411, 0.0005131]
    - node: 2
      mass_kg: 0.02072
      cg_offset_m: [-0.008077, 0, 0]
      inertia_kgm2: [2.089e-05, 0.0003042, 0.0004551]
    - node: 3
      mass_kg: 0.02072
      cg_offset_m: [-0.007578, 0, 0]
      inertia_kgm2: [2.089e-05, 0.0002695, 0.0004006]
    - node: 4
      mass_kg: 0.3108
      cg_offset_m: [-0.007079, 0, 0]
      inertia_kgm2: [0.0003134, 0.003556, 0.005243]
    - node: 5
      mass_kg: 0.3108
      cg_offset_m: [-0.006579, 0, 0]
      inertia_kgm2: [0.0003134, 0.003102, 0.00453]
    - node: 6
      mass_kg: 0.3108
      cg_offset_m: [-0.00608, 0, 0]
      inertia_kgm2: [0.0003134, 0.002681, 0.003869]
    - node: 7
      mass_kg: 0.3108
      cg_offset_m: [-0.005581, 0, 0]
      inertia_kgm2: [0.0003134, 0.002294, 0.00326]
    - node: 8
      mass_kg: 0.01332
      cg_offset_m: [-0.005082, 0, 0]
      inertia_kgm2: [1.343e-05, 8.311e-05, 0.0001158]
    - node: 9
      mass_kg: 0.01332
      cg_offset_m: [-0.004583, 0, 0]
      inertia_kgm2: [1.343e-05, 6.934e-05, 9.419e-05]
    - node: 10
      mass_kg: 0.00666
      cg_offset_m: [-0.004084, 0, 0]
      inertia_kgm2: [1.679e-06, 2.497e-05, 3.74e-05]
  - name: elevator
    surface: stabilizer
    mirror: true
    root_m: [-1.135, 1.0, 0.0]
    tip_m: [-1.55835, 1.0, 1.1]
    chord_axis: [-1.0, 0.0, 0.0]
    elements: 10
    spar:
    - {EI_flap_Nm2: 4.579, EI_chord_Nm2: 18.32, GJ_Nm2: 0.1478, EA_N: 3700000.0, mass_per_length_kgpm: 0.037,
      polar_inertia_per_length_kgm: 3.7e-06, elements: 2}
    - {EI_flap_Nm2: 3.968, EI_chord_Nm2: 15.87, GJ_Nm2: 0.1289, EA_N: 3700000.0, mass_per_length_kgpm: 0.037,
      polar_inertia_per_length_kgm: 3.7e-06, elements: 2}
    - {EI_flap_Nm2: 3.358, EI_chord_Nm2: 13.43, GJ_Nm2: 0.1101, EA_N: 3700000.0, mass_per_length_kgpm: 0.037,
      polar_inertia_per_length_kgm: 3.7e-06, elements: 2}
    - {EI_flap_Nm2: 2.747, EI_chord_Nm2: 10.99, GJ_Nm2: 0.0912, EA_N: 3700000.0, mass_per_length_kgpm: 0.037,
      polar_inertia_per_length_kgm: 3.7e-06, elements: 2}
    - {EI_flap_Nm2: 2.137, EI_chord_Nm2: 8.547, GJ_Nm2: 0.07233, EA_N: 3700000.0, mass_per_length_kgpm: 0.037,
      polar_inertia_per_length_kgm: 3.7e-06, elements: 2}
    rigid_sections:
    - node: 0
      mass_kg: 0.002146
      cg_offset_m: [-0.03234, 0, 0]
      inertia_kgm2: [5.41e-07, 5.41e-06, 4.869e-06]
    - node: 1
      mass_kg: 0.004292
      cg_offset_m: [-0.03056, 0, 0]
      inertia_kgm2: [4.328e-06, 1.302e-05, 8.696e-06]
    - node: 2
      mass_kg: 0.004292
      cg_offset_m: [-0.02878, 0, 0]
      inertia_kgm2: [4.328e-06, 1.204e-05, 7.713e-06]
    - node: 3
      mass_kg: 0.004292
      cg_offset_m: [-0.027, 0, 0]
      inertia_kgm2: [4.328e-06, 1.112e-05, 6.789e-06]
    - node: 4
      mass_kg: 0.004292
      cg_offset_m: [-0.02523, 0, 0]
      inertia_kgm2: [4.328e-06, 1.025e-05, 5.924e-06]
    - node: 5
      mass_kg: 0.004292
      cg_offset_m: [-0.02345, 0, 0]
      inertia_kgm2: [4.328e-06, 9.446e-06, 5.118e-06]
    - node: 6
      mass_kg: 0.004292
      cg_offset_m: [-0.02167, 0, 0]
      inertia_kgm2: [4.328e-06, 8.699e-06, 4.371e-06]
    - node: 7
      mass_kg: 0.004292
      cg_offset_m: [-0.01989, 0, 0]
      inertia_kgm2: [4.328e-06, 8.011e-06, 3.683e-06]
    - node: 8
      mass_kg: 0.004292
      cg_offset_m: [-0.01811, 0, 0]
      inertia_kgm2: [4.328e-06, 7.381e-06, 3.054e-06]
    - node: 9
      mass_kg: 0.004292
      cg_offset_m: [-0.01633, 0, 0]
      inertia_kgm2: [4.328e-06, 6.811e-06, 2.483e-06]
    - node: 10
      mass_kg: 0.002146
      cg_offset_m: [-0.01455, 0, 0]
      inertia_kgm2: [5.41e-07, 1.527e-06, 9.859e-07]
    balance_masses:
    - {node: 9, mass_kg: 0.0, arm_m: 0.05}
  joints:
  - {unit: stabilizer, node: 0, parent: fin, parent_node: 10}
  hinges:
  - control: rudder
    parent: fin
    attachments:
    - {node: 0, parent_node: 1, slides: true}
    - {node: 2, parent_node: 3, actuator_stiffness_nmprad: 22.2}
    - {node: 5, parent_node: 6, slides: true}
    - {node: 8, parent_node: 9, slides: true}
  - control: elevator
    parent: stabilizer
    attachments:
    - {node: 1, parent_node: 1, slides: true}
    - {node: 3, parent_node: 3, slides: true}
    - {node: 5, parent_node: 5, actuator_stiffness_nmprad: 0.592}
    - {node: 6, parent_node: 6, slides: true}
    - {node: 7, parent_node: 7, slides: true}
    - {node: 9, parent_node: 9, slides: true}
    - {node: 10, parent_node: 10, slides: true}
