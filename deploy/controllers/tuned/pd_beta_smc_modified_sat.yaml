# Tuned by adcs_tune (controller/tuning): eq. (30) minimised by 500 random-start
# NLopt Nelder-Mead runs (seed 1, max 150 evaluations, xtol_rel 0.001, ftol_rel 1e-05).
# Scenario: tuning_nominal_20ms (deploy/tuning/tuning_nominal_20ms.yaml), plant step 0.02 s, control period 0.02 s.
# Best start 476: cost_eq30 = 93.627685 (ITAE_w 59.35109, effort 39.207226, ISE_w 0.29656696, ITAE_q 192.48439).
# Bands: kp [0, 10] kd [1, 20] k [0.5, 2.5] beta [0.5, 0.99] alpha [0.05, 0.95].
# The optimum is a family: with sgn the law depends only on kp/kd = 0.052562937
# and the effective reaching gain k*kd^(alpha-1) = 0.054682151 (controller/README.md, 'Tuning').
# Saturation switching, the same gains (one gain set per law, as Table 3).
name: pd_beta_smc_modified_sat_tuned
law: pd_beta_smc_modified
switching: saturation
boundary_layer: 0.1
sign_convention: consistent
model_inertia_kgm2: [50, 75, 100]
gains:
  kp: 1.051258739
  kd: 20
  kmf: 0.5
  beta: 0.5
  alpha: 0.2612588332
fractional:
  method: oustaloup
  form: riemann_liouville
  memory_s: 10
  oustaloup_low_radps: 0.1
  oustaloup_high_radps: 1000
  oustaloup_order: 5
