# Written by hybrid-actuator-calibrate; SI units. See provenance.
name: terfenol_51mm_lvc623_calibrated
description: terfenol_51mm_lvc623 calibrated to terfenol_51mm_lvc623.csv by hybrid-actuator-calibrate
  0.1.0
source: fitted from terfenol_51mm_lvc623 (MODEL.md §4 "Terfenol-D pump (first prototype)", preset
  row terfenol_51mm_lvc623)
provenance:
  data: config/calibration/terfenol_51mm_lvc623.csv
  date: '2026-12-13'
  set:
    port_diameter: 0.003
    bulk_modulus: 250000000.0
    reed_damping: 0.5
    input_c1: 0.0005
    free_strain: 0.0012
    active_modulus: 15000000000.0
  step_s: 5.0e-06
  fitted:
    free_strain:
      start: 0.0012
      value: 0.0014170390002093425
      bounds:
      - 0.0008
      - 0.002
    active_modulus:
      start: 15000000000.0
      value: 21332595876.650127
      bounds:
      - 8000000000.0
      - 30000000000.0
    input_c1:
      start: 0.0005
      value: 0.0003729459249583241
      bounds:
      - 0.0002
      - 0.001
  rms_residual_start: 0.26576847078762883
  rms_residual_final: 0.03776861121785635
  points:
  - frequency_hz: 325.0
    load_kg: 0.0
    force_n: 0.0
    measured_m_s: 0.084
    simulated_m_s: 0.08635943393001684
  - frequency_hz: 325.0
    load_kg: 2.2681
    force_n: 0.0
    measured_m_s: 0.063
    simulated_m_s: 0.056098286625388516
  - frequency_hz: 325.0
    load_kg: 4.5362
    force_n: 0.0
    measured_m_s: 0.042
    simulated_m_s: 0.04811439673825164
  warnings: []
parameters:
  rated_voltage: 1.0
  free_strain: 0.0014170390002093425
  input_lag: 1.0e-05
  input_model: second_order
  input_polynomial:
  - 1.0
  input_gain: 1.05
  input_gain_dc: 1.1
  input_c2: 2.461e-07
  input_c1: 0.0003729459249583241
  active_length: 0.0508
  active_diameter: 0.0127
  active_modulus: 21332595876.650127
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
  port_diameter: 0.003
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
  bulk_modulus: 250000000.0
  bias_pressure: 0.0
  gas_stiffness_ratio: 0.001
  reed_modulus: 180000000000.0
  reed_density: 7800.0
  reed_length: 0.01143
  reed_width: 0.00508
  reed_thickness: 0.0001016
  reed_damping: 0.5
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
  directional_valve_diameter: 0.0
  directional_valve_cd: 0.64
  directional_valve_switch_time: 0.005
  directional_valve_port_volume: 4.0e-06
  directional_valve_transition_pressure: 10000.0
  lumps_port: 2
  lumps_tube: 8
  lumps_exit: 2
  lumps_return: 2
  realtime_step: 5.0e-06
