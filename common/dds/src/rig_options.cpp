#include "adcs/dds/rig_options.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <vector>

#include "adcs/common/control_rate.h"
#include "adcs/dds/qos_file.h"
#include "adcs/rt/clock.h"

namespace adcs::dds {

void AddRigOptions(CLI::App& app, RigOptions& o) {
  app.add_option("--qos", o.qos_file,
                 "Fast DDS XML profile file (default: $ADCS_QOS_PROFILE, else "
                 "deploy/qos/adcs_qos.xml above the executable)");
  app.add_option("--transport", o.participant.profile,
                 "participant profile of the QoS file: adcs_udp_loopback, adcs_shm, adcs_udp")
      ->capture_default_str();
  app.add_option("--domain", o.participant.domain_id, "DDS domain id")
      ->capture_default_str()->check(CLI::Range(0, 232));
  app.add_option("--satellite", o.satellite_id, "satellite id (the @key of every sample)")
      ->capture_default_str();
  const std::map<std::string, ClockMode> clocks{{"realtime", ClockMode::kRealtime},
                                                {"lockstep", ClockMode::kLockstep}};
  app.add_option("--clock", o.clock, "realtime (wall clock) or lockstep (one step per answer)")
      ->transform(CLI::CheckedTransformer(clocks, CLI::ignore_case))->capture_default_str();
  app.add_option("--rate-hz", o.rate_hz, "sensor and control rate [Hz], 50..1000")
      ->capture_default_str()->check(CLI::Range(50.0, 1000.0));
  app.add_option("--discovery-timeout", o.discovery_timeout_s,
                 "wait this long for the peer process [s]")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--priority", o.rt.fifo_priority,
                 "SCHED_FIFO priority of the loop thread, 1..99; 0 = SCHED_OTHER")
      ->capture_default_str()->check(CLI::Range(0, 99));
  app.add_option("--dds-priority", o.participant.thread_priority,
                 "SCHED_FIFO priority of Fast DDS's threads (receive, events), below the loop's; "
                 "0 = SCHED_OTHER")
      ->capture_default_str()->check(CLI::Range(0, 99));
  app.add_option("--cpu", o.rt.cpu, "pin the loop thread to this CPU; -1 = no pinning")
      ->capture_default_str();
  app.add_option("--fair-slice-ns", o.rt.fair_slice_ns,
                 "SCHED_OTHER loop thread: the fair-scheduler slice to ask for (Linux >= 6.12) "
                 "[ns]; 0 = the kernel's default")
      ->capture_default_str()->check(CLI::Range(std::int64_t{0}, std::int64_t{100'000'000}));
  app.add_flag("--no-mlock{false},--mlock{true}", o.rt.lock_memory, "lock memory (default on)");
  app.add_flag("--require-rt", o.rt.require_rt,
               "fail instead of warning when mlockall, affinity or SCHED_FIFO is refused");
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn, error")
      ->capture_default_str()->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  CLI::Option* security_dir =
      app.add_option("--security-dir", o.security_dir,
                     "DDS Security: the folder deploy/security/make-pki.sh made (default: "
                     "security off)");
  const std::vector<std::string> roles(std::begin(kSecurityRoles), std::end(kSecurityRoles));
  app.add_option("--security-role", o.security_role,
                 "DDS Security: the identity in --security-dir: plant_sim, controller, "
                 "controller_standby, wheel_bridge, monitor (default: the process's name)")
      ->check(CLI::IsMember(roles))->needs(security_dir);
}

std::string SetUpRig(const RigOptions& options) {
  spdlog::set_level(spdlog::level::from_str(options.log_level));
  const std::string path = ResolveQosFile(options.qos_file);
  LoadQosFile(path);
  CheckDeadlines(path, idl::qos::kControlLoopProfiles, ControlPeriodNs(options.rate_hz));
  return path;
}

ParticipantOptions EffectiveParticipant(const RigOptions& options, const std::string& name) {
  ParticipantOptions p = options.participant;
  p.name = name;
  p.partition = SatellitePartition(options.satellite_id);
  p.thread_priority = options.rt.fifo_priority > 0
                          ? std::min(p.thread_priority, options.rt.fifo_priority - 1)
                          : 0;
  if (!options.security_dir.empty()) {
    p.security = SecurityFilesIn(options.security_dir,
                                 options.security_role.empty() ? name : options.security_role);
  }
  return p;
}

}  // namespace adcs::dds
