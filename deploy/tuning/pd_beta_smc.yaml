# Tuning base for pd_beta_smc: the law, switching and sign convention of deploy/controllers/pd_beta_smc.yaml
# with an Oustaloup operator, O(1) per step, so that the 500-start protocol is affordable
# (deploy/report/PAPER.md, 'Tuning'). The gains are only the law's defaults; the tuner replaces them.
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
  beta: 0.2587   # Table 3's; replaced by the tuner
fractional:
  method: oustaloup           # recursive approximation, 2N+1 = 11 pole-zero pairs per axis
  form: riemann_liouville     # no initial-value term (paper-notes: Caputo's offset)
  memory_s: 10.0              # unused by Oustaloup
  oustaloup_low_radps: 0.001  # fitting band: 1000 s memory scale ...
  oustaloup_high_radps: 100.0 # ... to below the 20 ms step's Nyquist rate (157 rad/s)
  oustaloup_order: 5
