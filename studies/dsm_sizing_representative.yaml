# Minimum-mass sizing of the reference T-tail against antisymmetric flutter (issue 8).
# Eight design variables (spar sections of fin and stabilizer, the rudder and elevator
# actuator springs, balance masses on both controls); the requirement holds at every point
# of a 3 x 3 envelope of angle of attack and stabilizer setting.  The baseline model misses
# it (lowest critical speed about 17.7 m/s at alpha +4, phi_st +6 deg).  Three drivers size on
# the initial geometry; SLSQP sizes again with the static aeroelastic deformation included,
# and the report compares the two optima.  The sizing runs on the model file's lattice; each
# optimum is checked on refined lattices afterwards (outputs.convergence_mesh).
name: dsm_sizing_representative
description: minimum-mass sizing of the reference T-tail, V_f >= 1.05 x 22 m/s over alpha x phi_st
model: models/dsm_ttail.yaml
analysis:
  kind: sizing
  target_speed_mps: 22.0
  margin: 0.05
  alpha_deg: [-4.0, 0.0, 4.0]
  phi_st_deg: [-6.0, 0.0, 6.0]
  # trust-constr is available too; on these 8 variables it needs several hundred evaluations
  # and stops short of the optimum within its budget (see the benchmarks in docs/guide.md)
  drivers: [slsqp, ipopt, scp]
  deformed_drivers: [slsqp]
  basis_updates: 12
  variables:
    - {name: fin_spar_width, path: structure.units.fin.spar.width_m, min: 0.03, max: 0.2}
    - {name: fin_spar_height, path: structure.units.fin.spar.height_m, min: 0.004, max: 0.015}
    - {name: stab_spar_width, path: structure.units.stabilizer.spar.width_m, min: 0.02, max: 0.12}
    - {name: stab_spar_height, path: structure.units.stabilizer.spar.height_m, min: 0.005, max: 0.02}
    - {name: rudder_actuator, path: "structure.hinges.rudder.attachments[1].actuator_stiffness_nmprad", min: 5.0, max: 500.0}
    - {name: elevator_actuator, path: "structure.hinges.elevator.attachments[2].actuator_stiffness_nmprad", min: 5.0, max: 500.0}
    - {name: rudder_balance, path: "structure.units.rudder.balance_masses[0].mass_kg", min: 0.0, max: 0.3}
    - {name: elevator_balance, path: "structure.units.elevator.balance_masses[0].mass_kg", min: 0.0, max: 0.3}
settings:
  n_modes: 16
executor:
  workers: 2
outputs:
  # every optimum at its active points on the sizing's lattice, twice and four times the
  # panels (the envelope's converged lattice) and on 32 modes: does it still clear the
  # requirement?
  convergence_mesh:
    refinements: [1, 2, 4]
  convergence_modes: 32
