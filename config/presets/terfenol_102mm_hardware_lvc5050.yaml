name: terfenol_102mm_hardware_lvc5050
description: >-
  terfenol_102mm_hardware with the LVC5050 amplifier: the same 4 in (102 mm) rod and pump, only
  the input model (amplifier and coil) swapped, at the 200 psi bias of its tests.
source: MODEL.md §4 "Terfenol-D pump (first prototype)", preset row terfenol_102mm_lvc5050
  (the amplifier); the pump is terfenol_102mm_hardware's (README, "Hardware presets")
# SI units. Only the amplifier and the test bias differ from terfenol_102mm_hardware.
base: terfenol_102mm_hardware
parameters:
  input_gain: 1.0                # K
  input_gain_dc: 1.0             # G_dc
  input_c2: 5.163e-08              # s^2; (omega_n, zeta) = (4401 rad/s, 0.80)
  input_c1: 0.0003636               # s
  bias_pressure: 1379000.0        # Pa, 200 psi gauge: a working input (physics.bias_pressure)
