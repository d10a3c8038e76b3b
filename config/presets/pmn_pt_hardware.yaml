# Written by hybrid-actuator-calibrate (see provenance); SI units.
name: pmn_pt_hardware
description: >-
  One hardware description of the PMN-32%PT pump (second prototype): its measured free strain
  (1475 ppm at 400 V), 2.54 mm chamber and the oil datasheet modulus, with entrained air and
  the bias pressure as a working input (MODEL.md §7.3) and a piston seal pressed by the
  pressure across it, fitted jointly to the 300 V and 400 V peaks at 300 psi, the 200 psi
  fixture point and the load line's 3.2 kg point (README, "Hardware presets"). Written back
  by a one-evaluation run from a fit that started at seal_friction_coefficient 0.4 (66
  evaluations).
source: fitted from pmn_pt (MODEL.md §4 "PMN-32%PT pump (second prototype) - the validated reference
  set")
base: pmn_pt
provenance:
  data: config/calibration/pmn_pt_hardware.csv
  date: '2026-12-21'
  set:
    free_strain: 0.001475
    chamber_length: 0.00254
    bias_pressure: 2068500.0
    realtime_step: 6.25e-06
    bulk_modulus: 1793000000.0
    cavitation_pressure: -98325.0
    seal_friction_coefficient: 0.28662749793460307
    air_fraction: 0.05523085364360006
    reed_damping: 1.7890932777956852
    reed_thickness: 0.0003377515207194996
    port_diameter: 0.004702791016555211
    discharge_loss: 241.52875504421363
  step_s: 6.25e-06
  fitted:
    seal_friction_coefficient:
      start: 0.28662749793460307
      value: 0.28662749793460307
      bounds:
      - 0.02
      - 0.85
    air_fraction:
      start: 0.05523085364360006
      value: 0.05523085364360006
      bounds:
      - 0.001
      - 0.2
    reed_damping:
      start: 1.7890932777956852
      value: 1.7890932777956852
      bounds:
      - 0.3
      - 4.0
    reed_thickness:
      start: 0.0003377515207194996
      value: 0.0003377515207194996
      bounds:
      - 6.0e-05
      - 0.001
    port_diameter:
      start: 0.004702791016555211
      value: 0.004702791016555211
      bounds:
      - 0.0015
      - 0.008
    discharge_loss:
      start: 241.52875504421363
      value: 241.52875504421363
      bounds:
      - 5.0
      - 400.0
  rms_residual_start: 0.03186259983787725
  rms_residual_final: 0.03186259983787725
  points:
  - frequency_hz: 800.0
    amplitude: 1.0
    load_kg: 0.0
    force_n: 0.0
    bias_pressure_pa: 2068500.0
    measured_m_s: 0.3302
    simulated_m_s: 0.2906871174866774
    residual: -0.11966348429231555
  - frequency_hz: 600.0
    amplitude: 0.75
    load_kg: 0.0
    force_n: 0.0
    bias_pressure_pa: 2068500.0
    measured_m_s: 0.2235
    simulated_m_s: 0.24924080953934516
    residual: 0.11517140733487774
  - frequency_hz: 600.0
    amplitude: 1.0
    load_kg: 0.54
    force_n: 0.0
    bias_pressure_pa: 1379000.0
    measured_m_s: 0.185
    simulated_m_s: 0.1710369716636447
    residual: -0.0754758288451638
  - frequency_hz: 600.0
    amplitude: 1.0
    load_kg: 3.2
    force_n: 0.0
    bias_pressure_pa: 1379000.0
    measured_m_s: 0.101
    simulated_m_s: 0.1347539592787803
    residual: 0.3341976166215872
  warnings:
  - 'the budget of 1 evaluations ran out before the fit converged: the best point it saw is kept
    (raise --max-evaluations)'
  - 'the residual did not improve: the chosen parameters do not move the model towards the data'
parameters:
  stick_model: hold              # a stuck shaft stays put (README, "A stuck shaft is held")
  free_strain: 0.001475
  chamber_length: 0.00254
  bias_pressure: 2068500.0
  realtime_step: 6.25e-06
  lumps_port: 1                  # the lumps its fit and anchors ran with: what its step
  lumps_tube: 3                  # keeps stable (README, "Hardware presets"); an RK4
  lumps_exit: 1                  # reference of the set is then the model that meets
  lumps_return: 2                # the anchors
  bulk_modulus: 1793000000.0
  cavitation_pressure: -98325.0
  seal_friction_coefficient: 0.28662749793460307
  air_fraction: 0.05523085364360006
  reed_damping: 1.7890932777956852
  reed_thickness: 0.0003377515207194996
  port_diameter: 0.004702791016555211
  discharge_loss: 241.52875504421363
