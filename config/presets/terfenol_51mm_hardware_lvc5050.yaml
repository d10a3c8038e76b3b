name: terfenol_51mm_hardware_lvc5050
description: >-
  terfenol_51mm_hardware with the LVC5050 amplifier: the same 2 in (51 mm) rod and pump, only
  the input model (amplifier and coil) swapped, at the 200 psi bias of its tests.
source: MODEL.md §4 "Terfenol-D pump (first prototype)", preset row terfenol_51mm_lvc5050
  (the amplifier); the pump is terfenol_51mm_hardware's (README, "Hardware presets")
# SI units. Only the amplifier and the test bias differ from terfenol_51mm_hardware.
base: terfenol_51mm_hardware
parameters:
  input_gain: 1.03                # K
  input_gain_dc: 1.03             # G_dc
  input_c2: 2.421e-07              # s^2; (omega_n, zeta) = (2032 rad/s, 0.82)
  input_c1: 0.000807               # s
  bias_pressure: 1379000.0        # Pa, 200 psi gauge: a working input (physics.bias_pressure)
