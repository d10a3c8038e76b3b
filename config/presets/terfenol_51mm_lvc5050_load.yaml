name: terfenol_51mm_lvc5050_load
description: >-
  terfenol_51mm_lvc5050 with the input model of its load tests: the fit of the coil's flux
  under the hung masses, which the dissertation's code keeps beside the no-load one. The
  hardware descriptions' blocked force is taken with it (README, "Hardware presets").
source: the dissertation's model code (Appendix A, inputv, the line marked 'load, 2" 5050';
  reference/dissertation.txt line 10223) and its Table 3.1 (LVC5050, 51 mm rod)
# SI units. Only the input model differs from terfenol_51mm_lvc5050.
base: terfenol_51mm_lvc5050
parameters:
  input_gain: 1.0                 # K
  input_gain_dc: 1.05             # G_dc
  input_c2: 1.479e-07             # s^2; (omega_n, zeta) = (2600 rad/s, 0.99), Table 3.1
  input_c1: 0.000763              # s
