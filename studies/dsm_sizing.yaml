# The main job: minimum-mass sizing of the calibrated reference T-tail
# (models/dsm_ttail_calibrated.yaml) to requirements in the form CS 25.629 states them: the
# nominal configuration flutter-free to 1.15 V_D with a damping margin on every branch up to
# V_D, and each failure of the flutter-prevention system -- an actuator disconnected down to a
# residual stiffness -- flutter-free to V_D, over a 3 x 3 envelope of angle of attack and
# stabilizer setting.
#
# V_D = 12 m/s: the baseline misses the nominal requirement (on the sizing's 24 modes its
# lowest critical speed is 13.07 m/s, fin torsion with fin bending at alpha +4 / phi_st +6 deg,
# against 1.15 V_D = 13.8 m/s) and meets the failure cases' V_D (13.04 and 13.50 m/s with the
# elevator or the rudder actuator disconnected); the DSM's critical speeds over the envelope
# span 13-21 m/s, so the requirement is one a sizing of this model can meet by redistributing
# its stiffness rather than by rebuilding it.
#
# Nine physical variables on the calibrated model's explicit sections and masses: the wall
# thickness of the fin's root and tip boxes and of the stabilizer's box (every stiffness and
# the mass scale together), the two actuator springs, the two balance masses, and a ballast
# at the stabilizer tip with its chordwise position.  SLSQP, IPOPT and SCP size on the
# initial geometry; SLSQP again with the static aeroelastic deformation included, from its
# initial-geometry optimum.  case_costs sizes once more without each failure case (SLSQP,
# initial geometry), so that the report states what each case costs in mass.  Every optimum
# is re-analysed at its active points on 32 modes and on lattices refined twice and four
# times (outputs below): the report says whether it still meets each requirement.
name: dsm_sizing
description: minimum mass of the calibrated reference T-tail, 1.15 V_D nominal and V_D with an actuator disconnected, V_D = 12 m/s
model: models/dsm_ttail_calibrated.yaml
analysis:
  kind: sizing
  dive_speed_mps: 12.0            # V_D; the nominal margin is the rule's 15 %
  # "a proper margin of stability at all speeds up to V_D": every branch's total damping ratio
  # at least 0.008 at 6 speeds up to V_D, 2 m/s apart (the model's structural damping is 0.01,
  # so AC 25.629-1B's 0.015 is out of reach of any design; the baseline keeps 0.0097): a
  # constraint of the initial-geometry runs, assessed on the deformed optimum, and verified
  # on the optimum checks' 40-speed grids (V_D on them) on 32 modes and the refined lattices.
  # Six speeds, not twelve: the initial-geometry drivers took 6.2 minutes with twelve, 4.7
  # with six, the same optima and the same lowest damping at V_D
  damping_margin: 0.008
  damping_speeds: 6
  alpha_deg: [-4.0, 0.0, 4.0]
  phi_st_deg: [-6.0, 0.0, 6.0]
  drivers: [slsqp, ipopt, scp]
  deformed_drivers: [slsqp]
  basis_updates: 12
  variables:
    - {name: fin_root_wall, section_scale: ["structure.units.fin.spar[0]", "structure.units.fin.spar[1]"], law: wall_thickness, min: 0.5, max: 4.0}
    - {name: fin_tip_wall, section_scale: ["structure.units.fin.spar[2]", "structure.units.fin.spar[3]", "structure.units.fin.spar[4]"], law: wall_thickness, min: 0.5, max: 4.0}
    - {name: stabilizer_wall, section_scale: ["structure.units.stabilizer.spar[*]"], law: wall_thickness, min: 0.5, max: 4.0}
    - {name: rudder_actuator, path: "structure.hinges.rudder.attachments[1].actuator_stiffness_nmprad", min: 2.0, max: 500.0}
    - {name: elevator_actuator, path: "structure.hinges.elevator.attachments[2].actuator_stiffness_nmprad", min: 0.2, max: 100.0}
    - {name: rudder_balance, path: "structure.units.rudder.balance_masses[0].mass_kg", min: 0.0, max: 0.3}
    - {name: elevator_balance, path: "structure.units.elevator.balance_masses[0].mass_kg", min: 0.0, max: 0.3}
    - {name: stabilizer_tip_ballast, path: "structure.units.stabilizer.rigid_sections[10].mass_kg", min: 0.001, max: 0.3}
    - {name: stabilizer_tip_ballast_position, path: "structure.units.stabilizer.rigid_sections[10].cg_offset_m[0]", min: -0.1, max: 0.1}
  failure_cases:
    # an actuator disconnected: the hinge held only by a residual stiffness (a free hinge
    # would leave the control a mechanism without a frequency)
    - {name: elevator_actuator_disconnected, changes: {"structure.hinges.elevator.attachments[2].actuator_stiffness_nmprad": 0.05}}
    - {name: rudder_actuator_disconnected, changes: {"structure.hinges.rudder.attachments[1].actuator_stiffness_nmprad": 0.5}}
  case_costs: true
settings:
  # 24 Ritz modes: on 16 the reduced model of the calibrated T-tail misjudged a pass's
  # optimum by up to 18 % in critical speed and the passes cycled
  n_modes: 24
executor:
  workers: 2
outputs:
  convergence_mesh:
    refinements: [1, 2, 4]
  convergence_modes: 32
