# actuator_node parameters, for every preset (config/presets/<name>.yaml).
# Run: actuator_node --ros-args --params-file config/actuator.yaml
# Another preset: add -p preset:=terfenol_51mm_lvc623 (a later -p wins over the file),
# or copy this file and change `preset`.
# The drive starts off: publish drive/frequency [Hz] and drive/amplitude [0..1] to pump;
# with pmn_pt_bidirectional, valve/direction (std_msgs/Int8) +1 extends, -1 retracts.
# Keyed /**/hybrid_actuator so that it applies under any namespace (-r __ns:=/left_blade).
/**/hybrid_actuator:
  ros__parameters:
    preset: pmn_pt            # a name in config/presets, or a preset YAML path
    clock_mode: wall          # 'wall' (paced to the wall clock) or 'sim' (publishes /clock)
    realtime_priority: 10     # plant process SCHED_FIFO priority (one warning where refused)
    publish_rate: 1000.0      # Hz, ticks and state messages per simulated second
    integrator:
      method: staggered       # 'staggered' (real time) or 'rk4' (reference, ~400x slower)
      step: 0.0               # s; 0: the preset's real-time step (10 us PMN, 6.25 us Terfenol-D)
      # No overload step here: one is checked per set (stable with its lumps, accurate
      # enough), and this file serves every preset. pmn_pt takes 1.25e-05 (as
      # config/pmn_pt_noisy.yaml does): -p integrator.overload_step:=1.25e-05.
      overload_step: 0.0      # s; 0: none, drop ticks instead
      lumps: realtime         # 'realtime' (what the step affords) or 'preset'
    trace:
      rate: 20000.0           # Hz, high-rate trace topic; 0 turns it off
    drive:
      frequency: 0.0          # Hz
      amplitude: 0.0          # fraction of the rated drive
    load:
      mass: 0.0               # kg, hung load
    # Any physical parameter can be overridden here.
    physics:
      # A stuck shaft stays put, as hardware does: MODEL.md §3.5's original keeps a
      # stuck shaft's small velocity, and it creeps to a stop with the drive off
      # (README, "A stuck shaft is held"). 'original' restores it.
      stick_model: hold
