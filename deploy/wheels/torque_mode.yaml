# Default wheel profile: a torque-commanded wheel with the paper's parameters (Table 1).
# The bridge sends TorqueCommand frames (ids 0x100..0x102); see wheel_bridge/README.md, "Wheel profiles" and "The CAN protocol".
wheel_profile:
  name: paper-torque
  mode: torque                    # torque | speed
  torque_limit_nm: 1.0            # [N m] |T_w| limit, applied before the lag (controller/README.md, "Decisions")
  rotor_inertia_kgm2: 0.7259e-4   # [kg m^2] I_w, Table 1 (only sets the reported speed)
  time_constant_s: 0.1            # [s] tau_w, eq. (5)
  max_speed_radps: 2.0e6          # [rad/s] wire range of Speed/SpeedRef
