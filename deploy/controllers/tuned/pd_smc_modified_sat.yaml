# Tuned by adcs_tune (controller/tuning): eq. (30) minimised by 500 random-start
# NLopt Nelder-Mead runs (seed 1, max 150 evaluations, xtol_rel 0.001, ftol_rel 1e-05).
# Scenario: tuning_nominal_20ms (deploy/tuning/tuning_nominal_20ms.yaml), plant step 0.02 s, control period 0.02 s.
# Best start 213: cost_eq30 = 59.328632 (ITAE_w 37.285532, effort 45.746652, ISE_w 0.33045452, ITAE_q 113.46844).
# Bands: kp [0, 10] kd [0.1, 20] k [0, 2.5] alpha [0.05, 0.95].
# The optimum is a family: with sgn the law depends only on kp/kd = 1.2705828
# and the effective reaching gain k*kd^(alpha-1) = 0.1534835 (controller/README.md, 'Tuning').
# Saturation switching, the same gains (one gain set per law, as Table 3).
name: pd_smc_modified_sat_tuned
law: pd_smc_modified
switching: saturation
boundary_layer: 0.1
sign_convention: consistent
model_inertia_kgm2: [50, 75, 100]
gains:
  kp: 7.872542514
  kd: 6.196009205
  km: 0.402363064
  alpha: 0.4715944362
