// ThreadSanitizer build (tsan preset): lets TSan see the mutex locks Fast DDS takes with
// pthread_mutex_clocklock. Linked into every executable of that build (CMakeLists.txt here).
//
// Fast DDS 2.9 locks its timed mutexes (std::timed_mutex / std::recursive_timed_mutex,
// try_lock_until on std::chrono::steady_clock) and libstdc++ 12 implements that with glibc's
// pthread_mutex_clocklock(CLOCK_MONOTONIC). GCC 12's libtsan intercepts pthread_mutex_lock,
// _trylock, _timedlock and _unlock, but not _clocklock: TSan never sees those locks, only their
// unlocks, and reports inside Fast DDS on every participant, e.g.
//
//   WARNING: ThreadSanitizer: unlock of an unlocked mutex (or by a wrong thread)
//     #0 pthread_mutex_unlock sanitizer_common_interceptors.inc:4338 (libtsan.so.2+0x439f1)
//     #1 eprosima::fastrtps::rtps::StatelessWriter::send_nts(...) (libfastrtps.so.2.9+0x2be198)
//     #2 adcs::monitor::MonitorNode::MonitorNode(...) monitor/src/monitor_node.cpp:135
//   Location is heap block of size 11856 allocated by main thread:
//     #1 eprosima::fastrtps::rtps::RTPSDomainImpl::createParticipant(...) (libfastrtps.so.2.9+0x32fd06)
//
// (also in StatelessReader::processDataMsg, StatefulWriter::matched_reader_add, ...), and it
// misses the happens-before those locks give, so this project's code that Fast DDS calls under
// them (listeners) could show false races. Suppressing the reports would keep the second
// problem. Instead this definition of pthread_mutex_clocklock (the executable's comes before
// glibc's, for the libraries too) waits through pthread_mutex_timedlock, which TSan intercepts
// and models as a lock: the CLOCK_MONOTONIC deadline becomes the CLOCK_REALTIME deadline that
// is the same time away. (A wall-clock step during the wait moves that deadline; this build
// runs tests, not the rig's timing.) Newer LLVM TSan runtimes intercept pthread_mutex_clocklock
// themselves; with one of those this file changes nothing but the clock conversion.
#include <pthread.h>
#include <time.h>

#include <cerrno>
#include <cstdint>

namespace {

constexpr std::int64_t kNsPerS = 1'000'000'000;

std::int64_t Ns(const timespec& t) { return std::int64_t{t.tv_sec} * kNsPerS + t.tv_nsec; }

}  // namespace

extern "C" int pthread_mutex_clocklock(pthread_mutex_t* mutex, clockid_t clock,
                                       const timespec* abstime) {
  if (clock == CLOCK_REALTIME) return pthread_mutex_timedlock(mutex, abstime);
  if (clock != CLOCK_MONOTONIC) return EINVAL;  // as glibc
  if (abstime->tv_nsec < 0 || abstime->tv_nsec >= kNsPerS) return EINVAL;
  timespec now_mono{};
  timespec now_real{};
  clock_gettime(CLOCK_MONOTONIC, &now_mono);
  clock_gettime(CLOCK_REALTIME, &now_real);
  const std::int64_t deadline_ns = Ns(now_real) + (Ns(*abstime) - Ns(now_mono));
  timespec real_deadline{};
  real_deadline.tv_sec = static_cast<time_t>(deadline_ns / kNsPerS);
  real_deadline.tv_nsec = static_cast<long>(deadline_ns % kNsPerS);
  if (real_deadline.tv_nsec < 0) {  // a deadline before the epoch: already past
    real_deadline.tv_sec -= 1;
    real_deadline.tv_nsec += kNsPerS;
  }
  return pthread_mutex_timedlock(mutex, &real_deadline);
}
