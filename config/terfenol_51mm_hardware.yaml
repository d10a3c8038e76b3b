# actuator_node parameters: terfenol_51mm_hardware, one hardware description of the Terfenol-D
# pump (first prototype), 51 mm rod, with its LVC623 amplifier
# (README, "Hardware presets"). Bias 100 psi (690 kPa): the bias of its LVC623 tests.
# Run: actuator_node --ros-args --params-file config/terfenol_51mm_hardware.yaml
# The LVC5050 amplifier instead: -p preset:=terfenol_51mm_hardware_lvc5050 (its input
# model only), and -p physics.bias_pressure:=1379000.0 for the 200 psi of its tests.
# The drive starts off: publish drive/frequency [Hz] and drive/amplitude [0..1] to pump.
# Keyed /**/hybrid_actuator so that it applies under any namespace (-r __ns:=/left_blade).
/**/hybrid_actuator:
  ros__parameters:
    preset: terfenol_51mm_hardware  # a name in config/presets, or a preset YAML path
    clock_mode: wall          # 'wall' (paced to the wall clock) or 'sim' (publishes /clock)
    realtime_priority: 10     # plant process SCHED_FIFO priority (one warning where refused)
    publish_rate: 1000.0      # Hz, ticks and state messages per simulated second
    integrator:
      method: staggered       # 'staggered' (real time) or 'rk4' (reference, ~400x slower)
      step: 0.0               # s; 0: the preset's real-time step (6.25 us here: the aerated oil)
      # A host too slow for 6.25 us (the plant's load past 0.9 of a tick): the plant keeps
      # real time at this coarser step, 30 % cheaper, instead of dropping ticks, and
      # /diagnostics warns while it does. 1/120 ms: whole steps per tick and per trace row.
      # Velocity within 1 % of RK4 below 1000 Hz, chamber peaks less accurate (README,
      # "Known gaps").
      overload_step: 8.333333333333333e-06  # s; 0: none, drop ticks instead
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
      bias_pressure: 689500.0
