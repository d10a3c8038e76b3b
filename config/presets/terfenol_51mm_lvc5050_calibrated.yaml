# Written by hybrid-actuator-calibrate; SI units. See provenance.
name: terfenol_51mm_lvc5050_calibrated
description: terfenol_51mm_lvc5050 calibrated to terfenol_51mm_lvc5050.csv by hybrid-actuator-calibrate
  0.1.0
source: fitted from terfenol_51mm_lvc5050 (MODEL.md §4 "Terfenol-D pump (first prototype)", preset
  row terfenol_51mm_lvc5050)
provenance:
  data: config/calibration/terfenol_51mm_lvc5050.csv
  date: '2026-12-13'
  fitted:
    reed_damping:
      start: 4.0
      value: 1.2286750244241373
      bounds:
      - 0.3
      - 4.0
    bulk_modulus:
      start: 68950000.0
      value: 212516084.6321594
      bounds:
      - 30000000.0
      - 600000000.0
    reed_thickness:
      start: 0.0001016
      value: 0.00018320189641323587
      bounds:
      - 5.0e-05
      - 0.0003
    port_diameter:
      start: 0.003048
      value: 0.0033379048028529938
      bounds:
      - 0.002
      - 0.008
    input_c2:
      start: 2.421e-07
      value: 3.2477352176983226e-08
      bounds:
      - 1.0e-08
      - 6.0e-07
  rms_residual_start: 0.33810843173847555
  rms_residual_final: 6.238913572555172e-05
  points:
  - frequency_hz: 500.0
    load_kg: 0.0
    force_n: 0.0
    measured_m_s: 0.098
    simulated_m_s: 0.09802027829271123
  warnings: []
parameters:
  rated_voltage: 1.0
  free_strain: 0.0016
  input_lag: 1.0e-05
  input_model: second_order
  input_polynomial:
  - 1.0
  input_gain: 1.03
  input_gain_dc: 1.03
  input_c2: 3.2477352176983226e-08
  input_c1: 0.000807
  active_length: 0.0508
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
  port_diameter: 0.0033379048028529938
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
  bulk_modulus: 212516084.6321594
  bias_pressure: 0.0
  gas_stiffness_ratio: 0.001
  reed_modulus: 180000000000.0
  reed_density: 7800.0
  reed_length: 0.01143
  reed_width: 0.00508
  reed_thickness: 0.00018320189641323587
  reed_damping: 1.2286750244241373
  reed_min_opening: 0.0001
  reed_open_pressure: 20685.0
  discharge_loss: 15.0
  intake_loss: 10.0
  bend_loss: 0.75
  entry_loss: 0.75
  return_valve_diameter: 0.001
  return_valve_cd: 0.64
  return_valve_lag: 0.005
  return_valve_transition_pressure: 5000.0
  lumps_port: 2
  lumps_tube: 8
  lumps_exit: 2
  lumps_return: 2
  realtime_step: 1.0e-05  # s, the step this fit was simulated at (pinned)
