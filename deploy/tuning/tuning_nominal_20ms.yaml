# Tuning scenario: the paper's case 1 (no disturbance, nominal inertia, 200 s) on a 20 ms step.
name: tuning_nominal_20ms
duration_s: 200.0
plant_step_s: 0.02         # RK4 step, 20x the final runs (tau_w = 0.1 s is 5 steps)
control_period_s: 0.02     # the law every plant step; the ranking at 1 ms is checked in controller/README.md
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
