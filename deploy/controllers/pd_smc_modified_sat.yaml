# PD-SMC with the power-rate reaching law and saturation, eq. (27), Table 3 gains.
name: pd_smc_modified_sat
law: pd_smc_modified
switching: saturation
boundary_layer: 0.1       # phi of sat(S/phi); the paper does not give it
sign_convention: consistent  # see controller/SIGNS.md
model_inertia_kgm2: [50.0, 75.0, 100.0]   # the controller's J0
gains:
  kp: 2.53382
  kd: 10.3046
  km: 0.21542
  alpha: 0.5     # power-rate exponent; the paper does not give it
