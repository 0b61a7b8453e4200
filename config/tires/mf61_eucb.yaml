# EUCB tyre identified from MagicFormula61_Parameters.tir by tire_eucb.simulation.estimator_files:
# fit_eucb on noise-free Magic Formula pure-slip curves at loads 0.4, 0.7, 1.0, 1.3, 1.6 x 3677.5 N,
# |kappa| <= 0.12, |alpha| <= 0.12 rad, 20.0 m/s, with the offsets;
# lateral refitted on friction-equivalent residuals, utilisation 0.4 to the peak.
# Vehicle: mid-size passenger car, typical values. Regenerate rather than edit
# (the shipped file: tire_eucb.simulation.run.regenerate_shipped_tire()).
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
