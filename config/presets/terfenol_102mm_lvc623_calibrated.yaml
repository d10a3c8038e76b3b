# Written by hybrid-actuator-calibrate; SI units. See provenance.
name: terfenol_102mm_lvc623_calibrated
description: terfenol_102mm_lvc623 calibrated to terfenol_102mm_lvc623.csv by hybrid-actuator-calibrate
  0.1.0
source: fitted from terfenol_102mm_lvc623 (MODEL.md §4 "Terfenol-D pump (first prototype)", preset
  row terfenol_102mm_lvc623)
provenance:
  data: config/calibration/terfenol_102mm_lvc623.csv
  date: '2026-12-13'
  fitted:
    reed_damping:
      start: 4.0
      value: 1.208274851850962
      bounds:
      - 0.3
      - 4.0
    bulk_modulus:
      start: 68950000.0
      value: 73802435.2968382
      bounds:
      - 30000000.0
      - 600000000.0
    reed_thickness:
      start: 0.0001016
      value: 0.0001360254508920443
      bounds:
      - 5.0e-05
      - 0.0003
    port_diameter:
      start: 0.003048
      value: 0.0034849351721379916
      bounds:
      - 0.002
      - 0.008
    free_strain:
      start: 0.0016
      value: 0.0008055937051831855
      bounds:
      - 0.0005
      - 0.0024
  rms_residual_start: 0.42686935472534143
  rms_residual_final: 0.001420421758516742
  points:
  - frequency_hz: 350.0
    load_kg: 0.0
    force_n: 0.0
    measured_m_s: 0.088
    simulated_m_s: 0.08795510261121851
  - frequency_hz: 350.0
    load_kg: 4.5362
    force_n: 0.0
    measured_m_s: 0.044
    simulated_m_s: 0.0443275659988238
  warnings: []
parameters:
  rated_voltage: 1.0
  free_strain: 0.0008055937051831855
  input_lag: 1.0e-05
  input_model: second_order
  input_polynomial:
  - 1.0
  input_gain: 1.0
  input_gain_dc: 1.02
  input_c2: 1.142e-07
  input_c1: 0.00067
  active_length: 0.1016
  active_diameter: 0.0127
  active_modulus: 30000000000.0
  active_density: 9250.0
  piston_mass: 0.2
  preload_stiffness: 10800000.0
  pump_damping_ratio: 0.01
  diaphragm_modulus: 180000000000.0
  diaphragm_thickness: 5.08e-05
  diaphragm_outer_radius: 0.019685
  diaphragm_poisson: 0.3
  chamber_diameter: 0.0381
  chamber_length: 0.0005
  cylinder_bore: 0.01905
  rod_diameter: 0.00635
  cylinder_length: 0.0508
  dead_length: 0.005
  shaft_mass: 0.1
  static_friction: 13.36074
  dynamic_friction: 4.45374
  stiction_velocity: 0.001
  viscous_friction: 0.0
  port_diameter: 0.0034849351721379916
  port_length: 0.0127
  discharge_inertance_length: 0.00508
  tube_diameter: 0.00508
  tube_length: 0.04318
  exit_diameter: 0.006604
  exit_length: 0.0127
  accumulator_diameter: 0.0127
  accumulator_length: 0.0127
  oil_density: 860.0
  viscosity: 2.1e-05
  bulk_modulus: 73802435.2968382
  bias_pressure: 0.0
  gas_stiffness_ratio: 0.001
  reed_modulus: 180000000000.0
  reed_density: 7800.0
  reed_length: 0.01143
  reed_width: 0.00508
  reed_thickness: 0.0001360254508920443
  reed_damping: 1.208274851850962
  reed_min_opening: 0.0001
  reed_open_pressure: 20685.0
  discharge_loss: 15.0
  intake_loss: 10.0
  bend_loss: 0.75
  entry_loss: 0.75
  lumps_port: 2
  lumps_tube: 8
  lumps_exit: 2
  lumps_return: 2
  realtime_step: 1.0e-05  # s, the step this fit was simulated at (pinned)
