name: terfenol_51mm_lvc623
description: >-
  Terfenol-D magnetostrictive pump (first prototype), 2 in (51 mm) rod, LVC623
  amplifier and coil. Reference set of the published model; it does not reproduce the
  measured prototype (MODEL.md §5b) - use the calibrated presets for that.
source: MODEL.md §4 "Terfenol-D pump (first prototype)", preset row terfenol_51mm_lvc623
# SI units throughout; inch/psi figures converted with 1 in = 25.4 mm, 1 psi = 6895 Pa,
# 1 lbf = 0.454*9.81 N as in the original code. The rod is current driven: V is on the
# rated scale (1 = the drive that gives the free strain), so rated_voltage is 1.
parameters:
  rated_voltage: 1.0              # rated scale, see above
  free_strain: 1.6e-3             # 1600 ppm
  input_lag: 1.0e-5               # s
  input_model: second_order       # G_ac = K / sqrt((1 - c2 w^2)^2 + (c1 w)^2), w = 2 pi f
  input_polynomial: [1.0]         # unused with second_order
  input_gain: 1.05                # K
  input_gain_dc: 1.1             # G_dc
  input_c2: 2.461e-07              # s^2; (omega_n, zeta) = (2016 rad/s, 1.01)
  input_c1: 0.001               # s
  active_length: 0.0508            # m (2 in)
  active_diameter: 0.0127         # m (0.5 in)
  active_modulus: 30.0e+9         # Pa
  active_density: 9250.0          # kg/m^3
  piston_mass: 0.2                # kg
  preload_stiffness: 10.8e+6      # N/m
  pump_damping_ratio: 0.01
  diaphragm_modulus: 180.0e+9     # Pa, 2 mil steel plate
  diaphragm_thickness: 5.08e-5    # m (2 mil)
  diaphragm_outer_radius: 0.019685  # m (0.775 in)
  diaphragm_poisson: 0.3
  chamber_diameter: 0.0381        # m (1.5 in)
  chamber_length: 0.0005          # m (0.5 mm)
  cylinder_bore: 0.01905          # m (3/4 in)
  rod_diameter: 0.00635           # m (1/4 in)
  cylinder_length: 0.0508         # m (2.0 in)
  dead_length: 0.005              # m
  shaft_mass: 0.1                 # kg
  static_friction: 13.36074       # N (3 lbf)
  dynamic_friction: 4.45374       # N (1 lbf)
  stiction_velocity: 1.0e-3       # m/s
  viscous_friction: 0.0           # N s/m
  port_diameter: 0.003048         # m (0.12 in)
  port_length: 0.0127             # m (0.5 in)
  discharge_inertance_length: 0.00508  # m (0.2 in)
  tube_diameter: 0.00508          # m (0.20 in)
  tube_length: 0.04318            # m (1.7 in)
  exit_diameter: 0.006604         # m (0.26 in)
  exit_length: 0.0127             # m (0.5 in)
  accumulator_diameter: 0.0127    # m (0.5 in)
  accumulator_length: 0.0127      # m (0.5 in)
  oil_density: 860.0              # kg/m^3, Mobil DTE-20
  viscosity: 21.0e-6              # m^2/s (21 cSt)
  bulk_modulus: 68.95e+6          # Pa (10 ksi, the 50 psi bias value)
  bias_pressure: 0.0              # Pa (bias represented through beta)
  gas_stiffness_ratio: 1.0e-3     # beta_gas = beta/1000
  reed_modulus: 180.0e+9          # Pa
  reed_density: 7800.0            # kg/m^3
  reed_length: 0.01143            # m (0.45 in)
  reed_width: 0.00508             # m (0.2 in)
  reed_thickness: 1.016e-4        # m (4 mil)
  reed_damping: 4.0
  reed_min_opening: 1.0e-4
  reed_open_pressure: 20685.0     # Pa (3 psi)
  discharge_loss: 15.0
  intake_loss: 10.0
  bend_loss: 0.75
  entry_loss: 0.75
  # MODEL.md §7.1 return (bypass) valve, driving side -> accumulator; closed unless
  # commanded on valve/return, so the reference values hold. Needle valve, assumed size.
  return_valve_diameter: 1.0e-3   # m, full-open orifice (0: no valve)
  return_valve_cd: 0.64           # discharge coefficient
  return_valve_lag: 5.0e-3        # s, solenoid needle valve
  return_valve_transition_pressure: 5.0e+3  # Pa, laminar-turbulent transition p_cr
  # MODEL.md §7.2 directional (4/2) valve between manifold and cylinder; none here
  # (diameter 0), so the reference values hold. See pmn_pt_bidirectional for one.
  directional_valve_diameter: 0.0          # m, orifice per path fully open (0: no valve)
  directional_valve_cd: 0.64               # discharge coefficient
  directional_valve_switch_time: 5.0e-3    # s, cross-fade +1 <-> -1
  directional_valve_port_volume: 4.0e-6    # m^3, oil in each of the P and B ports
  directional_valve_transition_pressure: 1.0e+4  # Pa, laminar-turbulent transition
  lumps_port: 2
  lumps_tube: 8
  lumps_exit: 2
  lumps_return: 2
  # MODEL.md §5: the staggered method's step for this set. The soft Terfenol-D oil makes
  # the net flow a small difference of reed flows whose timing the step must resolve:
  # against RK4 (benchmarks/realtime.py, 40 points) 7 are 2-3.3 % off at 10 us and one
  # 3.6 % at 8 us; at 6.25 us none (worst -1.8 %; at 5 us worst 1.4 %). 160 steps a tick.
  realtime_step: 6.25e-6   # s (0: the largest stable step alone)
