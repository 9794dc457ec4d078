# Appendix B's disturbance with each draw held for 0.1 s.
name: disturbance_hold100ms
duration_s: 200.0
plant_step_s: 0.001        # RK4 step
# control period: the tool's (adcs_sim --rate-hz, default every plant step as the paper's
# continuous law; the rig's --rate-hz). A control_period_s here must agree with it.
renormalize_quaternion: true
plant:
  inertia_kgm2: [50.0, 75.0, 100.0]     # J0 = diag, body frame B
  wheel_time_constant_s: 0.1           # tau_w
  wheel_torque_limit_nm: 1.0           # on the commanded T_w, before the lag
  wheel_rotor_inertia_kgm2: 0.7259e-4  # reports wheel speed only
initial:
  q_IB: [0.5, 0.5, 0.5, 0.5]           # scalar last
  w_IB_B_radps: [0.02, -0.07, 0.05]    # Table 1's "[0.02-0.07 0.05]"
  h_w_B_nms: [0.0, 0.0, 0.0]
reference:
  q_IR: [0.0, 0.0, 0.0, 1.0]
  w_IR_B_radps: [0.0, 0.0, 0.0]
disturbance:
  enabled: true
  start_s: 60.0
  end_s: 120.0
  bound_nm: [5.0, 12.0, 7.0]
  hold_period_s: 0.1           # each draw held 0.1 s: it no longer averages out
  seed: 1
