# Written by hybrid-actuator-calibrate; SI units. See provenance.
name: pmn_pt_300v_calibrated
description: pmn_pt_300v calibrated to pmn_pt_300v.csv by hybrid-actuator-calibrate 0.1.0
source: fitted from pmn_pt_300v (MODEL.md §4 "Input, 300 V rating (pmn_pt_300v)"; everything else
  as pmn_pt")
provenance:
  data: config/calibration/pmn_pt_300v.csv
  date: '2026-12-13'
  fitted:
    reed_damping:
      start: 4.0
      value: 0.6614868344613352
      bounds:
      - 0.3
      - 4.0
    bulk_modulus:
      start: 344750000.0
      value: 2295794937.3811064
      bounds:
      - 200000000.0
      - 3000000000.0
    reed_thickness:
      start: 0.000127
      value: 0.00013398659315173758
      bounds:
      - 0.0001
      - 0.0004
    port_diameter:
      start: 0.00381
      value: 0.003494848780386959
      bounds:
      - 0.003
      - 0.01
    free_strain:
      start: 0.0009
      value: 0.0004160366711451474
      bounds:
      - 0.0002
      - 0.0015
  rms_residual_start: 0.12816018593202222
  rms_residual_final: 5.023857465136028e-05
  points:
  - frequency_hz: 600.0
    load_kg: 0.0
    force_n: 0.0
    measured_m_s: 0.2235
    simulated_m_s: 0.22353175848891094
  warnings: []
parameters:
  rated_voltage: 300.0
  free_strain: 0.0004160366711451474
  input_lag: 1.0e-05
  input_model: polynomial
  input_polynomial:
  - 2.015e-13
  - 3.109e-10
  - -4.831e-07
  - 0.0001789
  - 0.9819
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
  chamber_length: 0.00254
  cylinder_bore: 0.0142875
  rod_diameter: 0.00635
  cylinder_length: 0.07112
  dead_length: 0.005
  shaft_mass: 0.07
  static_friction: 13.36074
  dynamic_friction: 4.45374
  stiction_velocity: 0.001
  viscous_friction: 0.0
  port_diameter: 0.003494848780386959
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
  bulk_modulus: 2295794937.3811064
  bias_pressure: 0.0
  gas_stiffness_ratio: 0.001
  reed_modulus: 200000000000.0
  reed_density: 7800.0
  reed_length: 0.00762
  reed_width: 0.007112
  reed_thickness: 0.00013398659315173758
  reed_damping: 0.6614868344613352
  reed_min_opening: 0.0001
  reed_open_pressure: 34475.0
  discharge_loss: 15.0
  intake_loss: 10.0
  bend_loss: 0.75
  entry_loss: 0.75
  lumps_port: 2
  lumps_tube: 8
  lumps_exit: 2
  lumps_return: 2
  realtime_step: 5.0e-06  # s, the step this fit was simulated at (pinned)
