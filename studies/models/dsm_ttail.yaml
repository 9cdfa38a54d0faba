# Representative dynamically similar model (DSM) of a civil T-tail, after the reference paper
# ("Results": six units, rectilinear aluminium spars with rigid sections attached).  The paper does
# not publish dimensions: this geometry is REPRESENTATIVE, at the scale the issue tracker asks
# for, and its masses and spar sizes are first guesses, not calibrated against the paper's
# Tables 1-3: studies/dsm_calibration.yaml calibrates its explicit-section variant,
# models/dsm_ttail_sections.yaml, into models/dsm_ttail_calibrated.yaml (all 15 frequencies
# within 5 %, 216 mm), the model of the paper's envelope.  This rectangular-spar model stays
# the sizing model: its spar widths and heights are the design variables.
#   fin:        1.0 m high, root chord 1.0 m, tip 0.6 m (mean 0.8 m), LE sweep 35 deg
#   stabilizer: half-span 1.1 m, root chord 0.55 m, taper 0.45, LE sweep 30 deg, on the fin tip
#   rudder, elevators: 30 % chord (hinge at 70 % chord)
#   rudder: four attachment points, the actuator spring at the second from the bottom
#   elevators: seven attachment points each, the actuator at the third from the fin (z = 0.55 m,
#   the paper's actuator station is 530 mm)
# Spars run along the 40 % chord line of fin and stabilizer and along the hinge lines of the
# controls.  Rigid sections: one per spar node, mass 0.25 / 0.2 / 0.05 / 0.04 kg per
# fin / stabilizer / rudder / elevator node (half at the ends), CG at 45 % of the local chord
# (controls: 40 % of their own chord behind the hinge), inertia of a uniform strip.
name: dsm_ttail
description: representative T-tail DSM (fin, rudder, stabilizer halves, elevators), uncalibrated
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
      - leading_edge_m: [-1.3851, 1.0, 1.1]   # tan(30 deg) * 1.1 m
        chord_m: 0.2475
    panels: {chordwise: 6, spanwise: 10, spanwise_spacing: uniform}
    controls:
      - {name: elevator, hinge_chord_fraction: 0.7, span_start: 0.05, span_end: 1.0}   # starts outboard of the fin fairing
    setting:
      pivot_m: [-0.94, 1.0, 0.0]   # the fin-tip spar node: phi_st turns the stabilizer about 0z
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
    aluminium: {youngs_modulus_pa: 7.0e10, shear_modulus_pa: 2.65e10, density_kgpm3: 2700.0}
  root: {unit: fin, node: 0}
  units:
    - name: fin
      surface: fin
      root_m: [-0.4, 0.0, 0.0]
      tip_m: [-0.94, 1.0, 0.0]
      chord_axis: [-1.0, 0.0, 0.0]
      elements: 10
      spar: {width_m: 0.1, height_m: 0.0069, material: aluminium}
      rigid_sections:
        - {node: 0, mass_kg: 0.125, cg_offset_m: [-0.05, 0, 0], inertia_kgm2: [2.60417e-05, 0.0104167, 0.0104427]}
        - {node: 1, mass_kg: 0.25, cg_offset_m: [-0.048, 0, 0], inertia_kgm2: [0.000208333, 0.0192, 0.0194083]}
        - {node: 2, mass_kg: 0.25, cg_offset_m: [-0.046, 0, 0], inertia_kgm2: [0.000208333, 0.0176333, 0.0178417]}
        - {node: 3, mass_kg: 0.25, cg_offset_m: [-0.044, 0, 0], inertia_kgm2: [0.000208333, 0.0161333, 0.0163417]}
        - {node: 4, mass_kg: 0.25, cg_offset_m: [-0.042, 0, 0], inertia_kgm2: [0.000208333, 0.0147, 0.0149083]}
        - {node: 5, mass_kg: 0.25, cg_offset_m: [-0.04, 0, 0], inertia_kgm2: [0.000208333, 0.0133333, 0.0135417]}
        - {node: 6, mass_kg: 0.25, cg_offset_m: [-0.038, 0, 0], inertia_kgm2: [0.000208333, 0.0120333, 0.0122417]}
        - {node: 7, mass_kg: 0.25, cg_offset_m: [-0.036, 0, 0], inertia_kgm2: [0.000208333, 0.0108, 0.0110083]}
        - {node: 8, mass_kg: 0.25, cg_offset_m: [-0.034, 0, 0], inertia_kgm2: [0.000208333, 0.00963333, 0.00984167]}
        - {node: 9, mass_kg: 0.25, cg_offset_m: [-0.032, 0, 0], inertia_kgm2: [0.000208333, 0.00853333, 0.00874167]}
        - {node: 10, mass_kg: 0.125, cg_offset_m: [-0.03, 0, 0], inertia_kgm2: [2.60417e-05, 0.00375, 0.00377604]}
    - name: rudder
      surface: fin
      root_m: [-0.74202, 0.1, 0.0]
      tip_m: [-1.07818, 0.9, 0.0]
      chord_axis: [-1.0, 0.0, 0.0]
      elements: 8
      spar: {width_m: 0.03, height_m: 0.006, material: aluminium}
      rigid_sections:
        - {node: 0, mass_kg: 0.025, cg_offset_m: [-0.1152, 0, 0], inertia_kgm2: [5.20833e-06, 0.0001728, 0.000178008]}
        - {node: 1, mass_kg: 0.05, cg_offset_m: [-0.1104, 0, 0], inertia_kgm2: [4.16667e-05, 0.0003174, 0.000359067]}
        - {node: 2, mass_kg: 0.05, cg_offset_m: [-0.1056, 0, 0], inertia_kgm2: [4.16667e-05, 0.0002904, 0.000332067]}
        - {node: 3, mass_kg: 0.05, cg_offset_m: [-0.1008, 0, 0], inertia_kgm2: [4.16667e-05, 0.0002646, 0.000306267]}
        - {node: 4, mass_kg: 0.05, cg_offset_m: [-0.096, 0, 0], inertia_kgm2: [4.16667e-05, 0.00024, 0.000281667]}
        - {node: 5, mass_kg: 0.05, cg_offset_m: [-0.0912, 0, 0], inertia_kgm2: [4.16667e-05, 0.0002166, 0.000258267]}
        - {node: 6, mass_kg: 0.05, cg_offset_m: [-0.0864, 0, 0], inertia_kgm2: [4.16667e-05, 0.0001944, 0.000236067]}
        - {node: 7, mass_kg: 0.05, cg_offset_m: [-0.0816, 0, 0], inertia_kgm2: [4.16667e-05, 0.0001734, 0.000215067]}
        - {node: 8, mass_kg: 0.025, cg_offset_m: [-0.0768, 0, 0], inertia_kgm2: [5.20833e-06, 7.68e-05, 8.20083e-05]}
      balance_masses:   # none fitted (mass 0): a place for the sizing to add one
        - {node: 6, mass_kg: 0.0, arm_m: 0.06}
    - name: stabilizer
      surface: stabilizer
      mirror: true
      root_m: [-0.97, 1.0, 0.0]
      tip_m: [-1.4841, 1.0, 1.1]
      chord_axis: [-1.0, 0.0, 0.0]
      elements: 10
      spar: {width_m: 0.06, height_m: 0.0103, material: aluminium}
      rigid_sections:
        - {node: 0, mass_kg: 0.1, cg_offset_m: [-0.0275, 0, 0], inertia_kgm2: [2.52083e-05, 0.00254604, 0.00252083]}
        - {node: 1, mass_kg: 0.2, cg_offset_m: [-0.0259875, 0, 0], inertia_kgm2: [0.000201667, 0.004704, 0.00450233]}
        - {node: 2, mass_kg: 0.2, cg_offset_m: [-0.024475, 0, 0], inertia_kgm2: [0.000201667, 0.00419517, 0.0039935]}
        - {node: 3, mass_kg: 0.2, cg_offset_m: [-0.0229625, 0, 0], inertia_kgm2: [0.000201667, 0.00371684, 0.00351518]}
        - {node: 4, mass_kg: 0.2, cg_offset_m: [-0.02145, 0, 0], inertia_kgm2: [0.000201667, 0.00326902, 0.00306735]}
        - {node: 5, mass_kg: 0.2, cg_offset_m: [-0.0199375, 0, 0], inertia_kgm2: [0.000201667, 0.00285169, 0.00265003]}
        - {node: 6, mass_kg: 0.2, cg_offset_m: [-0.018425, 0, 0], inertia_kgm2: [0.000201667, 0.00246487, 0.0022632]}
        - {node: 7, mass_kg: 0.2, cg_offset_m: [-0.0169125, 0, 0], inertia_kgm2: [0.000201667, 0.00210855, 0.00190688]}
        - {node: 8, mass_kg: 0.2, cg_offset_m: [-0.0154, 0, 0], inertia_kgm2: [0.000201667, 0.00178273, 0.00158107]}
        - {node: 9, mass_kg: 0.2, cg_offset_m: [-0.0138875, 0, 0], inertia_kgm2: [0.000201667, 0.00148742, 0.00128575]}
        - {node: 10, mass_kg: 0.1, cg_offset_m: [-0.012375, 0, 0], inertia_kgm2: [2.52083e-05, 0.000535677, 0.000510469]}
    - name: elevator
      surface: stabilizer
      mirror: true
      root_m: [-1.135, 1.0, 0.0]
      tip_m: [-1.55835, 1.0, 1.1]
      chord_axis: [-1.0, 0.0, 0.0]
      elements: 10
      spar: {width_m: 0.02, height_m: 0.005, material: aluminium}
      rigid_sections:
        - {node: 0, mass_kg: 0.02, cg_offset_m: [-0.066, 0, 0], inertia_kgm2: [5.04167e-06, 5.04167e-05, 4.5375e-05]}
        - {node: 1, mass_kg: 0.04, cg_offset_m: [-0.06237, 0, 0], inertia_kgm2: [4.03333e-05, 0.000121375, 8.1042e-05]}
        - {node: 2, mass_kg: 0.04, cg_offset_m: [-0.05874, 0, 0], inertia_kgm2: [4.03333e-05, 0.000112216, 7.18831e-05]}
        - {node: 3, mass_kg: 0.04, cg_offset_m: [-0.05511, 0, 0], inertia_kgm2: [4.03333e-05, 0.000103607, 6.32732e-05]}
        - {node: 4, mass_kg: 0.04, cg_offset_m: [-0.05148, 0, 0], inertia_kgm2: [4.03333e-05, 9.55456e-05, 5.52123e-05]}
        - {node: 5, mass_kg: 0.04, cg_offset_m: [-0.04785, 0, 0], inertia_kgm2: [4.03333e-05, 8.80338e-05, 4.77005e-05]}
        - {node: 6, mass_kg: 0.04, cg_offset_m: [-0.04422, 0, 0], inertia_kgm2: [4.03333e-05, 8.1071e-05, 4.07377e-05]}
        - {node: 7, mass_kg: 0.04, cg_offset_m: [-0.04059, 0, 0], inertia_kgm2: [4.03333e-05, 7.46573e-05, 3.43239e-05]}
        - {node: 8, mass_kg: 0.04, cg_offset_m: [-0.03696, 0, 0], inertia_kgm2: [4.03333e-05, 6.87925e-05, 2.84592e-05]}
        - {node: 9, mass_kg: 0.04, cg_offset_m: [-0.03333, 0, 0], inertia_kgm2: [4.03333e-05, 6.34769e-05, 2.31435e-05]}
        - {node: 10, mass_kg: 0.02, cg_offset_m: [-0.0297, 0, 0], inertia_kgm2: [5.04167e-06, 1.42301e-05, 9.18844e-06]}
      balance_masses:   # none fitted (mass 0): a place for the sizing to add one
        - {node: 9, mass_kg: 0.0, arm_m: 0.05}
  joints:
    - {unit: stabilizer, node: 0, parent: fin, parent_node: 10}   # clamped at the setting pivot
  hinges:
    - control: rudder
      parent: fin
      attachments:
        - {node: 0, parent_node: 1}
        - {node: 2, parent_node: 3, actuator_stiffness_nmprad: 60.0}   # second from the bottom
        - {node: 5, parent_node: 6}
        - {node: 8, parent_node: 9}
    - control: elevator
      parent: stabilizer
      attachments:
        - {node: 1, parent_node: 1}
        - {node: 3, parent_node: 3}
        - {node: 5, parent_node: 5, actuator_stiffness_nmprad: 25.0}   # third from the fin, z = 0.55 m
        - {node: 6, parent_node: 6}
        - {node: 7, parent_node: 7}
        - {node: 9, parent_node: 9}
        - {node: 10, parent_node: 10}
