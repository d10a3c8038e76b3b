# Written by hybrid-actuator-calibrate; SI units. See provenance.
name: pmn_pt_calibrated
description: pmn_pt calibrated to pmn_pt.csv by hybrid-actuator-calibrate 0.1.0
source: fitted from pmn_pt (MODEL.md §4 "PMN-32%PT pump (second prototype) - the validated reference
  set")
provenance:
  data: config/calibration/pmn_pt.csv
  date: '2026-12-13'
  set:
    bulk_modulus: 1440000000.0
    reed_thickness: 0.000336
    reed_damping: 1.1
    chamber_length: 0.0006
    port_diameter: 0.0055
    discharge_loss: 150.0
    free_strain: 0.000827
  step_s: 5.0e-06
  fitted:
    free_strain:
      start: 0.000827
      value: 0.0007781775328967968
      bounds:
      - 0.0004
      - 0.0015
    discharge_loss:
      start: 150.0
      value: 146.58612531433113
      bounds:
      - 30.0
      - 400.0
  rms_residual_start: 0.029846670068806168
  rms_residual_final: 0.010408657243980976
  points:
  - frequency_hz: 800.0
    load_kg: 0.0
    force_n: 0.0
    measured_m_s: 0.3302
    simulated_m_s: 0.3342680493943371
  - frequency_hz: 800.0
    load_kg: 1.5979
    force_n: 0.0
    measured_m_s: 0.24765
    simulated_m_s: 0.23799860756043617
  - frequency_hz: 800.0
    load_kg: 3.1957
    force_n: 0.0
    measured_m_s: 0.1651
    simulated_m_s: 0.16590477752823357
  warnings: []
parameters:
  rated_voltage: 400.0
  free_strain: 0.0007781775328967968
  input_lag: 1.0e-05
  input_model: polynomial
  input_polynomial:
  - 7.831e-13
  - -1.179e-09
  - 4.972e-07
  - 4.297e-05
  - 0.9877
  active_length: 0.06
  active_diameter: 0.012
  active_modulus: 15000000000.0
  active_density: 7900.0
  piston_mass: 0.1044
  preload_stiffness: 1600000.0
  pump_damping_ratio: 0.01
  diaphragm_modulus: 180000000000.0
  diaphragm_thickness: 5.08e-05
  diaphragm_outer_radius: 0.01651
  diaphragm_poisson: 0.3
  chamber_diameter: 0.03175
  chamber_length: 0.0006
  cylinder_bore: 0.0142875
  rod_diameter: 0.00635
  cylinder_length: 0.07112
  dead_length: 0.005
  shaft_mass: 0.07
  static_friction: 13.36074
  dynamic_friction: 4.45374
  stiction_velocity: 0.001
  viscous_friction: 0.0
  port_diameter: 0.0055
  port_length: 0.0127
  discharge_inertance_length: 0.00254
  tube_diameter: 0.00508
  tube_length: 0.03556
  exit_diameter: 0.00508
  exit_length: 0.0127
  accumulator_diameter: 0.0127
  accumulator_length: 0.0127
  oil_density: 871.0
  viscosity: 3.15e-05
  bulk_modulus: 1440000000.0
  bias_pressure: 0.0
  gas_stiffness_ratio: 0.001
  reed_modulus: 200000000000.0
  reed_density: 7800.0
  reed_length: 0.00762
  reed_width: 0.007112
  reed_thickness: 0.000336
  reed_damping: 1.1
  reed_min_opening: 0.0001
  reed_open_pressure: 34475.0
  discharge_loss: 146.58612531433113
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
