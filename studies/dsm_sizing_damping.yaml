# The damping margin of CS 25.629(b)(1), "a proper margin of stability at all speeds up to
# V_D", as a constraint: the representative T-tail of dsm_sizing_representative.yaml sized
# flutter-free to V_D = 23.1 m/s with every branch's damping ratio at least 0.009 up to V_D
# (the structural damping is 0.01), one aggregated constraint per envelope point beside the
# critical-speed ones.  (With the requirement at 1.05 V_D this T-tail's steep flutter onset
# leaves every branch damped above 0.01 at V_D: the margin would not bind.)  The damping
# margin is on the initial geometry (no deformed drivers).
name: dsm_sizing_damping
description: minimum mass of the representative T-tail, flutter-free to V_D = 23.1 m/s with a damping margin of 0.009 up to V_D
model: models/dsm_ttail.yaml
analysis:
  kind: sizing
  target_speed_mps: 23.1
  margin: 0.0
  alpha_deg: [-4.0, 0.0, 4.0]
  phi_st_deg: [-6.0, 0.0, 6.0]
  # trust-constr is available too; on these 8 variables it needs several hundred evaluations
  # and stops short of the optimum within its budget (see the benchmarks in docs/guide.md)
  drivers: [slsqp, scp]
  # every branch damped at least 0.009 (structural 0.01) at 12 speeds up to V_D
  damping_margin: 0.009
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
