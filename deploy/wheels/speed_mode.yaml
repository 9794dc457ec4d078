# Speed-mode wheel profile (CubeSpace CubeWheel style: the wheel takes a speed reference, not a
# torque). The bridge turns each torque command into a reference step
#   delta_omega = T_w * dt / I_w   (dt: the bridge's command period)
# and sends SpeedCommand frames (ids 0x110..0x112). Parameters are the paper's wheel so that the
# rig's cases run unchanged; replace them with the data sheet values of a real wheel.
wheel_profile:
  name: paper-speed
  mode: speed
  torque_limit_nm: 1.0            # [N m] limit on T_w before it becomes a speed step
  rotor_inertia_kgm2: 0.7259e-4   # [kg m^2] I_w
  time_constant_s: 0.1            # [s] tau_w of the motor torque (emulator)
  speed_loop_time_constant_s: 0.2 # [s] the wheel's own speed loop (emulator; >= 2 tau_w: damped)
  max_speed_radps: 2.0e6          # [rad/s]
