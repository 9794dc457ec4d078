# Tuned by adcs_tune (controller/tuning): eq. (30) minimised by 500 random-start
# NLopt Nelder-Mead runs (seed 1, max 150 evaluations, xtol_rel 0.001, ftol_rel 1e-05).
# Scenario: tuning_nominal_20ms (deploy/tuning/tuning_nominal_20ms.yaml), plant step 0.02 s, control period 0.02 s.
# Best start 458: cost_eq30 = 82.002737 (ITAE_w 55.922275, effort 71.385715, ISE_w 0.31334256, ITAE_q 149.72937).
# Bands: kp [0, 10] kd [0.1, 20] k [0.5, 2.5] beta [0.5, 0.99].
# The optimum is a family: with sgn the law depends only on kp/kd = 0.36996871
# and the effective reaching gain k = 1.4180555 (controller/README.md, 'Tuning').
# Saturation switching, the same gains (one gain set per law, as Table 3).
name: pd_beta_smc_sat_tuned
law: pd_beta_smc
switching: saturation
boundary_layer: 0.1
sign_convention: consistent
model_inertia_kgm2: [50, 75, 100]
gains:
  kp: 6.333301076
  kd: 17.11847774
  kf: 1.418055479
  beta: 0.5779394102
fractional:
  method: oustaloup
  form: riemann_liouville
  memory_s: 10
  oustaloup_low_radps: 0.1
  oustaloup_high_radps: 1000
  oustaloup_order: 5
