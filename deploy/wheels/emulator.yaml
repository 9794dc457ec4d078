# wheel_emulator configuration: three simulated wheels on a CAN interface.
# Run: wheel_emulator --config deploy/wheels/emulator.yaml [--interface vcan0] [--profile ...]
wheel_emulator:
  interface: vcan0
  profile: torque_mode.yaml        # relative to this file; speed_mode.yaml for a speed wheel
  step_s: 0.001                    # [s] physics step and loop period (1e-5 .. 0.1)
  motion_period_s: 0.001           # [s] WheelMotion period (>= step_s)
  health_period_s: 0.1             # [s] WheelHealth period
  command_timeout_s: 0.1           # [s] wheel watchdog: no valid command -> zero torque
  temperature_degc: 25.0           # [degC] reported motor temperature
  torque_constant_nm_per_a: 0.1    # [N m/A] reported current = torque / k_t
# Injectable faults (all optional). Each: wheel (-1 = all, default), start_s (default 0),
# duration_s (default forever), every_n (frames 0, n, 2n, ... of that wheel; default 1),
# delay_s (delay only). See deploy/wheels/emulator_faults.yaml for every kind.
faults: {}
