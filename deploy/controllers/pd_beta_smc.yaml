# PD^beta-SMC, eq. (25), Table 3 gains, sgn switching.
name: pd_beta_smc
law: pd_beta_smc
switching: sign
boundary_layer: 0.1       # phi of sat(S/phi); the paper does not give it
sign_convention: consistent  # see controller/SIGNS.md
model_inertia_kgm2: [50.0, 75.0, 100.0]   # the controller's J0
gains:
  kp: 6.8786
  kd: 9.3969
  kf: 2.3646
  beta: 0.2587   # outside Table 2's band [0.5, 1], as published
fractional:
  method: oustaloup           # recursive approximation; cost per step: deploy/bench/results-2026-12-21-fractional-cost.md
  form: riemann_liouville     # no initial-value term; 'caputo' for eq. (21) literally
  oustaloup_low_radps: 0.1    # band [0.1, 1e3] rad/s: a memory of ~1/wb = 10 s (controller/README.md, "Fractional memory")
  oustaloup_high_radps: 1.0e+3
  oustaloup_order: 5
  memory_s: 10.0              # used only with method: grunwald_letnikov
