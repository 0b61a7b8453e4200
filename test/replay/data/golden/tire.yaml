# The estimator's tyre of the simulated bag (tire_eucb simulate, mu_step, seed 3), with a half contact length
# a added so that the golden replay covers torque.z too.
kx: 121922.07839963844
ky: 90422.54918705043
mu_x: 1.206798333974707
mu_y: 1.1330013970745323
fz_nominal: 3677.4937499999996
kx_load_exponent: 1.1591796014906177
ky_load_exponent: 0.9380330442347791
mu_x_load_sensitivity: -0.04741561938142082
mu_y_load_sensitivity: -0.06346689518422756
alpha_offset: 0.0012676400137188785
fy_offset: 0.018554419223032005
mu_x_asymmetry: 0.0834513544255058
side: "right"
description: "EUCB identified from the pure-slip curves of MagicFormula61_Parameters.tir"
a: 0.1
