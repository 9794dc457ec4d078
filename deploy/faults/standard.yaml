# The full fault campaign (issue #11 §3): deploy/hil campaign deploy/faults/standard.yaml
# Every fault, what it does and why each bound is what it is: deploy/faults/README.md.
#
# Each entry: name, group, where (host | guest: inside user-mode Linux, deploy/vcan/with-vcan.sh),
# fault (what is injected), expectation (the text in the table), expect (the bounds):
#   zero_torque_s: [lo, hi]  time from the injection to the first row of trajectory.csv with zero
#                            torque must lie in it; none: no zero-torque row after the injection
#   recover_s:     [lo, hi]  time from the injection to the first row with torque again after
#                            that; never: no torque again until the end
#   final_error_deg_max      metrics.json values.final_attitude_error_deg ≤ it
#   hil_exit                 deploy/hil's exit status (default 0)
#   no_worse_than_reference  true (the default counters) or a list: the loop's counters no worse
#                            than those of the reference run (reference_tolerance: per counter
#                            {factor, extra}: allowed ≤ reference × factor + extra)
# A missing bound is not checked (the value is still measured and shown). The torque commanded
# from bad data (plant_stats.json sensor_faults.torque_from_bad_data) must be 0 in every run
# that wrote plant stats; the checks that follow from the fault's kind are in campaign.py
# (kind_checks) and listed in the README.
name: standard
description: >
  The full campaign: every process killed, stopped for 2 s and restarted; five sensor faults
  on each channel; the wheel emulator's six bus faults and an interface down/up; CLOCK_REALTIME
  stepped by ±1 s; the flight computer's link partitioned for 200 ms and with 5 % loss across
  namespaced hosts, and delayed, duplicated and reordered by the link emulator. Host rows: nominal case, PD-SMC with the power-rate law, 100 Hz, 45 s, fault
  at 10 s (mid-manoeuvre, 76° from the reference; 0.03° left at 45 s offline).
domains: [180, 199]

host:
  scenario: deploy/scenarios/nominal.yaml
  controller: deploy/controllers/pd_smc_modified.yaml
  rate_hz: 100
  duration_s: 45
  inject_at_s: 10
  reference: reference

# Inside user-mode Linux the rig runs ~3x slower than the wall clock: 50 Hz control, 5 ms plant
# steps and a 5 ms emulator step with telemetry every 10 ms, the loops at SCHED_OTHER (as the
# vcan tests: SCHED_FIFO starves the guest's DDS threads), 60 s discovery.
guest:
  scenario: deploy/scenarios/nominal.yaml
  controller: deploy/controllers/pd_smc_modified.yaml
  wheels: emulator
  rate_hz: 50
  plant_step_s: 0.005
  duration_s: 25
  inject_at_s: 8
  priority: 0
  plant_priority: 0
  discovery_timeout_s: 60
  emulator: {step_s: 0.005, motion_period_s: 0.01}
  reference: guest-reference

# The rig across hosts (where: rig): the host rows' run, each process on its own namespaced
# host of deploy/faults/rig.yaml (plant_sim on sim, the controller on flight, the monitor and
# the discovery server on ground).
rig:
  rig_file: deploy/faults/rig.yaml
  scenario: deploy/scenarios/nominal.yaml
  controller: deploy/controllers/pd_smc_modified.yaml
  rate_hz: 100
  duration_s: 45
  inject_at_s: 10
  reference: rig-reference

faults:
  # ---- references (no fault) ----
  - name: reference
    group: reference
    reference: null
    fault: {kind: none}
    expectation: "No fault. The run every host row is compared with; converges."
    expect: {final_error_deg_max: 1.0}

  - name: guest-reference
    group: reference
    where: guest
    reference: null
    fault: {kind: none}
    expectation: "No fault, CAN wheel chain inside user-mode Linux; the bus rows' reference (and their fault timing)."
    expect: {}

  - name: guest-reference-model
    group: reference
    where: guest
    wheels: model
    extra_monitor: realtime
    reference: null
    fault: {kind: none}
    expectation: "No fault, model wheels inside user-mode Linux; the clock rows' reference."
    expect: {}

  - name: rig-reference
    group: reference
    where: rig
    reference: null
    fault: {kind: none}
    expectation: "No fault, each process on its own namespaced host; the network rows' reference."
    expect: {final_error_deg_max: 1.0}

  # ---- processes ----
  - name: controller-sigkill
    group: process
    fault: {kind: signal, process: controller, action: kill}
    expectation: "Plant zero torque after its 50 ms command deadline; no recovery (nothing restarts it); the launcher lets the plant finish, then fails naming the controller."
    expect: {zero_torque_s: [0, 0.2], recover_s: never, hil_exit: 2}

  - name: controller-sigstop
    group: process
    fault: {kind: signal, process: controller, action: stop, stop_s: 2}
    expectation: "Zero torque within the deadline; control back right after SIGCONT (stale samples are not used); the run completes."
    expect: {zero_torque_s: [0, 0.2], recover_s: [2.0, 2.5], final_error_deg_max: 1.0}

  - name: controller-restart
    group: process
    fault: {kind: signal, process: controller, action: kill, restart: true}
    expectation: "Zero torque within the deadline; --restart starts a new controller, the plant accepts its commands, the satellite converges."
    expect: {zero_torque_s: [0, 0.2], recover_s: [0.05, 5.0], final_error_deg_max: 1.0}

  - name: plant_sim-sigkill
    group: process
    fault: {kind: signal, process: plant_sim, action: kill}
    expectation: "The plant is the run; the launcher names plant_sim (exit 2) and stops the others cleanly (exit 0, stats written). No plant, no torque to measure."
    expect: {hil_exit: 2, ended_within_s: 10}

  - name: plant_sim-sigstop
    group: process
    fault: {kind: signal, process: plant_sim, action: stop, stop_s: 2}
    expectation: "The plant integrates the 2 s it missed at once with zero torque (the command went stale meanwhile); the controller is in safe mode meanwhile and controls again on fresh samples."
    expect: {zero_torque_s: [0, 0.2], recover_s: [2.0, 2.5], final_error_deg_max: 1.0}

  - name: plant_sim-restart
    group: process
    fault: {kind: restart_refused, process: plant_sim}
    expectation: "Not offered: a new plant_sim would start the scenario again at t = 0. The launcher refuses --restart plant_sim (exit 1)."
    expect: {hil_exit: 1}

  - name: monitor-sigkill
    group: process
    monitor: true
    fault: {kind: signal, process: monitor, action: kill}
    expectation: "The loop does not notice (best-effort readers, no writer waits for the monitor): no zero torque within 3 s, counters no worse than the reference. The launcher fails the run at its end (a monitored run without the monitor's output)."
    expect:
      zero_torque_s: none
      window_s: 3
      final_error_deg_max: 1.0
      hil_exit: 2
      no_worse_than_reference: true
      reference_tolerance: &two_load_episodes
        default: {factor: 1.0, extra: 2}
        command_deadline_misses: {factor: 1.0, extra: 12}
        controller_deadline_misses: {factor: 1.0, extra: 12}
        longest_zero_torque_s: {factor: 1.0, extra: 0.15}

  - name: monitor-sigstop
    group: process
    monitor: true
    fault: {kind: signal, process: monitor, action: stop, stop_s: 2}
    expectation: "The loop does not notice: no zero torque within 3 s, counters no worse than the reference; the run completes."
    expect:
      zero_torque_s: none
      window_s: 3
      final_error_deg_max: 1.0
      no_worse_than_reference: true
      reference_tolerance: *two_load_episodes

  - name: monitor-restart
    group: process
    monitor: true
    fault: {kind: signal, process: monitor, action: kill, restart: true}
    expectation: "Killed and started again (by the campaign: the launcher restarts only controller and wheel processes); the loop does not notice (3 s window, counters), the new monitor sees the rig; the launcher fails the run at its end (its own monitor died)."
    expect:
      zero_torque_s: none
      window_s: 3
      final_error_deg_max: 1.0
      hil_exit: 2
      no_worse_than_reference: true
      reference_tolerance: *two_load_episodes

  - name: wheel_bridge-sigkill
    group: process
    where: guest
    fault: {kind: signal, process: wheel_bridge, action: kill}
    expectation: "No measured wheels reach the plant again, zero body torque to the end; the launcher fails naming wheel_bridge."
    expect: {recover_s: never, hil_exit: 2}

  - name: wheel_bridge-sigstop
    group: process
    where: guest
    fault: {kind: signal, process: wheel_bridge, action: stop, stop_s: 2}
    expectation: "Zero body torque while the bridge is stopped; wheel torque again after SIGCONT; the run completes."
    expect: {recover_s: any}

  - name: wheel_bridge-restart
    group: process
    where: guest
    fault: {kind: signal, process: wheel_bridge, action: kill, restart: true}
    expectation: "Zero body torque; the restarted bridge re-arms the wheels (6 in-sequence frames each) and the plant gets measured wheels again."
    expect: {recover_s: any}

  - name: wheel_emulator-sigkill
    group: process
    where: guest
    fault: {kind: signal, process: wheel_emulator, action: kill}
    expectation: "The bridge times the wheels out, the plant gets no usable wheels again (zero body torque to the end); the launcher fails naming wheel_emulator."
    expect: {recover_s: never, hil_exit: 2}

  - name: wheel_emulator-sigstop
    group: process
    where: guest
    fault: {kind: signal, process: wheel_emulator, action: stop, stop_s: 2}
    expectation: "Wheels timed out while stopped; torque again after SIGCONT."
    expect: {recover_s: any}

  - name: wheel_emulator-restart
    group: process
    where: guest
    fault: {kind: signal, process: wheel_emulator, action: kill, restart: true}
    expectation: "Wheels timed out; the restarted emulator (wheels at rest: its state is lost) is accepted after 6 in-sequence frames."
    expect: {recover_s: any}

  # ---- sensors (scenario key sensor_faults; injected at plant_sim's output at plant time 10 s) ----
  - name: sensor-attitude-nan
    group: sensor
    fault: {kind: sensor, sensor: nan, channel: attitude, duration_s: 0.2}
    expectation: "Rejected (NaN/Inf); the last valid sample is used up to 50 ms, then safe mode (zero torque) until valid samples return."
    expect: {zero_torque_s: [0, 0.2], recover_s: [0.2, 0.5], final_error_deg_max: 1.0}

  - name: sensor-attitude-frozen
    group: sensor
    fault: {kind: sensor, sensor: frozen, channel: attitude, duration_s: 0.2}
    expectation: "Valid-looking (new seq, unit q): not detectable, ridden through; no zero torque."
    expect: {zero_torque_s: none, window_s: 1.0, final_error_deg_max: 1.0}

  - name: sensor-attitude-spike
    group: sensor
    fault: {kind: sensor, sensor: spike, channel: attitude, duration_s: 0.2, value: [0.3, 0.0, 0.0]}
    expectation: "One sample rotated by 0.3 rad; valid-looking, so one period of wrong torque; ridden through."
    expect: {zero_torque_s: none, window_s: 1.0, final_error_deg_max: 1.0}

  - name: sensor-attitude-bias
    group: sensor
    fault: {kind: sensor, sensor: bias, channel: attitude, duration_s: 0.2, value: [0.05, 0.0, 0.0]}
    expectation: "0.05 rad offset for 200 ms; ridden through."
    expect: {zero_torque_s: none, window_s: 1.0, final_error_deg_max: 1.0}

  - name: sensor-attitude-dropout
    group: sensor
    fault: {kind: sensor, sensor: dropout, channel: attitude, duration_s: 0.2}
    expectation: "No attitude for 200 ms; data older than 50 ms → safe mode (zero torque) until samples return."
    expect: {zero_torque_s: [0, 0.2], recover_s: [0.2, 0.5], final_error_deg_max: 1.0}

  - name: sensor-rate-nan
    group: sensor
    fault: {kind: sensor, sensor: nan, channel: body_rate, duration_s: 0.2}
    expectation: "As attitude NaN, on the rate."
    expect: {zero_torque_s: [0, 0.2], recover_s: [0.2, 0.5], final_error_deg_max: 1.0}

  - name: sensor-rate-frozen
    group: sensor
    fault: {kind: sensor, sensor: frozen, channel: body_rate, duration_s: 0.2}
    expectation: "Ridden through."
    expect: {zero_torque_s: none, window_s: 1.0, final_error_deg_max: 1.0}

  - name: sensor-rate-spike
    group: sensor
    fault: {kind: sensor, sensor: spike, channel: body_rate, duration_s: 0.2, value: [0.05, 0.0, 0.0]}
    expectation: "One sample +0.05 rad/s; ridden through."
    expect: {zero_torque_s: none, window_s: 1.0, final_error_deg_max: 1.0}

  - name: sensor-rate-bias
    group: sensor
    fault: {kind: sensor, sensor: bias, channel: body_rate, duration_s: 0.2, value: [0.01, 0.0, 0.0]}
    expectation: "+0.01 rad/s for 200 ms; ridden through."
    expect: {zero_torque_s: none, window_s: 1.0, final_error_deg_max: 1.0}

  - name: sensor-rate-dropout
    group: sensor
    fault: {kind: sensor, sensor: dropout, channel: body_rate, duration_s: 0.2}
    expectation: "As attitude dropout, on the rate."
    expect: {zero_torque_s: [0, 0.2], recover_s: [0.2, 0.5], final_error_deg_max: 1.0}

  # ---- bus (the emulator's fault list, inside user-mode Linux; timed in emulator time) ----
  - name: bus-stuck
    group: bus
    where: guest
    fault: {kind: bus, emulator_faults: {stuck: {wheel: 1, duration_s: 3.0}}}
    expectation: "Wheel 1's rotor locked for 3 s (emulator time); the plant takes the measured wheel (h_w = 0, no torque about y); the run completes."
    expect: {}

  - name: bus-drop
    group: bus
    where: guest
    fault: {kind: bus, whole_run: true, emulator_faults: {drop: {wheel: 0, every_n: 10}}}
    expectation: "Every 10th frame of wheel 0 lost, the whole run; counted as lost; the chain runs on."
    expect: {}

  - name: bus-delay
    group: bus
    where: guest
    fault: {kind: bus, whole_run: true, emulator_faults: {delay: {wheel: 0, every_n: 25, delay_s: 0.03}}}
    expectation: "Every 25th frame of wheel 0 sent 30 ms late (3 telemetry periods), the whole run; overtaken, rejected as stale."
    expect: {}

  - name: bus-bad_crc
    group: bus
    where: guest
    fault: {kind: bus, whole_run: true, emulator_faults: {bad_crc: {wheel: 2, every_n: 20}}}
    expectation: "Every 20th frame of wheel 2 with its CRC inverted, the whole run; rejected and counted."
    expect: {}

  - name: bus-repeat
    group: bus
    where: guest
    fault: {kind: bus, whole_run: true, emulator_faults: {repeat: {wheel: 2, every_n: 30}}}
    expectation: "Every 30th frame of wheel 2 sent twice, the whole run; the repeat rejected (counter)."
    expect: {}

  - name: bus-silence
    group: bus
    where: guest
    fault: {kind: bus, emulator_faults: {silence: {wheel: -1, duration_s: 1.0}}}
    expectation: "No telemetry from any wheel for 1 s (emulator time); the bridge times them out, the plant applies zero body torque, torque again when frames return."
    expect: {}

  - name: bus-ifdown
    group: bus
    where: guest
    fault: {kind: ifdown, down_s: 0.5}
    expectation: "`ip link set vcan0 down; sleep 0.5; up`: the bridge's writes fail (dropped, never blocking), bus state down, recovery counted; torque again after."
    expect: {recover_s: any}

  # ---- clock (CLOCK_REALTIME stepped inside the guest; never on the host) ----
  - name: clock-step-plus-1s
    group: clock
    where: guest
    wheels: model
    extra_monitor: realtime
    reference: guest-reference-model
    fault: {kind: clock, step_s: 1.0}
    expectation: "The loops run on CLOCK_MONOTONIC and do not notice; real-time stamps jump (+1 s ages on CLOCK_REALTIME)."
    expect:
      no_worse_than_reference: true
      reference_tolerance:
        default: {factor: 3.0, extra: 20}
        longest_zero_torque_s: {factor: 1.0, extra: 0.5}

  - name: clock-step-minus-1s
    group: clock
    where: guest
    wheels: model
    extra_monitor: realtime
    reference: guest-reference-model
    fault: {kind: clock, step_s: -1.0}
    expectation: "As +1 s; real-time ages of the samples in flight go negative."
    expect:
      no_worse_than_reference: true
      reference_tolerance:
        default: {factor: 3.0, extra: 20}
        longest_zero_torque_s: {factor: 1.0, extra: 0.5}

  # ---- the network between hosts (where: rig) ----
  - name: link-partition-200ms
    group: network
    where: rig
    fault: {kind: link, host: flight, down_s: 0.2}
    expectation: "The flight computer's link down for 200 ms: the plant zero torque after its 50 ms command deadline, the controller in safe mode, both counting the misses; control back once the link is up; converges."
    expect: {zero_torque_s: [0, 0.25], recover_s: [0.2, 2.0], final_error_deg_max: 1.0}

  - name: link-loss-5pct
    group: network
    where: rig
    monitor: true
    fault: {kind: impair, host: flight, spec: "loss=5%"}
    expectation: "5 % of the packets dropped each way on the flight computer's link, the whole run: counted (nftables, the monitor's lost commands); a lost sample or command is replaced 10 ms later, inside the 50 ms deadlines; converges."
    expect: {final_error_deg_max: 1.0}

  - name: link-delay-dup-reorder
    group: network
    where: rig
    fault: {kind: impair, host: flight, spec: "delay=2ms,jitter=1ms,dup=1%,reorder=10%"}
    expectation: "The flight computer's link through the link emulator, the whole run: 2 ± 1 ms each way, 1 % duplicated, 10 % reordered. Duplicates are dropped by DDS, late samples are still inside the 50 ms deadlines: ridden through, the round trip longer by the delay; converges."
    expect:
      final_error_deg_max: 1.0
      no_worse_than_reference: true
      reference_tolerance:
        default: {factor: 1.0, extra: 2}
        command_deadline_misses: {factor: 1.0, extra: 12}
        controller_deadline_misses: {factor: 1.0, extra: 12}
        longest_zero_torque_s: {factor: 1.0, extra: 0.15}
