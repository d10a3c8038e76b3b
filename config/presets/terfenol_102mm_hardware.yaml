# Written by hybrid-actuator-calibrate (see provenance); SI units.
# 2026-12-21: piston_bypass_diameter was set by hand after that fit, under
# "parameters" below (docs/HARDWARE.md, "The Terfenol-D stall"): the provenance is the fit's.
# 2026-12-24: realtime_step 5 -> 8 us, the largest step its oil keeps stable, and with it
# lumps_tube 5 -> 3, so that its plant keeps real time beside ROS; the anchors, re-run,
# keep their outcome (README, "Hardware presets" and "Real-time integration").
# 2026-12-25: piston_bypass_diameter 1.40 -> 1.15 mm, the one bypass of both rods' pump body
# once the blocked force takes the load tests' own input model (docs/HARDWARE.md, "One
# bypass for one pump body").
# 2026-12-25: discharge_loss and port_diameter refitted beside that bypass, by
# hybrid-actuator-calibrate on the same two rows (provenance, "refit"; README, "Hardware
# presets"): 16.5 -> 121.45 and 2.18 -> 2.98 mm (MODEL.md's port: 3.05 mm).
name: terfenol_102mm_hardware
description: >-
  One hardware description of the Terfenol-D pump (first prototype), 102 mm rod, with its
  LVC623 amplifier (terfenol_102mm_hardware_lvc5050 swaps in the LVC5050): the oil datasheet
  modulus with entrained air and the bias pressure as a working input (MODEL.md §7.3), fitted
  jointly to both amplifiers' peaks at the biases of their tests (README, "Hardware presets").
source: fitted from terfenol_102mm_lvc623 (MODEL.md §4 "Terfenol-D pump (first prototype)", preset
  row terfenol_102mm_lvc623)
base: terfenol_102mm_lvc623
provenance:
  data: config/calibration/terfenol_102mm_hardware.csv
  date: '2026-12-15'
  set:
    bias_pressure: 689500.0
    realtime_step: 5.0e-06
    air_fraction: 0.041148337103071704
    reed_damping: 0.569
    reed_thickness: 0.00043650000000000004
    port_diameter: 0.002177000000000001
    discharge_loss: 16.5
    bulk_modulus: 1793000000.0
    cavitation_pressure: -98325.0
  step_s: 5.0e-06
  fitted:
    air_fraction:
      start: 0.041148337103071704
      value: 0.04114840803259752
      bounds:
      - 0.001
      - 0.2
    reed_damping:
      start: 0.569
      value: 0.5690000403762341
      bounds:
      - 0.3
      - 4.0
    reed_thickness:
      start: 0.00043650000000000004
      value: 0.0004365008519698679
      bounds:
      - 6.0e-05
      - 0.001
    port_diameter:
      start: 0.002177000000000001
      value: 0.0021770014712825646
      bounds:
      - 0.0015
      - 0.008
    discharge_loss:
      start: 16.5
      value: 16.49997883386201
      bounds:
      - 5.0
      - 400.0
  rms_residual_start: 0.08584290453214778
  rms_residual_final: 0.08454234586006558
  points:
  - frequency_hz: 350.0
    amplitude: 1.0
    load_kg: 0.0
    force_n: 0.0
    bias_pressure_pa: 689500.0
    amplifier: terfenol_102mm_lvc623
    measured_m_s: 0.088
    simulated_m_s: 0.0774124394639187
    residual: -0.12031318791001477
  - frequency_hz: 525.0
    amplitude: 1.0
    load_kg: 0.0
    force_n: 0.0
    bias_pressure_pa: 1379000.0
    amplifier: terfenol_102mm_lvc5050
    measured_m_s: 0.09
    simulated_m_s: 0.09414310650128187
    residual: 0.04603451668090974
  warnings: []
  refit:
    data: config/calibration/terfenol_102mm_hardware.csv
    date: '2026-12-25'
    set: {}
    step_s: 8.0e-06
    fitted:
      discharge_loss:
        start: 16.49997883386201
        value: 121.45084013351374
        bounds:
        - 5.0
        - 400.0
      port_diameter:
        start: 0.0021770014712825646
        value: 0.0029812418615646798
        bounds:
        - 0.0015
        - 0.006
    rms_residual_start: 0.1730006049819521
    rms_residual_final: 0.04747659754451512
    points:
    - frequency_hz: 350.0
      amplitude: 1.0
      load_kg: 0.0
      force_n: 0.0
      bias_pressure_pa: 689500.0
      amplifier: terfenol_102mm_lvc623
      measured_m_s: 0.088
      simulated_m_s: 0.07969899453858659
      residual: -0.09432960751606145
    - frequency_hz: 525.0
      amplitude: 1.0
      load_kg: 0.0
      force_n: 0.0
      bias_pressure_pa: 1379000.0
      amplifier: terfenol_102mm_lvc5050
      measured_m_s: 0.09
      simulated_m_s: 0.09420984024423432
      residual: 0.04677600271371474
    warnings: []
parameters:
  stick_model: hold              # a stuck shaft stays put (README, "A stuck shaft is held")
  piston_bypass_diameter: 1.15e-3  # the leak past the output piston (both rods): the 89 N stall
                                 # (docs/HARDWARE.md, "The Terfenol-D stall")
  bias_pressure: 689500.0
  realtime_step: 8.0e-06         # the largest stable candidate (realtime_step_s)
  lumps_port: 1                  # the lumps its anchors ran with: what its step
  lumps_tube: 3                  # keeps stable (README, "Hardware presets"); an RK4
  lumps_exit: 1                  # reference of the set is then the model that meets
  lumps_return: 2                # the anchors
  air_fraction: 0.04114840803259752
  reed_damping: 0.5690000403762341
  reed_thickness: 0.0004365008519698679
  port_diameter: 0.0029812418615646798  # refit (provenance, "refit")
  discharge_loss: 121.45084013351374     # refit
  bulk_modulus: 1793000000.0
  cavitation_pressure: -98325.0
