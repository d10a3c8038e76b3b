# Written by hybrid-actuator-calibrate (see provenance); SI units.
name: pmn_pt_hardware
description: >-
  One hardware description of the PMN-32%PT pump (second prototype): its measured free strain
  (1475 ppm at 400 V), 2.54 mm chamber and the oil datasheet modulus, with entrained air and
  the bias pressure as a working input (MODEL.md §7.3), fitted jointly to the 300 V and 400 V
  peaks at 300 psi and the 200 psi fixture point (README, "Hardware presets").
source: fitted from pmn_pt (MODEL.md §4 "PMN-32%PT pump (second prototype) - the validated reference
  set")
base: pmn_pt
provenance:
  data: config/calibration/pmn_pt_hardware.csv
  date: '2026-12-18'
  set:
    free_strain: 0.001475
    chamber_length: 0.00254
    bias_pressure: 2068500.0
    realtime_step: 6.25e-06
    air_fraction: 0.06846101869296753
    reed_damping: 1.6151232073826887
    reed_thickness: 0.0002677464246982139
    port_diameter: 0.004738154745574162
    discharge_loss: 313.76228059588584
    bulk_modulus: 1793000000.0
    cavitation_pressure: -98325.0
  step_s: 6.25e-06
  fitted:
    air_fraction:
      start: 0.06846101869296753
      value: 0.06846101869296753
      bounds:
      - 0.001
      - 0.2
    reed_damping:
      start: 1.6151232073826887
      value: 1.6151232073826887
      bounds:
      - 0.3
      - 4.0
    reed_thickness:
      start: 0.0002677464246982139
      value: 0.0002677464246982139
      bounds:
      - 6.0e-05
      - 0.001
    port_diameter:
      start: 0.004738154745574162
      value: 0.004738154745574162
      bounds:
      - 0.0015
      - 0.008
    discharge_loss:
      start: 313.76228059588584
      value: 313.76228059588584
      bounds:
      - 5.0
      - 400.0
  rms_residual_start: 0.028607798703526418
  rms_residual_final: 0.028607798703526418
  points:
  - frequency_hz: 800.0
    amplitude: 1.0
    load_kg: 0.0
    force_n: 0.0
    bias_pressure_pa: 2068500.0
    measured_m_s: 0.3302
    simulated_m_s: 0.2878951050725528
    residual: -0.12811900341443738
  - frequency_hz: 600.0
    amplitude: 0.75
    load_kg: 0.0
    force_n: 0.0
    bias_pressure_pa: 2068500.0
    measured_m_s: 0.2235
    simulated_m_s: 0.2501158485031472
    residual: 0.11908657048388016
  - frequency_hz: 600.0
    amplitude: 1.0
    load_kg: 0.54
    force_n: 0.0
    bias_pressure_pa: 1379000.0
    measured_m_s: 0.185
    simulated_m_s: 0.18730737478249276
    residual: 0.012472296121582627
  warnings:
  - 'the budget of 1 evaluations ran out before the fit converged: the best point it saw is kept
    (raise --max-evaluations)'
  - 'the residual did not improve: the chosen parameters do not move the model towards the data'
parameters:
  free_strain: 0.001475
  chamber_length: 0.00254
  bias_pressure: 2068500.0
  realtime_step: 6.25e-06
  air_fraction: 0.06846101869296753
  reed_damping: 1.6151232073826887
  reed_thickness: 0.0002677464246982139
  port_diameter: 0.004738154745574162
  discharge_loss: 313.76228059588584
  bulk_modulus: 1793000000.0
  cavitation_pressure: -98325.0
