# Written by hybrid-actuator-calibrate; SI units. See provenance.
name: terfenol_102mm_lvc5050_calibrated
description: terfenol_102mm_lvc5050 calibrated to terfenol_102mm_lvc5050.csv by hybrid-actuator-calibrate
  0.1.0
source: fitted from terfenol_102mm_lvc5050 (MODEL.md §4 "Terfenol-D pump (first prototype)", preset
  row terfenol_102mm_lvc5050)
provenance:
  data: config/calibration/terfenol_102mm_lvc5050.csv
  date: '2026-12-13'
  set:
    realtime_step: 1.0e-05
    reed_thickness: 0.000136
    bulk_modulus: 400000000.0
    reed_damping: 0.5
    port_diameter: 0.0043
    input_c2: 5.5e-08
    input_c1: 0.00019
    active_modulus: 45000000000.0
    discharge_loss: 80.0
    free_strain: 0.00035
  step_s: 1.0e-05
  fitted:
    free_strain:
      start: 0.00035
      value: 0.00033825819787823986
      bounds:
      - 0.0001
      - 0.0008
    discharge_loss:
      start: 80.0
      value: 80.3021017869762
      bounds:
      - 20.0
      - 300.0
  rms_residual_start: 0.008765949638806706
  rms_residual_final: 0.001444708029166825
  points:
  - frequency_hz: 525.0
    load_kg: 0.0
    force_n: 0.0
    measured_m_s: 0.09
    simulated_m_s: 0.08972252497757277
  - frequency_hz: 525.0
    load_kg: 4.5362
    force_n: 0.0
    measured_m_s: 0.045
    simulated_m_s: 0.04500436740046768
  warnings: []
parameters:
  rated_voltage: 1.0
  free_strain: 0.00033825819787823986
  input_lag: 1.0e-05
  input_model: second_order
  input_polynomial:
  - 1.0
  input_gain: 1.0
  input_gain_dc: 1.0
  input_c2: 5.5e-08
  input_c1: 0.00019
  active_length: 0.1016
  active_diameter: 0.0127
  active_modulus: 45000000000.0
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
  port_diameter: 0.0043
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
  bulk_modulus: 400000000.0
  bias_pressure: 0.0
  gas_stiffness_ratio: 0.001
  reed_modulus: 180000000000.0
  reed_density: 7800.0
  reed_length: 0.01143
  reed_width: 0.00508
  reed_thickness: 0.000136
  reed_damping: 0.5
  reed_min_opening: 0.0001
  reed_open_pressure: 20685.0
  discharge_loss: 80.3021017869762
  intake_loss: 10.0
  bend_loss: 0.75
  entry_loss: 0.75
  return_valve_diameter: 0.001
  return_valve_cd: 0.64
  return_valve_lag: 0.005
  return_valve_transition_pressure: 5000.0
  directional_valve_diameter: 0.0
  directional_valve_cd: 0.64
  directional_valve_switch_time: 0.005
  directional_valve_port_volume: 4.0e-06
  directional_valve_transition_pressure: 10000.0
  lumps_port: 2
  lumps_tube: 8
  lumps_exit: 2
  lumps_return: 2
  realtime_step: 1.0e-05
