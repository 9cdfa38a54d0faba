# Aerodynamic surfaces of a representative T-tail (the scale of the paper's dynamically similar
# model; the full structural model and its calibration come with the reference-model issue).
# Fin: 1.0 m high, root chord 1.0 m, tip chord 0.6 m (mean 0.8 m), leading-edge sweep 35 deg.
# Stabilizer: half-span 1.1 m, root chord 0.55 m, taper 0.45, leading-edge sweep 30 deg, on the
# fin tip, turned by the setting angle phi_st about a z-parallel pivot near the fin tip.
# Rudder and elevators: 30 % chord.
name: ttail_aero
description: representative T-tail surfaces (fin + rudder, stabilizer halves + elevators)
reference:
  area_m2: 1.3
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
    panels: {chordwise: 6, spanwise: 10, spanwise_spacing: cosine}
    controls:
      - {name: rudder, hinge_chord_fraction: 0.7, span_start: 0.05, span_end: 0.95}
  - name: stabilizer
    mirror: true
    sections:
      - leading_edge_m: [-0.75, 1.0, 0.0]
        chord_m: 0.55
      - leading_edge_m: [-1.3851, 1.0, 1.1]   # tan(30 deg) * 1.1 m behind the root
        chord_m: 0.2475
    panels: {chordwise: 6, spanwise: 10, spanwise_spacing: cosine}
    controls:
      - {name: elevator, hinge_chord_fraction: 0.7, span_start: 0.05, span_end: 1.0}   # starts outboard of the fin fairing
    setting:
      pivot_m: [-1.0, 1.0, 0.0]
      axis: [0.0, 0.0, 1.0]
      angle_deg: 0.0
junctions:
# The fin's tip follows the stabilizer's root chord at every setting (the fairing): the
# lattice stays watertight as the stabilizer turns (docs/guide.md, "The T-junction").
- surface: fin
  edge: tip
  meets: stabilizer
  meets_edge: root
  fairing_span_fraction: 0.05
