#include "adcs/rt/rt_setup.h"

#include <pthread.h>
#include <sched.h>
#include <spdlog/spdlog.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace adcs::rt {
namespace {

// A refused step: fatal with require_rt, else one warning with what to do about it.
void Refused(bool require_rt, const std::string& step, int err, const char* advice) {
  const std::string what = step + " refused: " + std::strerror(err);
  if (require_rt) throw std::runtime_error(what + " (--require-rt set). " + advice);
  spdlog::warn("{}. Running without it. {}", what, advice);
}

const char* MlockAdvice(int err) {
  switch (err) {
    case ENOMEM:
      return "Raise the locked-memory limit (ulimit -l unlimited, or memlock in "
             "/etc/security/limits.conf).";
    case EPERM:
      return "Run as root or grant CAP_IPC_LOCK.";
    default:
      return "See mlockall(2).";
  }
}

// The kernel's struct sched_attr (linux/sched/types.h, which clashes with glibc's sched.h);
// glibc 2.36 has no wrapper for sched_getattr/sched_setattr.
struct SchedAttr {
  std::uint32_t size;
  std::uint32_t sched_policy;
  std::uint64_t sched_flags;
  std::int32_t sched_nice;
  std::uint32_t sched_priority;
  std::uint64_t sched_runtime;  // SCHED_OTHER on EEVDF: the slice [ns]
  std::uint64_t sched_deadline;
  std::uint64_t sched_period;
  std::uint32_t sched_util_min;
  std::uint32_t sched_util_max;
};

bool GetSchedAttr(SchedAttr& attr) {
  attr = SchedAttr{};
  return syscall(SYS_sched_getattr, 0, &attr, sizeof(attr), 0) == 0;
}

// Asks for a fair-scheduler slice on the calling SCHED_OTHER thread, keeping its nice value.
// Returns the slice the kernel then reports (0 when it reports none).
std::int64_t SetFairSlice(std::int64_t slice_ns) {
  SchedAttr attr{};
  if (!GetSchedAttr(attr)) return 0;
  if (slice_ns > 0) {
    attr.size = sizeof(attr);
    attr.sched_flags = 0;
    attr.sched_runtime = static_cast<std::uint64_t>(slice_ns);
    if (syscall(SYS_sched_setattr, 0, &attr, 0) != 0) {
      spdlog::warn("fair-scheduler slice {} ns refused: {}. Running with the default slice.",
                   slice_ns, std::strerror(errno));
    }
    GetSchedAttr(attr);
  }
  return static_cast<std::int64_t>(attr.sched_runtime);
}

}  // namespace

std::string RtReport::Describe() const {
  return std::string(policy == SCHED_FIFO ? "SCHED_FIFO " : "SCHED_OTHER ") +
         std::to_string(priority);
}

bool LockMemory(bool require_rt) {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) return true;
  const int err = errno;
  Refused(require_rt, "mlockall", err, MlockAdvice(err));
  return false;
}

RtReport ApplyRt(const RtOptions& options) {
  RtReport report;
  if (options.lock_memory) report.memory_locked = LockMemory(options.require_rt);
  if (options.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<unsigned>(options.cpu), &set);
    const int err = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
    if (err == 0) {
      report.cpu = options.cpu;
    } else {
      Refused(options.require_rt, "CPU affinity to CPU " + std::to_string(options.cpu), err,
              "Pick a CPU that exists and is in this process's cpuset (see taskset(1)).");
    }
  }
  if (options.fifo_priority > 0) {
    sched_param param{};
    param.sched_priority = options.fifo_priority;
    const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    if (err != 0) {
      Refused(options.require_rt,
              "SCHED_FIFO priority " + std::to_string(options.fifo_priority), err,
              "Run as root, grant CAP_SYS_NICE, or set rtprio in /etc/security/limits.conf; "
              "inside a container allow --cap-add=SYS_NICE.");
    }
  }
  if (prctl(PR_SET_TIMERSLACK, options.timer_slack_ns, 0, 0, 0) != 0) {
    // Only an out-of-range value fails; the thread keeps its slack, which the report shows.
    spdlog::warn("timer slack {} ns refused: {}", options.timer_slack_ns, std::strerror(errno));
  }
  report.timer_slack_ns = prctl(PR_GET_TIMERSLACK, 0, 0, 0, 0);
  sched_param now{};
  int policy = SCHED_OTHER;
  pthread_getschedparam(pthread_self(), &policy, &now);
  report.policy = policy;
  report.priority = now.sched_priority;
  if (policy == SCHED_OTHER) report.fair_slice_ns = SetFairSlice(options.fair_slice_ns);
  return report;
}

}  // namespace adcs::rt
