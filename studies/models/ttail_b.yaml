# A second coplanar T-tail, of another planform than the reference DSM (issue 16's junction and
# convergence checks run on both): fin 1.2 m high, root chord 1.1 m, tip 0.7 m (taper 0.64),
# LE sweep 25 deg; stabilizer half-span 1.2 m, root chord 0.7 m (the fin tip chord), taper 0.6,
# LE sweep 20 deg, turning about the 40 % point of the fin tip chord.  Rectangular aluminium
# spars on the 40 % chord lines and the hinge lines (70 % chord), one rigid section per node
# (CG at 45 % of the chord, controls at 40 % of their own chord), masses and spar sizes
# representative, not calibrated.  Elevators start at 5 % of the half-span, outboard of the fin
# fairing (see docs/guide.md, "The T-junction").
name: ttail_b
description: second coplanar T-tail (fin LE sweep 25 deg, taper 0.64; stabilizer LE sweep 20 deg, taper
  0.6), rectangular spars, for the junction convergence checks
reference:
  area_m2: 2.0
  chord_m: 0.7
  span_m: 2.4
  moment_point_m: [-0.83957, 1.2, 0.0]
surfaces:
- name: fin
  sections:
  - leading_edge_m: [0.0, 0.0, 0.0]
    chord_m: 1.1
  - leading_edge_m: [-0.55957, 1.2, 0.0]
    chord_m: 0.7
  panels: {chordwise: 6, spanwise: 10, spanwise_spacing: uniform}
  controls:
  - {name: rudder, hinge_chord_fraction: 0.7, span_start: 0.1, span_end: 0.9}
- name: stabilizer
  mirror: true
  sections:
  - leading_edge_m: [-0.55957, 1.2, 0.0]
    chord_m: 0.7
  - leading_edge_m: [-0.99633, 1.2, 1.2]
    chord_m: 0.42
  panels: {chordwise: 6, spanwise: 10, spanwise_spacing: uniform}
  controls:
  - {name: elevator, hinge_chord_fraction: 0.7, span_start: 0.05, span_end: 1.0}
  setting:
    pivot_m: [-0.83957, 1.2, 0.0]
    axis: [0.0, 0.0, 1.0]
    angle_deg: 0.0
junctions:
- {surface: fin, edge: tip, meets: stabilizer, meets_edge: root, fairing_span_fraction: 0.1}
structure:
  materials:
    aluminium: {youngs_modulus_pa: 70000000000.0, shear_modulus_pa: 26500000000.0, density_kgpm3: 2700.0}
  root: {unit: fin, node: 0}
  units:
  - name: fin
    surface: fin
    root_m: [-0.44, 0.0, 0.0]
    tip_m: [-0.83957, 1.2, 0.0]
    chord_axis: [-1.0, 0.0, 0.0]
    elements: 10
    spar: {width_m: 0.1, height_m: 0.0078, material: aluminium}
    rigid_sections:
    - node: 0
      mass_kg: 0.15
      cg_offset_m: [-0.055, 0, 0]
      inertia_kgm2: [1.5e-05, 0.015125, 0.01514]
    - node: 1
      mass_kg: 0.3
      cg_offset_m: [-0.053, 0, 0]
      inertia_kgm2: [3.0e-05, 0.02809, 0.02812]
    - node: 2
      mass_kg: 0.3
      cg_offset_m: [-0.051, 0, 0]
      inertia_kgm2: [3.0e-05, 0.02601, 0.02604]
    - node: 3
      mass_kg: 0.3
      cg_offset_m: [-0.049, 0, 0]
      inertia_kgm2: [3.0e-05, 0.02401, 0.02404]
    - node: 4
      mass_kg: 0.3
      cg_offset_m: [-0.047, 0, 0]
      inertia_kgm2: [3.0e-05, 0.02209, 0.02212]
    - node: 5
      mass_kg: 0.3
      cg_offset_m: [-0.045, 0, 0]
      inertia_kgm2: [3.0e-05, 0.02025, 0.02028]
    - node: 6
      mass_kg: 0.3
      cg_offset_m: [-0.043, 0, 0]
      inertia_kgm2: [3.0e-05, 0.01849, 0.01852]
    - node: 7
      mass_kg: 0.3
      cg_offset_m: [-0.041, 0, 0]
      inertia_kgm2: [3.0e-05, 0.01681, 0.01684]
    - node: 8
      mass_kg: 0.3
      cg_offset_m: [-0.039, 0, 0]
      inertia_kgm2: [3.0e-05, 0.01521, 0.01524]
    - node: 9
      mass_kg: 0.3
      cg_offset_m: [-0.037, 0, 0]
      inertia_kgm2: [3.0e-05, 0.01369, 0.01372]
    - node: 10
      mass_kg: 0.15
      cg_offset_m: [-0.035, 0, 0]
      inertia_kgm2: [1.5e-05, 0.006125, 0.00614]
  - name: rudder
    surface: fin
    root_m: [-0.79796, 0.12, 0.0]
    tip_m: [-1.02161, 1.08, 0.0]
    chord_axis: [-1.0, 0.0, 0.0]
    elements: 8
    spar: {width_m: 0.03, height_m: 0.006, material: aluminium}
    rigid_sections:
    - node: 0
      mass_kg: 0.025
      cg_offset_m: [-0.1272, 0, 0]
      inertia_kgm2: [2.5e-06, 0.000210675, 0.000213175]
    - node: 1
      mass_kg: 0.05
      cg_offset_m: [-0.1224, 0, 0]
      inertia_kgm2: [5.0e-06, 0.00039015, 0.00039515]
    - node: 2
      mass_kg: 0.05
      cg_offset_m: [-0.1176, 0, 0]
      inertia_kgm2: [5.0e-06, 0.00036015, 0.00036515]
    - node: 3
      mass_kg: 0.05
      cg_offset_m: [-0.1128, 0, 0]
      inertia_kgm2: [5.0e-06, 0.00033135, 0.00033635]
    - node: 4
      mass_kg: 0.05
      cg_offset_m: [-0.108, 0, 0]
      inertia_kgm2: [5.0e-06, 0.00030375, 0.00030875]
    - node: 5
      mass_kg: 0.05
      cg_offset_m: [-0.1032, 0, 0]
      inertia_kgm2: [5.0e-06, 0.00027735, 0.00028235]
    - node: 6
      mass_kg: 0.05
      cg_offset_m: [-0.0984, 0, 0]
      inertia_kgm2: [5.0e-06, 0.00025215, 0.00025715]
    - node: 7
      mass_kg: 0.05
      cg_offset_m: [-0.0936, 0, 0]
      inertia_kgm2: [5.0e-06, 0.00022815, 0.00023315]
    - node: 8
      mass_kg: 0.025
      cg_offset_m: [-0.0888, 0, 0]
      inertia_kgm2: [2.5e-06, 0.000102675, 0.000105175]
  - name: stabilizer
    surface: stabilizer
    mirror: true
    root_m: [-0.83957, 1.2, 0.0]
    tip_m: [-1.16433, 1.2, 1.2]
    chord_axis: [-1.0, 0.0, 0.0]
    elements: 10
    spar: {width_m: 0.06, height_m: 0.0115, material: aluminium}
    rigid_sections:
    - node: 0
      mass_kg: 0.1
      cg_offset_m: [-0.035, 0, 0]
      inertia_kgm2: [1.0e-05, 0.00408333, 0.00409333]
    - node: 1
      mass_kg: 0.2
      cg_offset_m: [-0.0336, 0, 0]
      inertia_kgm2: [2.0e-05, 0.0075264, 0.0075464]
    - node: 2
      mass_kg: 0.2
      cg_offset_m: [-0.0322, 0, 0]
      inertia_kgm2: [2.0e-05, 0.00691227, 0.00693227]
    - node: 3
      mass_kg: 0.2
      cg_offset_m: [-0.0308, 0, 0]
      inertia_kgm2: [2.0e-05, 0.00632427, 0.00634427]
    - node: 4
      mass_kg: 0.2
      cg_offset_m: [-0.0294, 0, 0]
      inertia_kgm2: [2.0e-05, 0.0057624, 0.0057824]
    - node: 5
      mass_kg: 0.2
      cg_offset_m: [-0.028, 0, 0]
      inertia_kgm2: [2.0e-05, 0.00522667, 0.00524667]
    - node: 6
      mass_kg: 0.2
      cg_offset_m: [-0.0266, 0, 0]
      inertia_kgm2: [2.0e-05, 0.00471707, 0.00473707]
    - node: 7
      mass_kg: 0.2
      cg_offset_m: [-0.0252, 0, 0]
      inertia_kgm2: [2.0e-05, 0.0042336, 0.0042536]
    - node: 8
      mass_kg: 0.2
      cg_offset_m: [-0.0238, 0, 0]
      inertia_kgm2: [2.0e-05, 0.00377627, 0.00379627]
    - node: 9
      mass_kg: 0.2
      cg_offset_m: [-0.0224, 0, 0]
      inertia_kgm2: [2.0e-05, 0.00334507, 0.00336507]
    - node: 10
      mass_kg: 0.1
      cg_offset_m: [-0.021, 0, 0]
      inertia_kgm2: [1.0e-05, 0.00147, 0.00148]
  - name: elevator
    surface: stabilizer
    mirror: true
    root_m: [-1.06161, 1.2, 0.06]
    tip_m: [-1.29033, 1.2, 1.2]
    chord_axis: [-1.0, 0.0, 0.0]
    elements: 10
    spar: {width_m: 0.02, height_m: 0.005, material: aluminium}
    rigid_sections:
    - node: 0
      mass_kg: 0.02
      cg_offset_m: [-0.08232, 0, 0]
      inertia_kgm2: [2.0e-06, 7.05894e-05, 7.25894e-05]
    - node: 1
      mass_kg: 0.04
      cg_offset_m: [-0.07913, 0, 0]
      inertia_kgm2: [4.0e-06, 0.000130443, 0.000134443]
    - node: 2
      mass_kg: 0.04
      cg_offset_m: [-0.07594, 0, 0]
      inertia_kgm2: [4.0e-06, 0.000120131, 0.000124131]
    - node: 3
      mass_kg: 0.04
      cg_offset_m: [-0.07274, 0, 0]
      inertia_kgm2: [4.0e-06, 0.000110244, 0.000114244]
    - node: 4
      mass_kg: 0.04
      cg_offset_m: [-0.06955, 0, 0]
      inertia_kgm2: [4.0e-06, 0.000100781, 0.000104781]
    - node: 5
      mass_kg: 0.04
      cg_offset_m: [-0.06636, 0, 0]
      inertia_kgm2: [4.0e-06, 9.17427e-05, 9.57427e-05]
    - node: 6
      mass_kg: 0.04
      cg_offset_m: [-0.06317, 0, 0]
      inertia_kgm2: [4.0e-06, 8.31291e-05, 8.71291e-05]
    - node: 7
      mass_kg: 0.04
      cg_offset_m: [-0.05998, 0, 0]
      inertia_kgm2: [4.0e-06, 7.494e-05, 7.894e-05]
    - node: 8
      mass_kg: 0.04
      cg_offset_m: [-0.05678, 0, 0]
      inertia_kgm2: [4.0e-06, 6.71755e-05, 7.11755e-05]
    - node: 9
      mass_kg: 0.04
      cg_offset_m: [-0.05359, 0, 0]
      inertia_kgm2: [4.0e-06, 5.98355e-05, 6.38355e-05]
    - node: 10
      mass_kg: 0.02
      cg_offset_m: [-0.0504, 0, 0]
      inertia_kgm2: [2.0e-06, 2.646e-05, 2.846e-05]
  joints:
  - {unit: stabilizer, node: 0, parent: fin, parent_node: 10}
  hinges:
  - control: rudder
    parent: fin
    attachments:
    - {node: 0, parent_node: 1}
    - {node: 2, parent_node: 3, actuator_stiffness_nmprad: 60.0}
    - {node: 5, parent_node: 6}
    - {node: 8, parent_node: 9}
  - control: elevator
    parent: stabilizer
    attachments:
    - {node: 0, parent_node: 1}
    - {node: 3, parent_node: 3}
    - {node: 5, parent_node: 5, actuator_stiffness_nmprad: 25.0}
    - {node: 7, parent_node: 7}
    - {node: 10, parent_node: 10}

