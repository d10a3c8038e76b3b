# Written by hybrid-actuator-calibrate (see provenance); SI units.
# 2026-12-25: refitted with the walls' compliance and a leak past the piston (provenance,
# "refit"; docs/HARDWARE.md, "The walls' compliance"): wall_compliance set to 1.0e-9 1/Pa by
# the 100 psi trend (the air matched at 300 psi, 5.5 -> 1.26 %), the six flow and seal
# parameters refitted beside it (60 evaluations), then again with piston_bypass_diameter
# free (80 evaluations, below); all eight free did not move it (69 evaluations).
# Later that day: the dissertation's Table 4.2 values (friction, stack modulus, piston
# mass, preload) set, the seven refitted (80 evaluations, provenance "table_4_2"), then
# the seal and the air set by hand on the anchors the fit does not see.
name: pmn_pt_hardware
description: >-
  One hardware description of the PMN-32%PT pump (second prototype): its measured free strain
  (1475 ppm at 400 V), 2.54 mm chamber and the oil datasheet modulus, the friction, stack
  modulus, piston mass and preload of the dissertation's Table 4.2, with entrained air, the
  walls' compliance in series with the oil and the bias pressure as a working input (MODEL.md
  §7.3), a piston seal pressed by the pressure across it and a leak past the piston, fitted
  jointly to the 300 V and 400 V peaks at 300 psi, the 200 psi fixture point and the load
  line's 3.2 kg point, the seal and the air then set on the fixture's peak and the 100 psi
  trend (README, "Hardware presets"); the walls set by the 100 psi trend.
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
  refit:
    data: config/calibration/pmn_pt_hardware.csv
    date: '2026-12-25'
    set:
      wall_compliance: 1.0e-09
      piston_bypass_diameter: 0.0005
    step_s: 6.25e-06
    fitted:
      seal_friction_coefficient:
        start: 0.16378471411332002
        value: 0.22189282704483365
        bounds:
        - 0.02
        - 0.85
      air_fraction:
        start: 0.01619030107052581
        value: 0.016069621249640766
        bounds:
        - 0.001
        - 0.2
      reed_damping:
        start: 1.31623178571904
        value: 1.0281729939166517
        bounds:
        - 0.3
        - 4.0
      reed_thickness:
        start: 0.000514784353022418
        value: 0.0005611563805516165
        bounds:
        - 6.0e-05
        - 0.001
      port_diameter:
        start: 0.00458412119054132
        value: 0.00475861412770519
        bounds:
        - 0.0015
        - 0.008
      discharge_loss:
        start: 170.468639452397
        value: 160.14995886078094
        bounds:
        - 5.0
        - 400.0
      piston_bypass_diameter:
        start: 0.0005
        value: 0.0005511907112317315
        bounds:
        - 0.0001
        - 0.0015
    rms_residual_start: 0.03238867727558094
    rms_residual_final: 0.028874470750678716
    points:
    - frequency_hz: 800.0
      amplitude: 1.0
      load_kg: 0.0
      force_n: 0.0
      bias_pressure_pa: 2068500.0
      measured_m_s: 0.3302
      simulated_m_s: 0.29206498587862434
      residual: -0.1154906545165828
    - frequency_hz: 600.0
      amplitude: 0.75
      load_kg: 0.0
      force_n: 0.0
      bias_pressure_pa: 2068500.0
      measured_m_s: 0.2235
      simulated_m_s: 0.24222743324297102
      residual: 0.08379164761955704
    - frequency_hz: 600.0
      amplitude: 1.0
      load_kg: 0.54
      force_n: 0.0
      bias_pressure_pa: 1379000.0
      measured_m_s: 0.185
      simulated_m_s: 0.1909249122757282
      residual: 0.032026552841774025
    - frequency_hz: 600.0
      amplitude: 1.0
      load_kg: 3.2
      force_n: 0.0
      bias_pressure_pa: 1379000.0
      measured_m_s: 0.101
      simulated_m_s: 0.13650762662564542
      residual: 0.3515606596598555
    warnings: []
  table_4_2:
    data: config/calibration/pmn_pt_hardware.csv
    date: '2026-12-25'
    set:
      static_friction: 22.3
      dynamic_friction: 17.8
      active_modulus: 12000000000.0
      preload_stiffness: 180000.0
      piston_mass: 0.075
    step_s: 6.25e-06
    fitted:
      seal_friction_coefficient:
        start: 0.22189282704483365
        value: 0.12531655511553463
        bounds:
        - 0.005
        - 0.85
      air_fraction:
        start: 0.016069621249640766
        value: 0.013518289278191062
        bounds:
        - 0.001
        - 0.2
      reed_damping:
        start: 1.0281729939166517
        value: 0.7748321071960323
        bounds:
        - 0.3
        - 4.0
      reed_thickness:
        start: 0.0005611563805516165
        value: 0.0004396773439979017
        bounds:
        - 6.0e-05
        - 0.001
      port_diameter:
        start: 0.00475861412770519
        value: 0.0065523163671317025
        bounds:
        - 0.0015
        - 0.008
      discharge_loss:
        start: 160.14995886078094
        value: 283.6347846836713
        bounds:
        - 5.0
        - 400.0
      piston_bypass_diameter:
        start: 0.0005511907112317315
        value: 0.0009519856623127897
        bounds:
        - 0.0001
        - 0.0015
    rms_residual_start: 0.09436970070873084
    rms_residual_final: 0.022875761145682703
    points:
    - frequency_hz: 800.0
      amplitude: 1.0
      load_kg: 0.0
      force_n: 0.0
      bias_pressure_pa: 2068500.0
      measured_m_s: 0.3302
      simulated_m_s: 0.29789820593000454
      residual: -0.09782493661415947
    - frequency_hz: 600.0
      amplitude: 0.75
      load_kg: 0.0
      force_n: 0.0
      bias_pressure_pa: 2068500.0
      measured_m_s: 0.2235
      simulated_m_s: 0.22806591960074796
      residual: 0.020429170473145186
    - frequency_hz: 600.0
      amplitude: 1.0
      load_kg: 0.54
      force_n: 0.0
      bias_pressure_pa: 1379000.0
      measured_m_s: 0.185
      simulated_m_s: 0.20178839280492034
      residual: 0.0907480692157856
    - frequency_hz: 600.0
      amplitude: 1.0
      load_kg: 3.2
      force_n: 0.0
      bias_pressure_pa: 1379000.0
      measured_m_s: 0.101
      simulated_m_s: 0.11431642444656422
      residual: 0.13184578659964563
    warnings:
    - 'the budget of 80 evaluations ran out before the fit converged: the best point it saw is kept (raise
      --max-evaluations)'
    by_hand:
      seal_friction_coefficient: 0.17
      air_fraction: 0.009
      why: the four-row fit does not see the fixture curve's maximum over frequency nor the 100 psi trend;
        a grid of these two about the fit (mu 0.15-0.18, air 0.7-1.6 %) put 6 of 7 anchors in over mu 0.17-0.18,
        air 0.8-1.0 %; the middle is kept
parameters:
  stick_model: hold              # a stuck shaft stays put (README, "A stuck shaft is held")
  free_strain: 0.001475
  chamber_length: 0.00254
  bias_pressure: 2068500.0
  realtime_step: 5.0e-06         # 6.25 us until Table 4.2 put it 2.29 % off RK4 (900 Hz)
  lumps_port: 1                  # the lumps its fit and anchors ran with: what its step
  lumps_tube: 3                  # keeps stable (README, "Hardware presets"); an RK4
  lumps_exit: 1                  # reference of the set is then the model that meets
  lumps_return: 2                # the anchors
  bulk_modulus: 1793000000.0
  cavitation_pressure: -98325.0
  # The dissertation's Table 4.2 for this prototype (MODEL.md §4 names it): the static
  # friction measured with hung weights, its dynamic friction, stack modulus, piston mass
  # and preload spring. Its m_a 0.10 kg is not kept: a 12 x 60 mm stack at 7900 kg/m^3
  # weighs 0.054 kg, which the model forms from those.
  static_friction: 22.3
  dynamic_friction: 17.8
  active_modulus: 12000000000.0
  piston_mass: 0.075
  preload_stiffness: 180000.0
  seal_friction_coefficient: 0.17  # by hand about the fit's 0.125 (provenance, table_4_2)
  wall_compliance: 1.0e-09        # the walls in series with the oil (docs/HARDWARE.md)
  air_fraction: 0.009             # by hand about the fit's 1.35 % (provenance, table_4_2)
  reed_damping: 0.7748321071960323
  reed_thickness: 0.0004396773439979017
  port_diameter: 0.0065523163671317025
  discharge_loss: 283.6347846836713
  piston_bypass_diameter: 0.0009519856623127897
