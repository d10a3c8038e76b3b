# actuator_node parameters: pmn_pt with realistic sensors (INTERFACE.md, "Sensor models and
# faults"; README, "Testing a controller against faults" gives the sources).
# Run: actuator_node --ros-args --params-file config/pmn_pt_noisy.yaml
# - shaft position: a 1 um linear encoder, read every tick (quantised to 1 um);
# - shaft velocity: the encoder differenced over a 1 ms tick (quantised to 1 um/ms);
# - pressures: transducers of 7 MPa full scale with +-0.25 % FS error band, taken as 2 sigma
#   of white noise (8.75 kPa), read by a 12-bit converter (7 MPa / 4096 = 1709 Pa).
# The plant and the trace topic stay ground truth; noise.seed repeats a run exactly.
/**/hybrid_actuator:
  ros__parameters:
    preset: pmn_pt            # a name in config/presets, or a preset YAML path
    clock_mode: wall          # 'wall' (paced to the wall clock) or 'sim' (publishes /clock)
    realtime_priority: 10     # plant process SCHED_FIFO priority (one warning where refused)
    publish_rate: 1000.0      # Hz, ticks and state messages per simulated second
    integrator:
      method: staggered       # 'staggered' (real time) or 'rk4' (reference, ~400x slower)
      step: 0.0               # s; 0: the preset's real-time step (10 us PMN, 6.25 us Terfenol-D)
      # A host too slow for 10 us (the plant's load past 0.9 of a tick): the plant keeps
      # real time at 12.5 us, 20 % cheaper, instead of dropping ticks, and /diagnostics
      # warns while it does. With the 10 us lumps, velocity within 1.25 % of RK4, chamber
      # peaks within 1.1 % (README, "The plant keeps real time"). For pmn_pt only.
      overload_step: 1.25e-05 # s; 0: none, drop ticks instead
      lumps: realtime         # 'realtime' (what the step affords) or 'preset'
    trace:
      rate: 20000.0           # Hz, high-rate trace topic; 0 turns it off
    drive:
      frequency: 0.0          # Hz
      amplitude: 0.0          # fraction of the rated drive
    load:
      mass: 0.0               # kg, hung load
    noise:
      seed: 1
      shaft_position: {type: gaussian_quantized, precision: 1.0e-6}
      shaft_velocity: {type: gaussian_quantized, precision: 1.0e-3}
      chamber_pressure: {type: gaussian_quantized, stddev: 8750.0, precision: 1709.0}
      manifold_pressure: {type: gaussian_quantized, stddev: 8750.0, precision: 1709.0}
      return_pressure: {type: gaussian_quantized, stddev: 8750.0, precision: 1709.0}
      accumulator_pressure: {type: gaussian_quantized, stddev: 8750.0, precision: 1709.0}
    # Any physical parameter can be overridden here.
    physics:
      # A stuck shaft stays put, as hardware does: MODEL.md §3.5's original keeps a
      # stuck shaft's small velocity, and it creeps to a stop with the drive off
      # (README, "A stuck shaft is held"). 'original' restores it.
      stick_model: hold
