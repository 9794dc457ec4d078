# wheel_emulator with every fault kind, for bench and test runs (see emulator.yaml for keys).
wheel_emulator:
  interface: vcan0
  profile: torque_mode.yaml
  step_s: 0.001
  motion_period_s: 0.001
  health_period_s: 0.1
  command_timeout_s: 0.1
faults:
  stuck:   {wheel: 1, start_s: 1.0, duration_s: 1.0}   # rotor locked for 1 s
  drop:    {wheel: 0, every_n: 10}                     # every 10th frame of wheel 0 lost
  delay:   {wheel: 0, every_n: 25, delay_s: 0.005}     # every 25th sent 5 ms late (stale)
  bad_crc: {wheel: 2, every_n: 20}                     # every 20th frame of wheel 2 corrupted
  repeat:  {wheel: 2, every_n: 30}                     # every 30th frame of wheel 2 sent twice
  silence: {wheel: -1, start_s: 3.0, duration_s: 0.5}  # all wheels silent for 0.5 s
