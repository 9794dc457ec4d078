# Tuned by adcs_tune (controller/tuning): eq. (30) minimised by 500 random-start
# NLopt Nelder-Mead runs (seed 1, max 150 evaluations, xtol_rel 0.001, ftol_rel 1e-05).
# Scenario: tuning_nominal_20ms (deploy/tuning/tuning_nominal_20ms.yaml), plant step 0.02 s, control period 0.02 s.
# Best start 256: cost_eq30 = 141.8086 (ITAE_w 44.494375, effort 585.91019, ISE_w 0.34857818, ITAE_q 111.29465).
# Bands: kp [0, 10] kd [0.1, 20] k [0, 2.5].
# The optimum is a family: with sgn the law depends only on kp/kd = 0.25131465
# and the effective reaching gain k = 2.2567601 (controller/README.md, 'Tuning').
name: pd_smc_tuned
law: pd_smc
switching: sign
boundary_layer: 0.1
sign_convention: consistent
model_inertia_kgm2: [50, 75, 100]
gains:
  kp: 3.825453293
  kd: 15.22176798
  k: 2.256760076
