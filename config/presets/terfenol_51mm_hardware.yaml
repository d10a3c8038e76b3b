# Written by hybrid-actuator-calibrate (see provenance); SI units.
# 2026-12-21: piston_bypass_diameter and discharge_loss were set by hand after that fit, under
# "parameters" below (docs/HARDWARE.md, "The Terfenol-D stall"): the provenance is the fit's.
# 2026-12-24: realtime_step 5 -> 6.25 us, the largest step its oil keeps stable, and with it
# lumps_tube 4 -> 3, so that its plant keeps real time beside ROS; the anchors, re-run,
# keep their outcome (README, "Hardware presets" and "Real-time integration").
# 2026-12-25: piston_bypass_diameter 1.25 -> 1.15 mm, the one bypass of both rods' pump body
# once the blocked force takes the load tests' own input model, and discharge_loss
# 67.43 -> 76.5 to keep both no-load peaks within target beside it (docs/HARDWARE.md,
# "One bypass for one pump body").
# 2026-12-25, later: the flow parameters refitted to both peaks by hybrid-actuator-calibrate
# (port, discharge loss, reed damping and thickness, air; provenance, "refit"), then the
# discharge loss, reed damping and air set by hand beside a 1.30 mm bypass for the 89 N stall
# (docs/HARDWARE.md, "The 51 mm set's curve shape"): its curves peak once and fall past it.
# 2026-12-25, last: air_fraction 0.022 -> 0.105 by hand, the middle of the window (0.095 to
# 0.11) where both amplifiers' peak frequencies are in place: only the bias separates the
# LVC623 (100 psi) and LVC5050 (200 psi) peaks, and more air moves beta_eff further between
# them (docs/HARDWARE.md, "The 51 mm set's air").
name: terfenol_51mm_hardware
description: >-
  One hardware description of the Terfenol-D pump (first prototype), 51 mm rod, with its
  LVC623 amplifier (terfenol_51mm_hardware_lvc5050 swaps in the LVC5050): the oil datasheet
  modulus with entrained air and the bias pressure as a working input (MODEL.md §7.3), fitted
  jointly to both amplifiers' peaks at the biases of their tests (README, "Hardware presets").
source: fitted from terfenol_51mm_lvc623 (MODEL.md §4 "Terfenol-D pump (first prototype)", preset
  row terfenol_51mm_lvc623)
base: terfenol_51mm_lvc623
provenance:
  data: config/calibration/terfenol_51mm_hardware.csv
  date: '2026-12-15'
  set:
    bias_pressure: 689500.0
    realtime_step: 5.0e-06
    air_fraction: 0.009308049848829153
    reed_damping: 3.28
    reed_thickness: 0.00043
    port_diameter: 0.004588
    discharge_loss: 67.43          # 118.3 x 0.57: refitted beside the bypass to both peaks
    bulk_modulus: 1793000000.0
    cavitation_pressure: -98325.0
  step_s: 5.0e-06
  fitted:
    air_fraction:
      start: 0.009308049848829153
      value: 0.009308049848829153
      bounds:
      - 0.001
      - 0.2
    reed_damping:
      start: 3.28
      value: 3.28
      bounds:
      - 0.3
      - 4.0
    reed_thickness:
      start: 0.00043
      value: 0.0004300000000000001
      bounds:
      - 6.0e-05
      - 0.001
    port_diameter:
      start: 0.004588
      value: 0.004588000000000001
      bounds:
      - 0.0015
      - 0.008
    discharge_loss:
      start: 118.3
      value: 118.3
      bounds:
      - 5.0
      - 400.0
  rms_residual_start: 0.19610648830520178
  rms_residual_final: 0.19610648836187222
  points:
  - frequency_hz: 325.0
    amplitude: 1.0
    load_kg: 0.0
    force_n: 0.0
    bias_pressure_pa: 689500.0
    amplifier: terfenol_51mm_lvc623
    measured_m_s: 0.084
    simulated_m_s: 0.07042864803185107
    residual: -0.1615637139065349
  - frequency_hz: 500.0
    amplitude: 1.0
    load_kg: 0.0
    force_n: 0.0
    bias_pressure_pa: 1379000.0
    amplifier: terfenol_51mm_lvc5050
    measured_m_s: 0.098
    simulated_m_s: 0.08691556701617721
    residual: -0.11310645901859995
  warnings:
  - 'the budget of 1 evaluations ran out before the fit converged: the best point it saw is kept
    (raise --max-evaluations)'
  - 'the residual did not improve: the chosen parameters do not move the model towards the data'
  refit:
    data: config/calibration/terfenol_51mm_hardware.csv
    date: '2026-12-25'
    set: {}
    step_s: 6.25e-06
    fitted:
      port_diameter:
        start: 0.004588000000000001
        value: 0.0025807247814627733
        bounds:
        - 0.0025
        - 0.005
      discharge_loss:
        start: 76.5
        value: 7.113447269774578
        bounds:
        - 5.0
        - 200.0
      reed_damping:
        start: 3.28
        value: 1.7295090213652564
        bounds:
        - 0.3
        - 4.0
      air_fraction:
        start: 0.009308049848829153
        value: 0.017869958895915382
        bounds:
        - 0.001
        - 0.05
      reed_thickness:
        start: 0.0004300000000000001
        value: 0.0003164626808975719
        bounds:
        - 0.0001
        - 0.0006
    rms_residual_start: 0.22309729727989253
    rms_residual_final: 0.06330992058076837
    points:
    - frequency_hz: 325.0
      amplitude: 1.0
      load_kg: 0.0
      force_n: 0.0
      bias_pressure_pa: 689500.0
      amplifier: terfenol_51mm_lvc623
      measured_m_s: 0.084
      simulated_m_s: 0.07216349367946849
      residual: -0.14091078953013703
    - frequency_hz: 500.0
      amplitude: 1.0
      load_kg: 0.0
      force_n: 0.0
      bias_pressure_pa: 1379000.0
      amplifier: terfenol_51mm_lvc5050
      measured_m_s: 0.098
      simulated_m_s: 0.08364647996771249
      residual: -0.14646449012538276
    warnings: []
    set_by_hand_after:
      discharge_loss: 3.0
      reed_damping: 1.5
      air_fraction: 0.022
      piston_bypass_diameter: 0.0013
parameters:
  stick_model: hold              # a stuck shaft stays put (README, "A stuck shaft is held")
  piston_bypass_diameter: 1.30e-3  # the leak past the output piston: the 89 N stall
                                 # (docs/HARDWARE.md, "The Terfenol-D stall")
  bias_pressure: 689500.0
  realtime_step: 6.25e-06        # the largest stable candidate (realtime_step_s)
  lumps_port: 1                  # the lumps its anchors ran with: what its step
  lumps_tube: 3                  # keeps stable (README, "Hardware presets"); an RK4
  lumps_exit: 1                  # reference of the set is then the model that meets
  lumps_return: 2                # the anchors
  air_fraction: 0.105            # refit 0.0179, then by hand (0.022, then 0.105)
  reed_damping: 1.5              # refit 1.73, then by hand
  reed_thickness: 0.00031646     # refit
  port_diameter: 0.0025807       # refit
  discharge_loss: 3.0            # refit 7.11, then by hand
  bulk_modulus: 1793000000.0
  cavitation_pressure: -98325.0
