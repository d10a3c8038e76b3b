# actuator_node parameters: pmn_pt_hardware, one hardware description of the PMN-32%PT
# pump (second prototype) (README, "Hardware presets"). Bias 300 psi (2.07 MPa): the
# bias of its 300 V and 400 V no-load tests; 200 psi for its load tests.
# Run: actuator_node --ros-args --params-file config/pmn_pt_hardware.yaml
# The drive starts off: publish drive/frequency [Hz] and drive/amplitude [0..1] to pump.
# Keyed /**/hybrid_actuator so that it applies under any namespace (-r __ns:=/left_blade).
/**/hybrid_actuator:
  ros__parameters:
    preset: pmn_pt_hardware  # a name in config/presets, or a preset YAML path
    clock_mode: wall          # 'wall' (paced to the wall clock) or 'sim' (publishes /clock)
    realtime_priority: 10     # plant process SCHED_FIFO priority (one warning where refused)
    publish_rate: 1000.0      # Hz, ticks and state messages per simulated second
    integrator:
      method: staggered       # 'staggered' (real time) or 'rk4' (reference, ~400x slower)
      step: 0.0               # s; 0: the preset's real-time step (5 us here)
      # A host too slow for 5 us (the plant's load past 0.9 of a tick): the plant keeps
      # real time at 10 us, half the cost, instead of dropping ticks, and /diagnostics warns
      # while it does. Velocity within 2.8 % of RK4, chamber peaks within 1.1 % (README,
      # "Known gaps").
      overload_step: 1.0e-05  # s; 0: none, drop ticks instead
      lumps: realtime         # 'realtime' (what the step affords) or 'preset'
    trace:
      rate: 20000.0           # Hz, high-rate trace topic; 0 turns it off
    drive:
      frequency: 0.0          # Hz
      amplitude: 0.0          # fraction of the rated drive
    load:
      mass: 0.0               # kg, hung load
    physics:
      # Gauge bias [Pa], 0 to 20 MPa: a working input here. With entrained air (MODEL.md
      # §7.3) the oil's stiffness follows the local pressure, so the bias moves the peak.
      bias_pressure: 2068500.0
