# PD^beta-SMC with the power-rate reaching law and saturation, eq. (29), Table 3 gains.
name: pd_beta_smc_modified_sat
law: pd_beta_smc_modified
switching: saturation
boundary_layer: 0.1       # phi of sat(S/phi); the paper does not give it
sign_convention: consistent  # see controller/SIGNS.md
model_inertia_kgm2: [50.0, 75.0, 100.0]   # the controller's J0
gains:
  kp: 3.6797
  kd: 34.0124    # outside Table 2's band [1, 20], as published
  kmf: 0.7
  beta: 0.1065
  alpha: 0.5
fractional:
  method: oustaloup           # recursive approximation; cost per step: deploy/bench/results-2026-12-21-fractional-cost.md
  form: riemann_liouville     # no initial-value term; 'caputo' for eq. (21) literally
  oustaloup_low_radps: 0.1    # band [0.1, 1e3] rad/s: a memory of ~1/wb = 10 s (controller/README.md, "Fractional memory")
  oustaloup_high_radps: 1.0e+3
  oustaloup_order: 5
  memory_s: 10.0              # used only with method: grunwald_letnikov
