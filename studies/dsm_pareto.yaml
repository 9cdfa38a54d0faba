# Pareto fronts of the reference T-tail (issue 9): the minimum mass that each required
# flutter speed costs, and what a softer elevator actuator costs at the sizing study's
# requirement (1.05 x 22 m/s).  Same eight design variables and 3 x 3 envelope of angle of
# attack and stabilizer setting as dsm_sizing.yaml; every front point is an SLSQP sizing run
# on the initial geometry, warm-started from the harder neighbour's optimum, two chains per
# front in parallel.  The baseline design (14.93 kg, lowest critical speed 17.65 m/s) is
# marked on the front plot.
name: dsm_pareto
description: minimum mass against required flutter speed and against elevator actuator stiffness
model: models/dsm_ttail.yaml
analysis:
  kind: pareto
  alpha_deg: [-4.0, 0.0, 4.0]
  phi_st_deg: [-6.0, 0.0, 6.0]
  required_speeds_mps: [18.0, 19.0, 20.0, 21.0, 22.0, 23.0, 24.0, 25.0, 26.0]
  target_speed_mps: 22.0
  margin: 0.05
  actuator_sweep:
    variables: [elevator_actuator]
    max_nmprad: [8.0, 12.0, 16.0, 20.0, 25.0, 30.0]
  driver: slsqp
  geometry: initial
  chains: 2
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
  # the optimum of every front point at its active points on the front's lattice, twice and
  # four times the panels and on 32 modes: does it still clear its requirement?
  convergence_mesh:
    refinements: [1, 2, 4]
  convergence_modes: 32
