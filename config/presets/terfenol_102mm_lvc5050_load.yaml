name: terfenol_102mm_lvc5050_load
description: >-
  terfenol_102mm_lvc5050 with the input model of its load tests: the fit of the coil's flux
  under the hung masses, which the dissertation's code keeps beside the no-load one. The
  hardware descriptions' blocked force is taken with it (README, "Hardware presets").
source: the dissertation's model code (Appendix A, inputv, the lines marked 'load, 4" 5050';
  reference/dissertation.txt lines 10225-10227) and its Table 3.1 (LVC5050, 102 mm rod)
# SI units. Only the input model differs from terfenol_102mm_lvc5050.
base: terfenol_102mm_lvc5050
parameters:
  input_gain: 1.0                 # K
  input_gain_dc: 1.0              # G_dc (the code's vin[1] = 1; its polynomial is commented out)
  input_c2: 2.551e-07             # s^2; (omega_n, zeta) = (1980 rad/s, 0.47), Table 3.1
  input_c1: 0.0004747             # s
