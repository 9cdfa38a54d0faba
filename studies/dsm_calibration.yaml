# Calibration of the reference T-tail DSM to the paper's published numbers (issue 6): the
# "Theory" columns of Tables 1-3 (every frequency within 5 %, in the same order and with the same
# symmetric/antisymmetric description) and the static vertical tip displacement of the
# stabilizer at phi_st = 12 deg, 25.5 m/s: 216 mm.
# The searched numbers are factors on groups of fields of models/dsm_ttail_sections.yaml (the
# representative model with explicit spar sections); each keeps its group's distribution.
# Stage 1 (guided): each frequency moves the one parameter that mainly sets it (`tuned_by`);
# stage 2: least squares on all of them, frequencies and mode content together.  The CG
# offsets of stabilizer and elevator sections are searched too: they set how strongly bending,
# torsion and elevator rotation couple.
# Frequencies cannot see a factor on every stiffness and every mass together ("overall"), so
# the static deflection sets that one afterwards.
name: dsm_calibration
description: calibration of the reference T-tail to the paper's Tables 1-3 and the 216 mm static deflection
model: models/dsm_ttail_sections.yaml
analysis:
  kind: calibration
  n_modes: 24
  max_evaluations: 60
  parameters:
  - name: fin_EI_flap_root
    scale:
    - structure.units.fin.spar[0].EI_flap_Nm2
    - structure.units.fin.spar[1].EI_flap_Nm2
    min: 0.1
    max: 10.0
  - name: fin_EI_flap_tip
    scale:
    - structure.units.fin.spar[2].EI_flap_Nm2
    - structure.units.fin.spar[3].EI_flap_Nm2
    - structure.units.fin.spar[4].EI_flap_Nm2
    min: 0.1
    max: 10.0
  - name: fin_EI_chord
    scale:
    - structure.units.fin.spar[*].EI_chord_Nm2
    min: 0.1
    max: 40.0
  - name: fin_GJ
    scale:
    - structure.units.fin.spar[*].GJ_Nm2
    min: 0.1
    max: 10.0
  - name: fin_masses
    scale:
    - structure.units.fin.rigid_sections[0].mass_kg
    - structure.units.fin.rigid_sections[1].mass_kg
    - structure.units.fin.rigid_sections[2].mass_kg
    - structure.units.fin.rigid_sections[3].mass_kg
    - structure.units.fin.rigid_sections[4].mass_kg
    - structure.units.fin.rigid_sections[5].mass_kg
    - structure.units.fin.rigid_sections[6].mass_kg
    - structure.units.fin.rigid_sections[7].mass_kg
    - structure.units.fin.rigid_sections[8].mass_kg
    - structure.units.fin.rigid_sections[9].mass_kg
    - structure.units.fin.rigid_sections[0].inertia_kgm2[*]
    - structure.units.fin.rigid_sections[1].inertia_kgm2[*]
    - structure.units.fin.rigid_sections[2].inertia_kgm2[*]
    - structure.units.fin.rigid_sections[3].inertia_kgm2[*]
    - structure.units.fin.rigid_sections[4].inertia_kgm2[*]
    - structure.units.fin.rigid_sections[5].inertia_kgm2[*]
    - structure.units.fin.rigid_sections[6].inertia_kgm2[*]
    - structure.units.fin.rigid_sections[7].inertia_kgm2[*]
    - structure.units.fin.rigid_sections[8].inertia_kgm2[*]
    - structure.units.fin.rigid_sections[9].inertia_kgm2[*]
    min: 0.1
    max: 10.0
  - name: junction_mass
    scale:
    - structure.units.fin.rigid_sections[10].mass_kg
    min: 0.1
    max: 10.0
  - name: junction_roll_inertia
    scale:
    - structure.units.fin.rigid_sections[10].inertia_kgm2[0]
    min: 0.1
    max: 10.0
  - name: junction_yaw_inertia
    scale:
    - structure.units.fin.rigid_sections[10].inertia_kgm2[1]
    min: 0.1
    max: 10.0
  - name: junction_pitch_inertia
    scale:
    - structure.units.fin.rigid_sections[10].inertia_kgm2[2]
    min: 0.1
    max: 10.0
  - name: stab_EI_flap_root
    scale:
    - structure.units.stabilizer.spar[0].EI_flap_Nm2
    - structure.units.stabilizer.spar[1].EI_flap_Nm2
    min: 0.1
    max: 10.0
  - name: stab_EI_flap_tip
    scale:
    - structure.units.stabilizer.spar[2].EI_flap_Nm2
    - structure.units.stabilizer.spar[3].EI_flap_Nm2
    - structure.units.stabilizer.spar[4].EI_flap_Nm2
    min: 0.02
    max: 10.0
  - name: stab_EI_chord_root
    scale:
    - structure.units.stabilizer.spar[0].EI_chord_Nm2
    - structure.units.stabilizer.spar[1].EI_chord_Nm2
    min: 0.1
    max: 10.0
  - name: stab_EI_chord_tip
    scale:
    - structure.units.stabilizer.spar[2].EI_chord_Nm2
    - structure.units.stabilizer.spar[3].EI_chord_Nm2
    - structure.units.stabilizer.spar[4].EI_chord_Nm2
    min: 0.1
    max: 10.0
  - name: stab_GJ
    scale:
    - structure.units.stabilizer.spar[*].GJ_Nm2
    min: 0.7
    max: 10.0
  - name: stab_inner_masses
    scale:
    - structure.units.stabilizer.rigid_sections[0].mass_kg
    - structure.units.stabilizer.rigid_sections[1].mass_kg
    - structure.units.stabilizer.rigid_sections[2].mass_kg
    - structure.units.stabilizer.rigid_sections[3].mass_kg
    - structure.units.stabilizer.rigid_sections[0].inertia_kgm2[*]
    - structure.units.stabilizer.rigid_sections[1].inertia_kgm2[*]
    - structure.units.stabilizer.rigid_sections[2].inertia_kgm2[*]
    - structure.units.stabilizer.rigid_sections[3].inertia_kgm2[*]
    min: 0.1
    max: 10.0
  - name: stab_mid_masses
    scale:
    - structure.units.stabilizer.rigid_sections[4].mass_kg
    - structure.units.stabilizer.rigid_sections[5].mass_kg
    - structure.units.stabilizer.rigid_sections[6].mass_kg
    - structure.units.stabilizer.rigid_sections[7].mass_kg
    - structure.units.stabilizer.rigid_sections[4].inertia_kgm2[*]
    - structure.units.stabilizer.rigid_sections[5].inertia_kgm2[*]
    - structure.units.stabilizer.rigid_sections[6].inertia_kgm2[*]
    - structure.units.stabilizer.rigid_sections[7].inertia_kgm2[*]
    min: 0.1
    max: 10.0
  - name: stab_outer_masses
    scale:
    - structure.units.stabilizer.rigid_sections[8].mass_kg
    - structure.units.stabilizer.rigid_sections[9].mass_kg
    - structure.units.stabilizer.rigid_sections[10].mass_kg
    - structure.units.stabilizer.rigid_sections[8].inertia_kgm2[*]
    - structure.units.stabilizer.rigid_sections[9].inertia_kgm2[*]
    - structure.units.stabilizer.rigid_sections[10].inertia_kgm2[*]
    min: 0.1
    max: 10.0
  - name: stab_yaw_inertia
    scale:
    - structure.units.stabilizer.rigid_sections[*].inertia_kgm2[1]
    min: 0.1
    max: 10.0
  - name: stab_pitch_inertia
    scale:
    - structure.units.stabilizer.rigid_sections[*].inertia_kgm2[2]
    min: 0.1
    max: 10.0
  - name: elevator_GJ
    scale:
    - structure.units.elevator.spar[*].GJ_Nm2
    min: 0.1
    max: 10.0
  - name: elevator_EI
    scale:
    - structure.units.elevator.spar[*].EI_flap_Nm2
    - structure.units.elevator.spar[*].EI_chord_Nm2
    min: 0.1
    max: 10.0
  - name: elevator_masses
    scale:
    - structure.units.elevator.rigid_sections[0].mass_kg
    - structure.units.elevator.rigid_sections[1].mass_kg
    - structure.units.elevator.rigid_sections[2].mass_kg
    - structure.units.elevator.rigid_sections[3].mass_kg
    - structure.units.elevator.rigid_sections[4].mass_kg
    - structure.units.elevator.rigid_sections[5].mass_kg
    - structure.units.elevator.rigid_sections[6].mass_kg
    - structure.units.elevator.rigid_sections[7].mass_kg
    - structure.units.elevator.rigid_sections[8].mass_kg
    - structure.units.elevator.rigid_sections[9].mass_kg
    - structure.units.elevator.rigid_sections[10].mass_kg
    - structure.units.elevator.rigid_sections[0].inertia_kgm2[*]
    - structure.units.elevator.rigid_sections[1].inertia_kgm2[*]
    - structure.units.elevator.rigid_sections[2].inertia_kgm2[*]
    - structure.units.elevator.rigid_sections[3].inertia_kgm2[*]
    - structure.units.elevator.rigid_sections[4].inertia_kgm2[*]
    - structure.units.elevator.rigid_sections[5].inertia_kgm2[*]
    - structure.units.elevator.rigid_sections[6].inertia_kgm2[*]
    - structure.units.elevator.rigid_sections[7].inertia_kgm2[*]
    - structure.units.elevator.rigid_sections[8].inertia_kgm2[*]
    - structure.units.elevator.rigid_sections[9].inertia_kgm2[*]
    - structure.units.elevator.rigid_sections[10].inertia_kgm2[*]
    min: 0.1
    max: 10.0
  - name: elevator_actuator
    path: structure.hinges.elevator.attachments[2].actuator_stiffness_nmprad
    min: 0.1
    max: 40.0
  - name: elevator_cg_offset
    scale:
    - structure.units.elevator.rigid_sections[*].cg_offset_m[0]
    min: 0.1
    max: 2.0
  - name: stab_cg_offset
    scale:
    - structure.units.stabilizer.rigid_sections[*].cg_offset_m[0]
    min: 0.1
    max: 3.0
  - name: overall
    scale:
    - structure.units.fin.spar[*].EA_N
    - structure.units.fin.spar[*].EI_flap_Nm2
    - structure.units.fin.spar[*].EI_chord_Nm2
    - structure.units.fin.spar[*].GJ_Nm2
    - structure.units.fin.spar[*].mass_per_length_kgpm
    - structure.units.fin.spar[*].polar_inertia_per_length_kgm
    - structure.units.stabilizer.spar[*].EA_N
    - structure.units.stabilizer.spar[*].EI_flap_Nm2
    - structure.units.stabilizer.spar[*].EI_chord_Nm2
    - structure.units.stabilizer.spar[*].GJ_Nm2
    - structure.units.stabilizer.spar[*].mass_per_length_kgpm
    - structure.units.stabilizer.spar[*].polar_inertia_per_length_kgm
    - structure.units.elevator.spar[*].EA_N
    - structure.units.elevator.spar[*].EI_flap_Nm2
    - structure.units.elevator.spar[*].EI_chord_Nm2
    - structure.units.elevator.spar[*].GJ_Nm2
    - structure.units.elevator.spar[*].mass_per_length_kgpm
    - structure.units.elevator.spar[*].polar_inertia_per_length_kgm
    - structure.units.rudder.spar.EA_N
    - structure.units.rudder.spar.EI_flap_Nm2
    - structure.units.rudder.spar.EI_chord_Nm2
    - structure.units.rudder.spar.GJ_Nm2
    - structure.units.rudder.spar.mass_per_length_kgpm
    - structure.units.rudder.spar.polar_inertia_per_length_kgm
    - structure.units.fin.rigid_sections[*].mass_kg
    - structure.units.fin.rigid_sections[*].inertia_kgm2[*]
    - structure.units.rudder.rigid_sections[*].mass_kg
    - structure.units.rudder.rigid_sections[*].inertia_kgm2[*]
    - structure.units.stabilizer.rigid_sections[*].mass_kg
    - structure.units.stabilizer.rigid_sections[*].inertia_kgm2[*]
    - structure.units.elevator.rigid_sections[*].mass_kg
    - structure.units.elevator.rigid_sections[*].inertia_kgm2[*]
    - structure.units.rudder.balance_masses[*].mass_kg
    - structure.units.elevator.balance_masses[*].mass_kg
    - structure.hinges.rudder.attachments[1].actuator_stiffness_nmprad
    - structure.hinges.elevator.attachments[2].actuator_stiffness_nmprad
    min: 0.05
    max: 20.0
  frequencies:
  - symmetry: antisymmetric
    description: bending of fin
    frequency_hz: 0.916
    tuned_by: fin_EI_flap_root
    tuned_power: 0.5
  - symmetry: antisymmetric
    description: torsion of fin
    frequency_hz: 1.46
    tuned_by: fin_GJ
    tuned_power: 0.5
  - symmetry: antisymmetric
    description: bending of fin
    frequency_hz: 3.18
    tuned_by: fin_EI_flap_tip
    tuned_power: 0.5
  - symmetry: antisymmetric
    description: in-plane of stabilizer
    frequency_hz: 7.48
    tuned_by: junction_yaw_inertia
    tuned_power: -0.5
  - symmetry: antisymmetric
    description: bending of stabilizer
    frequency_hz: 8.83
    tuned_by: junction_roll_inertia
    tuned_power: -0.5
  - symmetry: antisymmetric
    description: torsion of stabilizer
    frequency_hz: 11.8
    tuned_by: stab_GJ
    tuned_power: 0.5
  - symmetry: symmetric
    description: in-plane of fin
    frequency_hz: 1.83
    tuned_by: fin_EI_chord
    tuned_power: 0.5
  - symmetry: symmetric
    description: in-plane of stabilizer
    frequency_hz: 2.56
    tuned_by: stab_EI_chord_root
    tuned_power: 0.5
  - symmetry: symmetric
    description: bending of stabilizer
    frequency_hz: 4.42
    tuned_by: stab_EI_flap_root
    tuned_power: 0.5
  - symmetry: symmetric
    description: in-plane of stabilizer
    frequency_hz: 10.3
    tuned_by: stab_EI_chord_tip
    tuned_power: 0.5
  - symmetry: symmetric
    description: bending of stabilizer
    frequency_hz: 11.5
    tuned_by: stab_EI_flap_tip
    tuned_power: 0.5
  - symmetry: symmetric
    description: torsion of stabilizer
    frequency_hz: 11.9
    tuned_by: stab_pitch_inertia
    tuned_power: -0.5
  - symmetry: symmetric
    description: rotation of elevator
    frequency_hz: 10.55
    tuned_by: elevator_actuator
    tuned_power: 0.5
  - symmetry: symmetric
    description: torsion of elevator
    frequency_hz: 19.2
  - symmetry: symmetric
    description: torsion of elevator
    frequency_hz: 18.4
    configuration:
      structure.hinges.elevator.attachments[2].actuator_stiffness_nmprad: 0.0
    tuned_by: elevator_GJ
    tuned_power: 0.5
  static:
    speed_mps: 25.5
    alpha_deg: 0.0
    phi_st_deg: 12.0
    surface: stabilizer_right
    component: dy_m
    target_m: 0.216
    method: full   # all FE DOFs: 20 modes left it 4 % stiff (216 vs 225.8 mm)
    fit_by: overall
  guided_steps: 40
  guided_damping: 0.5
settings:
  n_modes: 20
  mesh_refinement: 4   # the static target is met on the converged lattice (and all FE DOFs)
