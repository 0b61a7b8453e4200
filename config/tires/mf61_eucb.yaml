# EUCB tyre identified from MagicFormula61_Parameters.tir by tire_eucb.simulation.estimator_files:
# fit_eucb on noise-free Magic Formula pure-slip curves at loads 0.4, 0.7, 1.0, 1.3, 1.6 x 3677.5 N,
# |kappa| <= 0.12, |alpha| <= 0.12 rad, 20.0 m/s, with the offsets;
# lateral refitted on friction-equivalent residuals, utilisation 0.4 to the peak.
# Vehicle: mid-size passenger car, typical values. Regenerate rather than edit
# (the shipped file: tire_eucb.simulation.run.regenerate_shipped_tire()).
kx: 118231.80784358915
ky: 90422.54916454111
mu_x: 1.207221620190803
mu_y: 1.133001397668898
fz_nominal: 3677.4937499999996
kx_load_exponent: 0.9999999999999999
ky_load_exponent: 0.9380330434838449
mu_x_load_sensitivity: -0.009358318221227499
mu_y_load_sensitivity: -0.06346689354651534
alpha_offset: 0.0012676400091758975
fy_offset: 0.018554419184860015
mu_x_asymmetry: 0.08287826691935915
description: "EUCB identified from the pure-slip curves of MagicFormula61_Parameters.tir"
