# The CI subset of the fault campaign (ctest -R faults.campaign_ci; 3.4 min in a fresh-clone
# run on the 2-core VM): deploy/hil campaign deploy/faults/ci.yaml. The same faults and bounds as
# deploy/faults/standard.yaml (see there and deploy/faults/README.md for the keys), on shorter
# runs: 30 s with the fault at 4 s (the satellite is still 110° from the reference then, so an
# outage costs control authority), and 8 s for the faults after which nothing converges.
# At 30 s the fault-free case is 1.2° from the reference offline (0.03° at 45 s), hence the
# looser final bound of 2.5° than the full campaign's 1° at 45 s.
name: ci
description: >
  The CI subset: the reference, a controller killed without and with --restart, plant_sim
  killed (and its restart refused), NaN attitude for 200 ms, the monitor stopped for 2 s, the
  controller stopped for 2 s and NaN rate for 200 ms (10 s runs: the two rig bugs the full
  campaign found, fixed), and
  the wheel bridge killed and restarted inside user-mode Linux, and the flight computer's link
  down for 200 ms across namespaced hosts. Host rows: nominal case,
  PD-SMC with the power-rate law, 100 Hz, 30 s, fault at 4 s.
domains: [180, 199]

host:
  scenario: deploy/scenarios/nominal.yaml
  controller: deploy/controllers/pd_smc_modified.yaml
  rate_hz: 100
  duration_s: 30
  inject_at_s: 4
  reference: reference

guest:
  scenario: deploy/scenarios/nominal.yaml
  controller: deploy/controllers/pd_smc_modified.yaml
  wheels: emulator
  rate_hz: 50
  plant_step_s: 0.005
  duration_s: 20
  inject_at_s: 5
  priority: 0
  plant_priority: 0
  discovery_timeout_s: 60
  emulator: {step_s: 0.005, motion_period_s: 0.01}
  reference: null

# The rig across hosts (where: rig): the host rows' run, each process on its own namespaced
# host of deploy/faults/rig.yaml (plant_sim on sim, the controller on flight, the monitor and
# the discovery server on ground).
rig:
  rig_file: deploy/faults/rig.yaml
  scenario: deploy/scenarios/nominal.yaml
  controller: deploy/controllers/pd_smc_modified.yaml
  rate_hz: 100
  duration_s: 30
  inject_at_s: 4
  reference: null

faults:
  - name: reference
    group: reference
    reference: null
    fault: {kind: none}
    expectation: "No fault. The run the monitor row is compared with; converges."
    expect: {final_error_deg_max: 2.5}

  - name: controller-sigkill
    group: process
    duration_s: 8
    inject_at_s: 3
    fault: {kind: signal, process: controller, action: kill}
    expectation: "Plant zero torque after its 50 ms command deadline; no recovery; the launcher lets the plant finish, then fails naming the controller."
    expect: {zero_torque_s: [0, 0.2], recover_s: never, hil_exit: 2}

  - name: controller-restart
    group: process
    fault: {kind: signal, process: controller, action: kill, restart: true}
    expectation: "Zero torque within the deadline; --restart starts a new controller, the plant accepts its commands, the satellite converges."
    expect: {zero_torque_s: [0, 0.2], recover_s: [0.05, 5.0], final_error_deg_max: 2.5}

  - name: plant_sim-sigkill
    group: process
    duration_s: 8
    inject_at_s: 3
    fault: {kind: signal, process: plant_sim, action: kill}
    expectation: "The plant is the run; the launcher names plant_sim (exit 2) and stops the others cleanly (exit 0, stats written)."
    expect: {hil_exit: 2, ended_within_s: 10}

  - name: plant_sim-restart
    group: process
    fault: {kind: restart_refused, process: plant_sim}
    expectation: "Not offered (a new plant_sim would start the scenario again at t = 0): the launcher refuses --restart plant_sim (exit 1)."
    expect: {hil_exit: 1}

  - name: monitor-sigstop
    group: process
    monitor: true
    fault: {kind: signal, process: monitor, action: stop, stop_s: 2}
    expectation: "The loop does not notice: no zero torque within 3 s, counters no worse than the reference; the run completes."
    expect:
      zero_torque_s: none
      window_s: 3
      final_error_deg_max: 2.5
      no_worse_than_reference: true
      reference_tolerance:
        default: {factor: 1.0, extra: 2}
        command_deadline_misses: {factor: 1.0, extra: 12}
        controller_deadline_misses: {factor: 1.0, extra: 12}
        longest_zero_torque_s: {factor: 1.0, extra: 0.15}

  - name: sensor-attitude-nan
    group: sensor
    fault: {kind: sensor, sensor: nan, channel: attitude, duration_s: 0.2}
    expectation: "Rejected (NaN/Inf); the last valid sample is used up to 50 ms, then safe mode (zero torque) until valid samples return."
    expect: {zero_torque_s: [0, 0.2], recover_s: [0.2, 0.5], final_error_deg_max: 2.5}

  - name: controller-sigstop
    group: process
    duration_s: 10
    inject_at_s: 3
    fault: {kind: signal, process: controller, action: stop, stop_s: 2}
    expectation: "Zero torque within the deadline; control back right after SIGCONT, from samples taken after it (stale samples are not used)."
    expect: {zero_torque_s: [0, 0.2], recover_s: [2.0, 2.5]}

  - name: sensor-rate-nan
    group: sensor
    duration_s: 10
    inject_at_s: 3
    fault: {kind: sensor, sensor: nan, channel: body_rate, duration_s: 0.2}
    expectation: "Rejected (NaN/Inf); the last valid rate is used up to 50 ms (not bad data: the command names the rate sample it used), then safe mode until valid samples return."
    expect: {zero_torque_s: [0, 0.2], recover_s: [0.2, 0.5]}

  - name: wheel_bridge-restart
    group: process
    where: guest
    fault: {kind: signal, process: wheel_bridge, action: kill, restart: true}
    expectation: "Zero body torque; the restarted bridge re-arms the wheels and the plant gets measured wheels again (user-mode Linux: functional checks only)."
    expect: {recover_s: any}

  - name: link-partition-200ms
    group: network
    where: rig
    fault: {kind: link, host: flight, down_s: 0.2}
    expectation: "The flight computer's link down for 200 ms: the plant zero torque after its 50 ms command deadline, the controller in safe mode, both counting the misses; control back once the link is up; converges."
    expect: {zero_torque_s: [0, 0.25], recover_s: [0.2, 2.0], final_error_deg_max: 2.5}
