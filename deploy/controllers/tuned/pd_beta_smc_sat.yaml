# Tuned by adcs_tune (controller/tuning): eq. (30) minimised by 32 random-start
# NLopt Nelder-Mead runs (seed 1, max 150 evaluations, xtol_rel 0.001, ftol_rel 1e-05).
# Scenario: tuning_nominal_20ms (deploy/tuning/tuning_nominal_20ms.yaml), plant step 0.02 s, control period 0.02 s.
# Best start 13: cost_eq30 = 82.061836 (ITAE_w 55.598712, effort 73.56223, ISE_w 0.30931652, ITAE_q 149.26729).
# Bands: kp [0, 10] kd [0.1, 20] k [0.5, 2.5] beta [0.5, 0.99].
# The optimum is a family: with sgn the law depends only on kp/kd = 0.3829064
# and the effective reaching gain k = 1.4513536 (deploy/report/PAPER.md).
# Saturation switching, the same gains (one gain set per law, as Table 3).
name: pd_beta_smc_sat_tuned
law: pd_beta_smc
switching: saturation
boundary_layer: 0.1
sign_convention: consistent
model_inertia_kgm2: [50, 75, 100]
gains:
  kp: 4.525647461
  kd: 11.81920025
  kf: 1.451353647
  beta: 0.5735364616
fractional:
  method: oustaloup
  form: riemann_liouville
  memory_s: 10
  oustaloup_low_radps: 0.1
  oustaloup_high_radps: 1000
  oustaloup_order: 5
