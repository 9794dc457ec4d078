# PD-SMC, eq. (19), Table 3 gains, saturation switching.
name: pd_smc_sat
law: pd_smc
switching: saturation
boundary_layer: 0.1       # phi of sat(S/phi); the paper does not give it
sign_convention: consistent  # see controller/SIGNS.md
model_inertia_kgm2: [50.0, 75.0, 100.0]   # the controller's J0
gains:
  kp: 2.3997
  kd: 12.452
  k: 0.72617
