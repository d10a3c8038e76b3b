name: pmn_pt
description: >-
  PMN-32%PT electrostrictive pump (second prototype), 400 V input polynomial. The validated
  reference set of the published model; it does not reproduce the measured prototype
  (MODEL.md §5b) - use the calibrated presets for that.
source: MODEL.md §4 "PMN-32%PT pump (second prototype) - the validated reference set"
# SI units throughout; inch/psi figures converted with 1 in = 25.4 mm, 1 psi = 6895 Pa,
# 1 lbf = 0.454*9.81 N as in the original code.
parameters:
  rated_voltage: 400.0            # V
  free_strain: 1.2e-3             # 1200 ppm at 400 V
  input_lag: 1.0e-5               # s
  input_model: polynomial
  input_polynomial: [7.831e-13, -1.179e-9, 4.972e-7, 4.297e-5, 0.9877]  # G(f), f in Hz
  active_length: 0.060            # m
  active_diameter: 0.012          # m
  active_modulus: 15.0e+9         # Pa
  active_density: 7900.0          # kg/m^3
  piston_mass: 0.1044             # kg (0.23 lb)
  preload_stiffness: 1.6e+6       # N/m
  pump_damping_ratio: 0.01
  diaphragm_modulus: 180.0e+9     # Pa, 2 mil steel plate
  diaphragm_thickness: 5.08e-5    # m (2 mil)
  diaphragm_outer_radius: 0.016510  # m (0.65 in)
  diaphragm_poisson: 0.3
  chamber_diameter: 0.03175       # m (1.25 in)
  chamber_length: 0.00254         # m (0.100 in)
  cylinder_bore: 0.0142875        # m (9/16 in)
  rod_diameter: 0.00635           # m (1/4 in)
  cylinder_length: 0.07112        # m (2.8 in)
  dead_length: 0.005              # m
  shaft_mass: 0.07                # kg
  static_friction: 13.36074       # N (3 lbf)
  dynamic_friction: 4.45374       # N (1 lbf)
  stiction_velocity: 1.0e-3       # m/s
  viscous_friction: 0.0           # N s/m
  port_diameter: 0.00381          # m (0.15 in)
  port_length: 0.0127             # m (0.5 in)
  discharge_inertance_length: 0.00254  # m (0.1 in)
  tube_diameter: 0.00508          # m (0.2 in)
  tube_length: 0.03556            # m (1.4 in)
  exit_diameter: 0.00508          # m (0.2 in)
  exit_length: 0.0127             # m (0.5 in)
  accumulator_diameter: 0.0127    # m (0.5 in)
  accumulator_length: 0.0127      # m (0.5 in)
  oil_density: 871.0              # kg/m^3
  viscosity: 31.5e-6              # m^2/s (31.5 cSt)
  bulk_modulus: 344.75e+6         # Pa (50 ksi)
  bias_pressure: 0.0              # Pa (bias represented through beta)
  gas_stiffness_ratio: 1.0e-3     # beta_gas = beta/1000
  reed_modulus: 200.0e+9          # Pa, spring steel
  reed_density: 7800.0            # kg/m^3
  reed_length: 0.00762            # m (0.30 in)
  reed_width: 0.007112            # m (0.28 in)
  reed_thickness: 1.27e-4         # m (5 mil)
  reed_damping: 4.0
  reed_min_opening: 1.0e-4
  reed_open_pressure: 34475.0     # Pa (5 psi)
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
